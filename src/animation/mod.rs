//! Animated replays drawn on the CPU, with no window and no GPU: a trial recorded step by
//! step from the evaluator's own loop (`recording`), each recorded moment drawn as the
//! workbench's arena draws it (`draw`, with `colours` and `text`), and the frames encoded
//! as a looping GIF (`encode`), with a JSON sidecar that says where every agent is drawn
//! in every frame (`sidecar`). Several recordings of the same length play side
//! by side in one animation (a fault and its recovery, say). Writing the files is
//! `experiment::animation_file`'s.

pub mod colours;
pub mod draw;
pub mod encode;
pub mod recording;
pub mod sidecar;
pub mod text;

pub use draw::Style;
pub use recording::Recording;

/// An animation: one or more recorded trials side by side, a frame every `every` steps.
#[derive(Clone, Debug)]
pub struct Animation {
    pub panels: Vec<Recording>,
    pub style: Style,
    pub every: u32,
}

/// Steps a second of playback, as in the workbench.
pub const STEPS_PER_SECOND: u32 = 100;
/// The shortest delay browsers honour, in hundredths of a second (shorter plays slower).
const MIN_DELAY_CS: u32 = 2;
/// The last frame stays this long before the animation loops.
const HOLD_LAST_CS: u16 = 200;

impl Animation {
    pub const DEFAULT_EVERY: u32 = 4;

    /// The steps the frames show: the start, every `every`-th step, and the last.
    pub fn frame_steps(&self) -> Vec<u32> {
        let last = self
            .panels
            .iter()
            .map(|r| r.steps_per_trial)
            .max()
            .unwrap_or(0);
        let mut steps: Vec<u32> = (0..=last).step_by(self.every.max(1) as usize).collect();
        if steps.last() != Some(&last) {
            steps.push(last);
        }
        steps
    }

    /// A frame's delay: `every` steps at `STEPS_PER_SECOND` (at least what browsers honour,
    /// so that `every` 1 plays at half the pace).
    pub fn delay_cs(&self) -> u16 {
        (self.every.saturating_mul(100) / STEPS_PER_SECOND).clamp(MIN_DELAY_CS, u16::MAX as u32)
            as u16
    }

    pub fn width(&self) -> u32 {
        self.style.size * self.panels.len() as u32
    }

    /// The animation as GIF bytes.
    pub fn gif(&self) -> anyhow::Result<Vec<u8>> {
        anyhow::ensure!(
            !self.panels.is_empty(),
            "an animation needs at least one trial"
        );
        anyhow::ensure!(
            self.width() <= u16::MAX as u32 && self.style.size <= u16::MAX as u32,
            "a GIF is at most {} px wide: {} panels of {} px are {} px",
            u16::MAX,
            self.panels.len(),
            self.style.size,
            self.width()
        );
        let steps = self.frame_steps();
        let delay = self.delay_cs();
        let n = steps.len();
        encode::write_gif(
            Vec::new(),
            self.width(),
            self.style.size,
            n,
            |k| if k + 1 == n { HOLD_LAST_CS } else { delay },
            |k| draw::draw_panels(&self.panels, steps[k], &self.style),
        )
        .map_err(anyhow::Error::from)
    }
}

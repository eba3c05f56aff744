//! The options of an animated trial that `replay` and `evaluate` share, and writing it.

use crate::animation::{Animation, Recording, Style};
use crate::experiment::animation_file::{check_animation_path, write_animation};
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args, Clone, Debug)]
pub struct AnimationArgs {
    /// Draw the trial as an animated GIF here (no window needed), with OUT.frames.json
    /// beside it giving where every agent is drawn in every frame [default: none].
    #[arg(long, value_name = "OUT.gif")]
    pub animation: Option<PathBuf>,
    /// A frame every K steps; the animation plays at 100 steps a second.
    #[arg(long, value_name = "K", default_value_t = Animation::DEFAULT_EVERY,
          requires = "animation", value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub every: u32,
    /// Each arena's image is PX square (the caption included).
    #[arg(long, value_name = "PX", default_value_t = Style::DEFAULT_SIZE, requires = "animation",
          value_parser = clap::value_parser!(u32).range(Style::MIN_SIZE as i64..=Style::MAX_SIZE as i64))]
    pub size: u32,
    /// Each agent's trail: its path over the last STEPS steps (0: no trails).
    #[arg(long, value_name = "STEPS", default_value_t = Style::DEFAULT_TRAIL, requires = "animation")]
    pub trail: u32,
}

impl AnimationArgs {
    /// Refuses a bad output path before any trial runs.
    pub fn check(&self) -> Result<()> {
        match &self.animation {
            Some(p) => check_animation_path(p),
            None => Ok(()),
        }
    }

    /// Draws `recording` and writes it to `--animation`, saying what was written unless
    /// `quiet` (the command prints JSON).
    pub fn write(&self, recording: Recording, quiet: bool) -> Result<()> {
        let Some(path) = &self.animation else {
            return Ok(());
        };
        let animation = Animation {
            panels: vec![recording],
            style: Style {
                size: self.size,
                trail: self.trail,
            },
            every: self.every,
        };
        let r = &animation.panels[0];
        let written = write_animation(path, &animation)?;
        if quiet {
            return Ok(());
        }
        outln!(
            "wrote {} ({} frames, {:.2} MB, {}×{} px) and {}",
            written.gif.display(),
            written.frames,
            written.bytes as f64 / 1e6,
            animation.width(),
            self.size,
            written.sidecar.display()
        );
        outln!(
            "  {}: captured {}/{} (score {:.4})",
            r.title,
            r.outcome.captured,
            r.total_sheep,
            r.outcome.score
        );
        Ok(())
    }
}

//! Progress bars for long work, on standard error; `--quiet` turns them off.

use indicatif::{ProgressBar, ProgressStyle};
use sheepdog::experiment::run_dir::MetricsRow;
use std::time::Instant;

/// A bar over one run's generations, showing the best fitness, the archive and the
/// evaluations per second of this session.
pub struct RunBar {
    bar: ProgressBar,
    session: Option<(Instant, u64)>,
}

impl RunBar {
    pub fn new(quiet: bool, generations: u32, label: &str) -> Self {
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(generations as u64)
        };
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:28}] gen {pos}/{len}  {msg}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar.set_prefix(label.to_string());
        RunBar { bar, session: None }
    }

    pub fn update(&mut self, row: &MetricsRow) {
        let m = &row.metrics;
        let (start, first) = *self.session.get_or_insert((Instant::now(), m.evaluations));
        let seconds = start.elapsed().as_secs_f64();
        let rate = if seconds > 0.0 {
            (m.evaluations - first) as f64 / seconds
        } else {
            0.0
        };
        self.bar.set_position(m.generation as u64);
        self.bar.set_message(format!(
            "best {:.3}  archive {}  QD {:.1}  {rate:.0} eval/s",
            m.max_fitness, m.archive_size, m.qd_score
        ));
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

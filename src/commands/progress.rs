//! Progress bars for long work, on standard error; `--quiet` turns them off.

use crate::experiment::run::metrics::MetricsRow;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use std::time::{Duration, Instant};

/// A bar over one run's generations, showing the best fitness, the archive and the
/// evaluations per second of this session.
pub struct RunBar {
    bar: ProgressBar,
    session: Option<(Instant, u64)>,
}

impl RunBar {
    /// A bar of its own, or (`under`) one below a study's bar.
    pub fn new(quiet: bool, generations: u32, label: &str, under: Option<&MultiProgress>) -> Self {
        let bar = match under {
            _ if quiet => ProgressBar::hidden(),
            Some(multi) => multi.add(ProgressBar::new(generations as u64)),
            None => ProgressBar::new(generations as u64),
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

/// A bar over a whole study: its runs' generations, done of all, with the runs finished,
/// the current run and an estimate of the time left from this session's pace.
pub struct StudyBar {
    quiet: bool,
    multi: MultiProgress,
    bar: ProgressBar,
    total_runs: usize,
    finished_runs: usize,
    /// Generations done, of all runs, and when this session started with how many done.
    done: u64,
    session: (Instant, u64),
}

impl StudyBar {
    pub fn new(quiet: bool, total_runs: usize, total_generations: u64) -> Self {
        let multi = MultiProgress::new();
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            multi.add(ProgressBar::new(total_generations))
        };
        bar.set_style(
            ProgressStyle::with_template("study [{bar:28}] {percent:>3}%  {msg}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        StudyBar {
            quiet,
            multi,
            bar,
            total_runs,
            finished_runs: 0,
            done: 0,
            session: (Instant::now(), 0),
        }
    }

    /// Where run bars go, below this one.
    pub fn multi(&self) -> &MultiProgress {
        &self.multi
    }

    /// A line above the bars, or on its own where no bars are drawn (standard error is
    /// not a terminal); nothing when quiet.
    pub fn println(&self, line: &str) {
        if self.quiet {
            return;
        }
        if self.bar.is_hidden() || self.multi.println(line).is_err() {
            eprintln!("{line}");
        }
    }

    /// A run begins with `already` of its generations done (resumed or skipped): they
    /// count as done, but not towards this session's pace.
    pub fn run_started(&mut self, already: u64) {
        self.done += already;
        self.session.1 += already;
        self.show(None);
    }

    /// One more generation of the current run, `label` at `generation` of `generations`.
    pub fn generation(&mut self, label: &str, generation: u32, generations: u32) {
        self.done += 1;
        self.show(Some(format!("{label} gen {generation}/{generations}")));
    }

    pub fn run_ended(&mut self) {
        self.finished_runs += 1;
        self.show(None);
    }

    fn show(&self, current: Option<String>) {
        self.bar.set_position(self.done);
        let runs = format!("{}/{} runs", self.finished_runs, self.total_runs);
        let (start, first) = self.session;
        let paced = self.done - first;
        let left = self.bar.length().unwrap_or(0).saturating_sub(self.done);
        let eta = if paced > 0 {
            let seconds = start.elapsed().as_secs_f64() * left as f64 / paced as f64;
            format!("ETA {}", clock(Duration::from_secs_f64(seconds)))
        } else {
            "ETA …".into()
        };
        let message = match current {
            Some(c) => format!("{runs}  {c}  {eta}"),
            None => format!("{runs}  {eta}"),
        };
        self.bar.set_message(message);
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// h:mm:ss, or m:ss under an hour.
fn clock(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 3600 {
        format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    } else {
        format!("{}:{:02}", s / 60, s % 60)
    }
}

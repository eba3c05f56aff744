//! The small study every test here runs (`tests/data/study-small.ron`), and how two
//! directories of its runs are compared.

use sheepdog::experiment::{RunDir, RunStatus};
use std::path::Path;
use std::process::Child;
use std::time::{Duration, Instant};

pub const STUDY: &str = "tests/data/study-small.ron";

/// The study's experiments in its order, and which are allocations.
pub const EXPERIMENTS: [&str; 18] = [
    "shom-easy",
    "shet-easy",
    "mhom-easy",
    "mhet-easy",
    "ashet-easy",
    "amhet-easy",
    "shom-medium",
    "shet-medium",
    "mhom-medium",
    "mhet-medium",
    "ashet-medium",
    "amhet-medium",
    "shom-difficult",
    "shet-difficult",
    "mhom-difficult",
    "mhet-difficult",
    "ashet-difficult",
    "amhet-difficult",
];

pub fn is_allocation(name: &str) -> bool {
    name.starts_with("ashet") || name.starts_with("amhet")
}

/// The lines of metrics.csv without its wall-time column: everything else is a pure
/// function of the run.
fn metrics_without_time(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let time = header.iter().position(|h| *h == "elapsed_s").unwrap();
    text.lines()
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(k, _)| *k != time)
                .map(|(_, f)| f)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect()
}

/// Every run of `experiments` (runs 0..runs) in `a` and `b` has the same results.
pub fn assert_same_results(a: &Path, b: &Path, experiments: &[&str], runs: u32) {
    for e in experiments {
        for k in 0..runs {
            let (ra, rb) = (
                a.join(e).join(format!("run-{k}")),
                b.join(e).join(format!("run-{k}")),
            );
            assert_eq!(
                RunDir::new(&rb).status().unwrap(),
                RunStatus::Finished,
                "{}",
                rb.display()
            );
            for file in ["archive.ron", "population.ron"] {
                assert!(
                    std::fs::read(ra.join(file)).unwrap() == std::fs::read(rb.join(file)).unwrap(),
                    "{e} run {k}: {file} differs"
                );
            }
            assert_eq!(
                metrics_without_time(&ra.join("metrics.csv")),
                metrics_without_time(&rb.join("metrics.csv")),
                "{e} run {k}: metrics.csv differs"
            );
        }
        if is_allocation(e) {
            let file = |d: &Path| std::fs::read(d.join(e).join("reference.ron")).unwrap();
            assert!(file(a) == file(b), "{e}: reference.ron differs");
        }
    }
}

/// The generations a run's metrics.csv holds so far.
pub fn count_rows(metrics: &Path) -> usize {
    std::fs::read_to_string(metrics).map_or(0, |t| t.lines().count().saturating_sub(1))
}

/// Waits (bounded) until `done` holds.
pub fn wait_for(what: &str, limit: Duration, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < limit, "waited {limit:?} for {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

pub fn wait_child(child: &mut Child, limit: Duration) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("the command did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

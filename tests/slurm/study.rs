//! The small study every test here runs (`tests/data/study-small.ron`), and how two
//! directories of its runs are compared.

use crate::common::files::metrics_without_time;
use sheepdog::experiment::{RunDir, RunStatus};
use std::path::Path;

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
                metrics_without_time(&ra),
                metrics_without_time(&rb),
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

//! `metrics.csv`: one row per generation of a run, written after every generation and read
//! back by `report` and the workbench.

use super::csv_file::{csv_bytes, read_rows_checked};
use super::ron_file::{FileError, Problem};
use super::run_checks::shown;
use super::run_dir::MetricsRow;
use anyhow::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The columns, in order: the fields of `MetricsRecord`.
pub const METRICS_COLUMNS: [&str; 8] = [
    "generation",
    "evaluations",
    "max_fitness",
    "mean_fitness",
    "archive_size",
    "qd_score",
    "unique_behaviours",
    "elapsed_s",
];

/// One generation's row of `metrics.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricsRecord {
    pub generation: u32,
    /// Evaluations so far, this generation's included.
    pub evaluations: u64,
    pub max_fitness: f64,
    pub mean_fitness: f64,
    pub archive_size: u64,
    pub qd_score: f64,
    /// Distinct controllers per allocation, averaged over the population; empty for
    /// behaviour genomes.
    pub unique_behaviours: Option<f64>,
    /// Wall time since the run started, to the millisecond.
    pub elapsed_s: f64,
}

impl MetricsRecord {
    pub fn of(row: &MetricsRow) -> Self {
        let m = &row.metrics;
        MetricsRecord {
            generation: m.generation,
            evaluations: m.evaluations,
            max_fitness: m.max_fitness,
            mean_fitness: m.mean_fitness,
            archive_size: m.archive_size as u64,
            qd_score: m.qd_score,
            unique_behaviours: m.unique_behaviours,
            elapsed_s: (row.elapsed_s * 1000.0).round() / 1000.0,
        }
    }

    /// What is wrong with the row on its own, if anything.
    fn problem(&self) -> Option<String> {
        let numbers = [
            ("max_fitness", self.max_fitness),
            ("mean_fitness", self.mean_fitness),
            ("qd_score", self.qd_score),
            ("unique_behaviours", self.unique_behaviours.unwrap_or(0.0)),
            ("elapsed_s", self.elapsed_s),
        ];
        if let Some((name, v)) = numbers.iter().find(|(_, v)| !v.is_finite()) {
            return Some(format!("column `{name}`: {} is not finite", shown(*v)));
        }
        if let Some((name, v)) = numbers[..2].iter().find(|(_, v)| !(0.0..=1.0).contains(v)) {
            return Some(format!(
                "column `{name}`: {} is not a fitness in [0, 1]",
                shown(*v)
            ));
        }
        None
    }
}

/// The bytes of `metrics.csv` for these generations.
pub fn metrics_csv(history: &[MetricsRow]) -> Result<Vec<u8>> {
    let rows: Vec<MetricsRecord> = history.iter().map(MetricsRecord::of).collect();
    csv_bytes(&rows)
}

/// Reads a `metrics.csv`, refusing anything malformed with the file, line and column:
/// another header, a value that is not a number, a fitness outside [0, 1], or a generation
/// that does not follow the one before.
pub fn read_metrics(path: &Path) -> Result<Vec<MetricsRecord>, FileError> {
    let rows: Vec<MetricsRecord> =
        read_rows_checked(path, Some(&METRICS_COLUMNS), MetricsRecord::problem)?;
    let first = rows.first().filter(|r| r.generation != 1).map(|r| Problem {
        line: 2,
        column: 1,
        field: None,
        message: format!("generation {} comes first; a run starts at 1", r.generation),
    });
    let problems: Vec<Problem> = first
        .into_iter()
        .chain(
            rows.windows(2)
                .enumerate()
                .filter(|(_, pair)| pair[1].generation != pair[0].generation + 1)
                .map(|(k, pair)| Problem {
                    line: k + 3,
                    column: 1,
                    field: None,
                    message: format!(
                        "generation {} follows generation {}",
                        pair[1].generation, pair[0].generation
                    ),
                }),
        )
        .collect();
    FileError::unless(path, problems, rows)
}

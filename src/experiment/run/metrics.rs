//! `metrics.csv`: one row per generation of a run, written after every generation (after
//! the checkpoint, whose history it copies) and read back by `report` and the workbench.

use crate::evo::GenerationMetrics;
use crate::experiment::atomic::write_atomic;
use crate::experiment::checks::{REPORTED, shown};
use crate::experiment::csv_file::{csv_bytes, read_rows_checked};
use crate::experiment::ron_file::{FileError, Problem};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const METRICS: &str = "metrics.csv";

/// A generation's metrics with the wall time the run had taken by then.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricsRow {
    pub metrics: GenerationMetrics,
    pub elapsed_s: f64,
}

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

/// Writes `metrics.csv` for these generations, atomically.
pub fn write_metrics(path: &Path, history: &[MetricsRow]) -> Result<()> {
    write_atomic(path, &metrics_csv(history)?)
        .with_context(|| format!("cannot write {}", path.display()))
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

/// Problems with a run's `metrics.csv` against its checkpoint's history. The two are
/// written one after the other (the checkpoint first), so a run stopped between them has a
/// file one generation behind, and a run read while it runs may have moved on between the
/// reads, one generation ahead; their common rows must agree. A finished run's
/// (`complete`) file holds the history exactly.
pub fn metrics_agreement(
    rows: &[MetricsRecord],
    history: &[MetricsRow],
    complete: bool,
) -> Vec<Problem> {
    let mut problems = Vec::new();
    let slack = usize::from(!complete);
    if rows.len() > history.len() + slack || rows.len() + slack < history.len() {
        problems.push(Problem {
            line: 0,
            column: 0,
            field: None,
            message: format!(
                "{} generations, but the checkpoint holds {}",
                rows.len(),
                history.len()
            ),
        });
    }
    for (k, (row, kept)) in rows.iter().zip(history).enumerate() {
        if *row != MetricsRecord::of(kept) {
            problems.push(Problem {
                line: k + 2,
                column: 1,
                field: None,
                message: format!(
                    "generation {} is not as the checkpoint records it",
                    row.generation
                ),
            });
            if problems.len() >= REPORTED {
                break;
            }
        }
    }
    problems
}

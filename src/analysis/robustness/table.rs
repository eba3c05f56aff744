//! `robustness.csv` (one row per run and perturbation) and `robustness.ron` (the settings
//! it was measured with), written after every run so that a stopped measurement resumes.

use crate::evo::Algorithm;
use crate::experiment::atomic::write_atomic;
use crate::experiment::ron_file::{FileError, read_ron};
use crate::sim::perturbation::Perturbation;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const CSV: &str = "robustness.csv";
pub const SETTINGS: &str = "robustness.ron";

/// One run under one perturbation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub experiment: String,
    pub run: u32,
    pub perturbation: String,
    /// The champion's mean fitness on the test trials, unperturbed.
    pub nominal: f64,
    /// The champion's mean fitness on the same test trials, perturbed.
    pub perturbed: f64,
    /// The recovery search's choice, its mean fitness on the test trials, perturbed.
    pub recovered: f64,
    /// Test trials behind each of the three means.
    pub trials: u32,
    /// Evaluations the recovery search spent.
    pub budget: u32,
    pub algorithm: Algorithm,
    /// The scene's name.
    pub difficulty: String,
    /// The champion's fitness as its run recorded it (its evaluation during evolution).
    pub archive_fitness: f64,
    /// What the search chose: `champion`, `cell D-S-P` or `member k`.
    pub recovered_choice: String,
}

impl Row {
    /// Nominal − perturbed: what the perturbation cost the champion.
    pub fn fault_impact(&self) -> f64 {
        self.nominal - self.perturbed
    }
}

/// The settings a measurement is a pure function of, with the study's runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasureSettings {
    pub simulation_version: u32,
    pub seed: u64,
    pub trials: u32,
    pub budget: u32,
    pub perturbations: Vec<Perturbation>,
}

impl MeasureSettings {
    /// Which settings differ from `other`, in words.
    pub fn difference(&self, other: &MeasureSettings) -> Option<String> {
        let mut parts = Vec::new();
        if self.simulation_version != other.simulation_version {
            parts.push("simulation version");
        }
        if self.seed != other.seed {
            parts.push("seed");
        }
        if self.trials != other.trials {
            parts.push("trials");
        }
        if self.budget != other.budget {
            parts.push("budget");
        }
        if self.perturbations != other.perturbations {
            parts.push("perturbations");
        }
        (!parts.is_empty()).then(|| parts.join(", "))
    }
}

pub fn write_settings(dir: &Path, settings: &MeasureSettings) -> Result<()> {
    crate::experiment::atomic::write_ron_atomic(&dir.join(SETTINGS), settings)
}

pub fn read_settings(dir: &Path) -> Result<Option<MeasureSettings>, FileError> {
    let path = dir.join(SETTINGS);
    if !path.exists() {
        return Ok(None);
    }
    Ok(Some(read_ron(&path)?.0))
}

/// Writes every row, atomically.
pub fn write_rows(path: &Path, rows: &[Row]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)
            .with_context(|| format!("cannot write a row of {}", path.display()))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
    write_atomic(path, &bytes).with_context(|| format!("cannot write {}", path.display()))
}

/// Reads `robustness.csv`, refusing a row that is not one (naming its line).
pub fn read_rows(path: &Path) -> Result<Vec<Row>, FileError> {
    let mut reader = csv::Reader::from_path(path)
        .map_err(|e| FileError::whole(path, format!("cannot read the file: {e}")))?;
    let mut rows = Vec::new();
    for (k, record) in reader.deserialize::<Row>().enumerate() {
        let row = record.map_err(|e| {
            let line = e.position().map_or(k + 2, |p| p.line() as usize);
            FileError::single(
                path,
                crate::experiment::ron_file::Problem {
                    line,
                    column: 1,
                    field: None,
                    message: format!("not a row of robustness.csv: {e}"),
                },
            )
        })?;
        let finite = [
            row.nominal,
            row.perturbed,
            row.recovered,
            row.archive_fitness,
        ]
        .iter()
        .all(|v| v.is_finite() && (0.0..=1.0).contains(v));
        if !finite {
            return Err(FileError::single(
                path,
                crate::experiment::ron_file::Problem {
                    line: k + 2,
                    column: 1,
                    field: None,
                    message: "a fitness outside [0, 1]".into(),
                },
            ));
        }
        rows.push(row);
    }
    Ok(rows)
}

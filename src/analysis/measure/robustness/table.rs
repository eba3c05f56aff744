//! `robustness.csv` (one row per run and perturbation), `robustness-baselines.csv` (one
//! per baseline, difficulty and perturbation) and `robustness.ron` (the settings they
//! were measured with), written after every run so that a stopped measurement resumes.

use super::champion::ChampionSettings;
use super::recovery::SearchKind;
use crate::evo::Algorithm;
use crate::experiment::csv_file::read_rows_checked;
use crate::experiment::ron_file::{FileError, read_ron};
use crate::sim::baseline::Baseline;
use crate::sim::perturbation::Perturbation;
use anyhow::Result;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const CSV: &str = "robustness.csv";
/// The hand-designed baselines under the same perturbations and test trials.
pub const BASELINES_CSV: &str = "robustness-baselines.csv";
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
    /// Whether the run's training covered the perturbation (docs/MODEL.md §19): an
    /// environment its randomised training could draw, or the unperturbed scene. Rows
    /// measured before there was training read false: their runs were all evolved in one
    /// scene, so only their unperturbed row would have read true.
    #[serde(default)]
    pub seen: bool,
    /// Which rule chose the champion (docs/MODEL.md §15): `recorded` (the highest recorded
    /// fitness; every row measured before there was a choice) or `grid` (the best of the
    /// fittest over a grid of environments).
    #[serde(default = "recorded_rule")]
    pub champion_rule: String,
    /// The champion: `cell D-S-P` or `member k` (empty in rows measured before it was
    /// written: the candidate of highest recorded fitness).
    #[serde(default)]
    pub champion: String,
    /// The search behind `recovered` (docs/MODEL.md §15): `racing`, `ite` or
    /// `descriptor-ite` (every row measured before there was a choice).
    #[serde(default = "earlier_search")]
    pub search: String,
    /// Racing's choice at the same budget of trials, its mean fitness on the test trials,
    /// perturbed (empty in rows measured before races were run).
    #[serde(default)]
    pub racing: Option<f64>,
    /// What racing chose, as `recovered_choice`.
    #[serde(default)]
    pub racing_choice: String,
    /// ITE's choice in the archive's space at the same budget, its mean fitness on the
    /// test trials, perturbed (empty in rows measured before it was run beside racing).
    #[serde(default)]
    pub ite: Option<f64>,
    /// What ITE chose, as `recovered_choice`.
    #[serde(default)]
    pub ite_choice: String,
    /// The oracle: the candidate best on the oracle's selection trials, its mean fitness
    /// on the test trials, perturbed (empty unless the oracle was measured).
    #[serde(default)]
    pub oracle: Option<f64>,
    /// What the oracle chose, as `recovered_choice`.
    #[serde(default)]
    pub oracle_choice: String,
}

fn recorded_rule() -> String {
    "recorded".into()
}

fn earlier_search() -> String {
    SearchKind::earlier().name().into()
}

/// The rows of each run, runs in the order of (experiment, run), each run's rows in their
/// order in `rows`.
pub fn rows_by_run(rows: &[Row]) -> Vec<Vec<&Row>> {
    let mut keys: Vec<(&str, u32)> = rows
        .iter()
        .map(|r| (r.experiment.as_str(), r.run))
        .collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .map(|(e, run)| {
            rows.iter()
                .filter(|r| r.experiment == e && r.run == run)
                .collect()
        })
        .collect()
}

impl Row {
    /// Nominal − perturbed: what the perturbation cost the champion.
    pub fn fault_impact(&self) -> f64 {
        self.nominal - self.perturbed
    }

    /// Oracle − perturbed: what the archive holds beyond the champion under the
    /// perturbation, when the oracle was measured.
    pub fn held(&self) -> Option<f64> {
        self.oracle.map(|o| o - self.perturbed)
    }
}

/// A hand-designed baseline on one difficulty under one perturbation: the yardstick.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineRow {
    pub baseline: String,
    pub difficulty: String,
    pub perturbation: String,
    /// Its mean fitness on the test trials, unperturbed.
    pub nominal: f64,
    /// Its mean fitness on the same test trials, perturbed.
    pub perturbed: f64,
    pub trials: u32,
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
    /// The baselines measured beside the runs (none in measurements made before there
    /// were baselines). They do not bear on the runs' rows: other baselines are
    /// measured again without measuring the runs again.
    #[serde(default)]
    pub baselines: Vec<Baseline>,
    /// How each run's champion was chosen (measurements made before there was a choice
    /// chose by recorded fitness).
    #[serde(default = "ChampionSettings::recorded")]
    pub champion: ChampionSettings,
    /// The search behind each row's `recovered` (measurements made before there was a
    /// choice searched by `DescriptorIte`).
    #[serde(default = "SearchKind::earlier")]
    pub search: SearchKind,
    /// Whether each row holds racing's and ITE's choices beside the search's (not in
    /// measurements made before they were).
    #[serde(default)]
    pub both_searches: bool,
    /// The oracle's selection trials per candidate, when it was measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oracle: Option<u32>,
}

impl MeasureSettings {
    /// Which settings differ from `other`, in words.
    pub fn difference(&self, other: &MeasureSettings) -> Option<String> {
        let mut parts = Vec::new();
        if self.simulation_version != other.simulation_version {
            parts.push(format!(
                "simulation version ({} there, {} here)",
                self.simulation_version, other.simulation_version
            ));
        }
        for (differs, what) in [
            (self.seed != other.seed, "seed"),
            (self.trials != other.trials, "trials"),
            (self.budget != other.budget, "budget"),
            (self.perturbations != other.perturbations, "perturbations"),
            (self.champion != other.champion, "champion rule"),
            (self.search != other.search, "search"),
            (self.both_searches != other.both_searches, "searches"),
            (self.oracle != other.oracle, "oracle"),
        ] {
            if differs {
                parts.push(what.to_string());
            }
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

pub use crate::experiment::csv_file::write_rows;

/// Reads `robustness.csv`, refusing a row that is not one (naming its line).
pub fn read_rows(path: &Path) -> Result<Vec<Row>, FileError> {
    read_checked(path, |r: &Row| {
        [
            r.nominal,
            r.perturbed,
            r.recovered,
            r.archive_fitness,
            r.racing.unwrap_or(0.0),
            r.ite.unwrap_or(0.0),
            r.oracle.unwrap_or(0.0),
        ]
    })
}

/// Reads `robustness-baselines.csv`, as `read_rows`.
pub fn read_baseline_rows(path: &Path) -> Result<Vec<BaselineRow>, FileError> {
    read_checked(path, |r: &BaselineRow| [r.nominal, r.perturbed])
}

/// The rows of a CSV file of `R`, each refused (naming its line) when it does not parse or
/// a fitness `fitnesses` gives of it is not in [0, 1].
fn read_checked<R: DeserializeOwned, const N: usize>(
    path: &Path,
    fitnesses: impl Fn(&R) -> [f64; N],
) -> Result<Vec<R>, FileError> {
    read_rows_checked(path, None, |row: &R| {
        let valid = fitnesses(row)
            .iter()
            .all(|v| v.is_finite() && (0.0..=1.0).contains(v));
        (!valid).then(|| "a fitness outside [0, 1]".to_string())
    })
}

//! Robustness (docs/MODEL.md §14–15): evolved swarms scored in environments they were not
//! evolved in, and what a search of their run's archive or population recovers. The
//! study this tool re-implements hypothesised that diversity buys robustness; this
//! measures it.
//!
//! `measure` scores one run, `recovery` is the search, `table` the files it writes,
//! `report` the report's section.

pub mod measure;
pub mod recovery;
pub mod report;
pub mod table;

use super::baselines::under_perturbations;
use super::runs::{MeasuredRun, find_runs};
use crate::experiment::perturbation_file::load_perturbations;
use crate::sim::SIMULATION_VERSION;
use anyhow::Context;
use anyhow::{Result, bail};
use measure::Measure;
use std::path::{Path, PathBuf};
use table::{
    BASELINES_CSV, BaselineRow, CSV, MeasureSettings, Row, read_rows, read_settings, write_rows,
    write_settings,
};

/// What a measurement reports as it goes.
pub trait Observer {
    /// Before run `index` of `total`; `done` when its rows were already written.
    fn run_started(&mut self, index: usize, total: usize, run: &MeasuredRun, done: bool);
    fn run_ended(&mut self, index: usize, total: usize, rows: &[Row]);
    /// After the baselines were measured under the perturbations.
    fn baselines_measured(&mut self, _rows: &[BaselineRow]) {}
}

/// What was measured.
pub struct Summary {
    pub csv: PathBuf,
    pub runs: usize,
    pub measured: usize,
    pub unfinished: Vec<(PathBuf, String)>,
}

/// Measures every finished run under `dir` (a study, an experiment or one run directory)
/// into `out`/robustness.csv, resuming from the rows already there when the settings are
/// the same, and refusing to mix settings unless `force`; then the baselines on the runs'
/// scenes into `out`/robustness-baselines.csv, unless they are there already.
pub fn measure(
    dir: &Path,
    out: &Path,
    perturbation_file: Option<&Path>,
    how: &Measure,
    force: bool,
    observer: &mut dyn Observer,
) -> Result<Summary> {
    let found = find_runs(dir)?;
    if found.finished.is_empty() {
        let left: Vec<String> = found
            .unfinished
            .iter()
            .map(|(d, why)| format!("{} ({why})", d.display()))
            .collect();
        bail!(
            "no finished run under {}{}",
            dir.display(),
            if left.is_empty() {
                ": expected a run directory written by `sheepdog evolve`, or a study written by `sheepdog batch`".to_string()
            } else {
                format!("; found only {}", left.join(", "))
            }
        );
    }
    let runs: Vec<MeasuredRun> = found
        .finished
        .iter()
        .map(|d| MeasuredRun::read(d))
        .collect::<Result<_>>()?;
    let mut scenes: Vec<&crate::sim::Scene> = Vec::new();
    for r in &runs {
        if !scenes.contains(&&r.experiment.scene) {
            scenes.push(&r.experiment.scene);
        }
    }
    scenes.sort_by_key(|s| crate::analysis::results::difficulty_rank(&s.name));
    let perturbations = load_perturbations(perturbation_file, &scenes)?;
    let settings = MeasureSettings {
        simulation_version: SIMULATION_VERSION,
        seed: how.seed,
        trials: how.trials,
        budget: how.search.budget,
        perturbations: perturbations.clone(),
        baselines: how.baselines.clone(),
    };
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", out.display()))?;
    let csv = out.join(CSV);
    let old = read_settings(out)?;
    let mut rows: Vec<Row> = match &old {
        Some(old) if !force => {
            if let Some(diff) = old.difference(&settings) {
                bail!(
                    "{} holds a robustness measurement with other settings ({diff} differ): measure with the same settings to resume it, or pass --force to measure again",
                    out.display()
                );
            }
            if csv.exists() {
                read_rows(&csv)?
            } else {
                Vec::new()
            }
        }
        _ => Vec::new(),
    };
    // The baselines' rows stand while the settings and the baselines are the same; else
    // they are measured again (after the runs), and the old rows go before the settings
    // that no longer describe them are replaced.
    let baselines_csv = out.join(BASELINES_CSV);
    let baselines_kept = !force
        && old
            .as_ref()
            .is_some_and(|o| o.baselines == settings.baselines)
        && baselines_csv.exists();
    if !baselines_kept && baselines_csv.exists() {
        std::fs::remove_file(&baselines_csv)
            .with_context(|| format!("cannot replace {}", baselines_csv.display()))?;
    }
    write_settings(out, &settings)?;
    let total = runs.len();
    let mut measured = 0;
    for (index, run) in runs.iter().enumerate() {
        let key = |r: &Row| r.experiment == run.experiment.name && r.run == run.run;
        let done = perturbations
            .iter()
            .all(|p| rows.iter().any(|r| key(r) && r.perturbation == p.name));
        observer.run_started(index, total, run, done);
        if done {
            continue;
        }
        let new = how.run(run, &perturbations);
        rows.retain(|r| !key(r));
        rows.extend(new.iter().cloned());
        write_rows(&csv, &rows)?;
        measured += 1;
        observer.run_ended(index, total, &new);
    }
    if !baselines_kept && !how.baselines.is_empty() {
        let rows = under_perturbations(
            &how.baselines,
            &scenes,
            &perturbations,
            how.seed,
            how.trials,
        );
        write_rows(&baselines_csv, &rows)?;
        observer.baselines_measured(&rows);
    }
    Ok(Summary {
        csv,
        runs: total,
        measured,
        unfinished: found.unfinished,
    })
}

//! Robustness (docs/MODEL.md §14–15): evolved swarms scored in environments they were not
//! evolved in, and what a search of their run's archive or population recovers. The
//! study this tool re-implements hypothesised that diversity buys robustness; this
//! measures it.
//!
//! `measure` scores one run, `champion` chooses what it scores, `recovery` the searches,
//! `table` the files it writes, `baselines` the hand-designed baselines measured beside the
//! runs. The report's sections on it are in `analysis::report`.

pub mod baselines;
pub mod champion;
pub mod measure;
pub mod recovery;
pub mod table;

use crate::analysis::runs::{MeasuredRun, find_runs};
use crate::experiment::perturbation_file::load_perturbations;
use crate::sim::SIMULATION_VERSION;
use crate::sim::perturbation::Perturbation;
use anyhow::Context;
use anyhow::{Result, bail};
use baselines::under_perturbations;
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
    /// Runs left unmeasured because `stop` said so: the same measurement resumes them.
    pub left: usize,
    /// Whether `stop` ended the measurement before it was complete (runs or baselines).
    pub stopped: bool,
}

/// Where the files of the run in `run_dir`, found under `dir`, go when `dir` is measured
/// into `out`: `out` mirrors `dir`'s layout, so that measuring a study into itself puts
/// each run's files beside its other files, and measuring one run puts them in `out`.
pub fn run_out(dir: &Path, out: &Path, run_dir: &Path) -> PathBuf {
    match run_dir.strip_prefix(dir) {
        Ok(rel) => out.join(rel),
        Err(_) => run_dir.to_path_buf(),
    }
}

/// What became of one run.
pub enum RunRows {
    /// Its own files held every row, measured with the same settings.
    Kept(Vec<Row>),
    /// Measured now and written to its files.
    Measured(Vec<Row>),
}

/// The settings a measurement with `how` under `perturbations` is a function of.
pub fn settings(how: &Measure, perturbations: &[Perturbation]) -> MeasureSettings {
    MeasureSettings {
        simulation_version: SIMULATION_VERSION,
        seed: how.seed,
        trials: how.trials,
        budget: how.search.budget,
        perturbations: perturbations.to_vec(),
        baselines: how.baselines.clone(),
        champion: how.champion.clone(),
        search: how.search.kind,
        both_searches: true,
        oracle: how.oracle,
    }
}

/// Which run a row is of: its experiment's name and its number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunKey<'a> {
    pub experiment: &'a str,
    pub run: u32,
}

impl<'a> RunKey<'a> {
    pub fn of(run: &'a MeasuredRun) -> Self {
        RunKey {
            experiment: &run.experiment.name,
            run: run.run,
        }
    }

    fn owns(&self, row: &Row) -> bool {
        row.experiment == self.experiment && row.run == self.run
    }
}

/// Whether `rows` hold a row of `run` under every perturbation of `settings`.
fn complete(rows: &[Row], run: RunKey, settings: &MeasureSettings) -> bool {
    settings
        .perturbations
        .iter()
        .all(|p| rows.iter().any(|r| run.owns(r) && r.perturbation == p.name))
}

/// The rows of `run` in its files in `run_out`, when they were measured with `settings`
/// and hold a row under every perturbation.
pub fn kept_rows(
    run: RunKey,
    run_out: &Path,
    settings: &MeasureSettings,
) -> Result<Option<Vec<Row>>> {
    let csv = run_out.join(CSV);
    let same = read_settings(run_out)?.is_some_and(|old| old.difference(settings).is_none());
    if !same || !csv.exists() {
        return Ok(None);
    }
    let rows: Vec<Row> = read_rows(&csv)?
        .into_iter()
        .filter(|r| run.owns(r))
        .collect();
    Ok(complete(&rows, run, settings).then_some(rows))
}

/// Measures `run` under `settings` into its files in `run_out`, replacing files of other
/// settings only when `force` (else refusing them). Rows in `earlier` (a study-wide file
/// measured the same way before runs had files of their own) are taken instead of measured.
pub fn measure_run(
    run: &MeasuredRun,
    run_out: &Path,
    settings: &MeasureSettings,
    how: &Measure,
    force: bool,
    earlier: &[Row],
) -> Result<Vec<Row>> {
    if !force
        && let Some(old) = read_settings(run_out)?
        && let Some(diff) = old.difference(settings)
    {
        bail!(
            "{} holds a robustness measurement of {} run {} with other settings ({diff} differ): measure with the same settings to resume it, or pass --force to measure again",
            run_out.display(),
            run.experiment.name,
            run.run
        );
    }
    let key = RunKey::of(run);
    let rows: Vec<Row> = if complete(earlier, key, settings) {
        earlier.iter().filter(|r| key.owns(r)).cloned().collect()
    } else {
        how.run(run, &settings.perturbations)?
    };
    std::fs::create_dir_all(run_out)
        .with_context(|| format!("cannot create {}", run_out.display()))?;
    write_rows(&run_out.join(CSV), &rows)?;
    write_settings(run_out, settings)?;
    Ok(rows)
}

/// The finished run in `run_dir` measured into its own files there, as a study's
/// measurement would measure it: kept when they hold it measured the same way already.
/// The baselines are left to the study's measurement.
pub fn measure_one(
    run_dir: &Path,
    perturbation_file: Option<&Path>,
    how: &Measure,
) -> Result<RunRows> {
    let run = MeasuredRun::read(run_dir)?;
    let perturbations = load_perturbations(perturbation_file, &[&run.experiment.scene])?;
    let settings = settings(how, &perturbations);
    if let Some(kept) = kept_rows(RunKey::of(&run), run_dir, &settings)? {
        return Ok(RunRows::Kept(kept));
    }
    measure_run(&run, run_dir, &settings, how, false, &[]).map(RunRows::Measured)
}

/// Measures every finished run under `dir` (a study, an experiment or one run directory)
/// into `out`: each run into its own files (`run_out`), resuming from those measured with
/// the same settings; then all their rows, merged in the order of the runs, into
/// `out`/robustness.csv; then the baselines on the runs' scenes into
/// `out`/robustness-baselines.csv, unless they are there already. A study-wide file of other
/// settings is refused unless `force`. Before each run it measures, `stop` may end the
/// measuring: the runs measured so far are merged, and the baselines wait for the next.
pub fn measure(
    dir: &Path,
    out: &Path,
    perturbation_file: Option<&Path>,
    how: &Measure,
    force: bool,
    stop: &dyn Fn() -> bool,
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
    if let Some(problem) = how.champion.problem() {
        bail!("{problem}");
    }
    // A run whose champion the rule cannot choose is refused before any is measured.
    for run in &runs {
        how.champion.grid_of(run).map_err(anyhow::Error::msg)?;
    }
    let mut scenes: Vec<&crate::sim::Scene> = Vec::new();
    for r in &runs {
        if !scenes.contains(&&r.experiment.scene) {
            scenes.push(&r.experiment.scene);
        }
    }
    scenes.sort_by_key(|s| crate::analysis::runs::difficulty_rank(&s.name));
    let perturbations = load_perturbations(perturbation_file, &scenes)?;
    let settings = settings(how, &perturbations);
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", out.display()))?;
    let csv = out.join(CSV);
    let old = read_settings(out)?;
    // Rows of a study-wide file measured the same way: before runs had files of their own,
    // they were the only record of a measurement, and they spare measuring those runs again.
    let earlier: Vec<Row> = match &old {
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
    let (mut measured, mut left) = (0, 0);
    let mut rows: Vec<Row> = Vec::new();
    for (index, run) in runs.iter().enumerate() {
        let run_out = run_out(dir, out, &run.dir);
        let kept = kept_rows(RunKey::of(run), &run_out, &settings)?;
        if stop() {
            // Only what is measured already goes into the merge.
            match kept {
                Some(kept) => rows.extend(kept),
                None => left += 1,
            }
            continue;
        }
        observer.run_started(index, total, run, kept.is_some());
        match kept {
            Some(kept) => rows.extend(kept),
            None => {
                let new = measure_run(run, &run_out, &settings, how, force, &earlier)?;
                measured += 1;
                observer.run_ended(index, total, &new);
                rows.extend(new);
            }
        }
    }
    write_rows(&csv, &rows)?;
    let baselines_left = !baselines_kept && !how.baselines.is_empty();
    let stopped = stop() && (left > 0 || baselines_left);
    if baselines_left && !stopped {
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
        left,
        stopped,
    })
}

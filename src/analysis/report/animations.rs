//! The report's animations: for each difficulty, the best champion's trial beside its
//! experiment's archive; and in the robustness section, for each difficulty's perturbation
//! of largest fault impact, the champion's trial under it beside the recovered choice's,
//! on the same test trial.

use super::results::{BatchResults, ordered_difficulties};
use crate::analysis::measure::robustness::measure::test_seed;
use crate::analysis::measure::robustness::table::{MeasureSettings, Row};
use crate::analysis::runs::{MeasuredRun, run_index};
use crate::animation::{Animation, Recording, Style};
use crate::evo::trial_seed;
use crate::experiment::animation_file::write_animation;
use anyhow::{Context, Result};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The report's animations: each arena this many px square, a frame every 4 steps.
const STYLE: Style = Style {
    size: 360,
    trail: Style::DEFAULT_TRAIL,
};

/// The master seed of the champions' trials: trial 0 of `sheepdog evaluate --seed 1`,
/// a trial no champion was selected on.
const CHAMPION_SEED: u64 = 1;

fn write(out: &Path, file: &str, panels: Vec<Recording>) -> Result<PathBuf> {
    let path = out.join(file);
    let animation = Animation {
        panels,
        style: STYLE,
        every: Animation::DEFAULT_EVERY,
    };
    write_animation(&path, &animation)?;
    Ok(path)
}

/// What the colours and trails mean, for a reader who has not seen the workbench.
const LEGEND: &str = "Dogs orange (a colour per controller where a swarm's dogs differ), sheep white, the pen green; a dog struck by a fault is drawn in its fault's colour (stopped grey, moving at random violet, blind blue) inside a red ring. Trails are the last 200 steps; the animations play at 100 steps a second, as the workbench does.";

/// The "Champions at work" section: per difficulty, the finished run whose champion has
/// the highest recorded fitness, its champion's trial from a fresh seed, beside its
/// experiment's archive figure (`archive-<experiment>.png`, which the report writes).
pub fn champions_section(results: &BatchResults, out: &Path) -> Result<(String, Vec<PathBuf>)> {
    let mut md = String::from("## Champions at work\n\n");
    let seed = trial_seed(CHAMPION_SEED, 0, 0, 0);
    let _ = writeln!(
        md,
        "For each difficulty, the champion of highest recorded fitness over its finished runs, on a fresh trial (seed {seed}: trial 0 of `sheepdog evaluate --seed {CHAMPION_SEED}`), beside its experiment's archive. {LEGEND}\n"
    );
    let mut figures = Vec::new();
    for d in &results.difficulties() {
        let best = results
            .experiments
            .iter()
            .filter(|e| &e.difficulty == d)
            .flat_map(|e| e.runs.iter().map(move |r| (e, r)))
            .filter_map(|(e, r)| Some((e, r, r.archive.as_ref()?.best()?.fitness)))
            .max_by(|a, b| a.2.total_cmp(&b.2));
        let Some((e, r, fitness)) = best else {
            let _ = writeln!(md, "- {d}: no finished run yet.\n");
            continue;
        };
        let run = MeasuredRun::read(&r.dir)?;
        let title = format!(
            "{} run {} champion (fitness {fitness:.3}), {d}: seed {seed}",
            e.name, run.run
        );
        let recording = run.record(run.champion(), None, seed, title);
        let file = format!("champion-{d}.gif");
        let _ = writeln!(
            md,
            "| {d}: {} ({}) run {}, champion of recorded fitness {fitness:.3}; this trial captures {}/{} | its experiment's archive |\n|---|---|\n| ![the champion on {d}]({file}) | ![{}](archive-{}.png) |\n",
            e.name,
            e.variant(),
            run.run,
            recording.outcome.captured,
            recording.total_sheep,
            e.name,
            e.name
        );
        figures.push(write(out, &file, vec![recording])?);
    }
    Ok((md, figures))
}

/// For each difficulty: the perturbation of largest mean fault impact, and of its rows the
/// run where recovery won back the most; that run's champion under it beside its recovered
/// choice, on the first test trial (seed `test_seed(settings.seed, 0)`).
pub fn recovery_section(
    results: &BatchResults,
    rows: &[Row],
    settings: &MeasureSettings,
    out: &Path,
) -> Result<(String, Vec<PathBuf>)> {
    let mut md = String::from("### A fault and its recovery\n\n");
    let seed = test_seed(settings.seed, 0);
    let _ = writeln!(
        md,
        "For each difficulty, the perturbation with the largest mean fault impact, and of its runs the one whose recovery won back the most: its champion under the perturbation (left) and the recovery search's choice under it (right), on the same test trial (seed {seed}, the first of the measurement's). {LEGEND}\n"
    );
    let mut figures = Vec::new();
    for d in &ordered_difficulties(rows.iter().map(|r| r.difficulty.as_str())) {
        let d = d.as_str();
        let mine: Vec<&Row> = rows.iter().filter(|r| r.difficulty == d).collect();
        let worst = settings
            .perturbations
            .iter()
            .filter(|p| !p.changes.is_empty())
            .filter_map(|p| {
                let impacts: Vec<f64> = mine
                    .iter()
                    .filter(|r| r.perturbation == p.name)
                    .map(|r| r.fault_impact())
                    .collect();
                let mean = impacts.iter().sum::<f64>() / impacts.len().max(1) as f64;
                (!impacts.is_empty()).then_some((p, mean))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((p, impact)) = worst else {
            continue;
        };
        let gain = |r: &Row| (r.recovered - r.perturbed, r.nominal);
        let Some(row) = mine
            .iter()
            .filter(|r| r.perturbation == p.name)
            .max_by(|a, b| {
                gain(a)
                    .partial_cmp(&gain(b))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
        else {
            continue;
        };
        let Some(dir) = results
            .experiments
            .iter()
            .filter(|e| e.name == row.experiment)
            .flat_map(|e| &e.runs)
            .map(|r| &r.dir)
            .find(|dir| run_index(dir) == row.run)
        else {
            let _ = writeln!(
                md,
                "- {d}: {} run {} is not among the results read, so its trials cannot be drawn.\n",
                row.experiment, row.run
            );
            continue;
        };
        let run = MeasuredRun::read(dir)?;
        let chosen = run.labelled(&row.recovered_choice, &row.champion).with_context(|| {
            format!(
                "{}: the recovered choice `{}` of robustness.csv is not one of the run's candidates",
                dir.display(),
                row.recovered_choice
            )
        })?;
        let champion = run.record(
            run.row_champion(&row.champion),
            Some(p),
            seed,
            format!(
                "{} run {} champion under {}",
                row.experiment, row.run, p.name
            ),
        );
        let recovered = run.record(
            chosen,
            Some(p),
            seed,
            format!("recovered: {} under {}", row.recovered_choice, p.name),
        );
        let file = format!("recovery-{d}.gif");
        let _ = writeln!(
            md,
            "**{d}**: {} ({}), mean fault impact {impact:.3}. {} run {}: nominal {:.3}, perturbed {:.3}, recovered {:.3} ({}). On this trial the champion captures {}/{} and the recovered choice {}/{}.\n\n![{d}: the champion under {} and the recovered choice]({file})\n",
            p.name,
            p.about,
            row.experiment,
            row.run,
            row.nominal,
            row.perturbed,
            row.recovered,
            row.recovered_choice,
            champion.outcome.captured,
            champion.total_sheep,
            recovered.outcome.captured,
            recovered.total_sheep,
            p.name
        );
        figures.push(write(out, &file, vec![champion, recovered])?);
    }
    Ok((md, figures))
}

//! `sheepdog report`: the thesis' chapter 5 for a batch of results, as PNG figures and one
//! REPORT.md holding every table and linking every figure.

use super::animations::{champions_section, recovery_section};
use super::beyond_thesis::beyond_thesis_tables;
use super::plots::{archive_figure, trend_figure};
use super::results::{BatchResults, Metric, read_batch};
use super::tables::{
    comparison_markdown, comparison_tables, ranking_markdown, table_rows,
    thesis_comparison_markdown,
};
use crate::analysis::measure::robustness::baselines::{SEED, TRIALS, Yardstick, yardsticks};
use crate::analysis::runs::Scope;
use crate::evo::axis_names::AxisNames;
use crate::evo::genome::GenomeKind;
use crate::evo::{Algorithm, Variant};
use crate::experiment::atomic::write_atomic;
use crate::experiment::baseline_file::load_baselines;
use crate::sim::baseline::Baseline;
use anyhow::{Context, Result, bail};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// What a report wrote.
#[derive(Debug)]
pub struct Report {
    pub markdown: PathBuf,
    pub figures: Vec<PathBuf>,
    pub missing: Vec<String>,
}

/// The report of the results under `results_dir`, into `out`, with the shipped baselines
/// as yardsticks.
pub fn write_report(results_dir: &Path, out: &Path) -> Result<Report> {
    write_report_with(results_dir, out, &load_baselines(None)?)
}

/// `write_report` with these baselines as yardsticks (docs/MODEL.md §16).
pub fn write_report_with(results_dir: &Path, out: &Path, baselines: &[Baseline]) -> Result<Report> {
    let results = read_batch(results_dir)?;
    if results.experiments.is_empty() {
        bail!(
            "no runs under {}: expected a run directory written by `sheepdog evolve` (experiment.ron, metrics.csv), an experiment's run-<k>/ directories, or a study's <experiment>/run-<k>/ directories written by `sheepdog batch`",
            results_dir.display()
        );
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut md = String::from("# Behavioural diversity in swarm evolution: results\n\n");
    let what = match results.scope {
        Scope::Run => "one run",
        Scope::Experiment if results.experiments.len() == 1 => "one experiment's runs",
        Scope::Experiment => "runs side by side",
        Scope::Study => "a study",
    };
    let _ = writeln!(
        md,
        "Results read from `{}`: {what}.\n",
        results_dir.display()
    );
    let missing = coverage(&results, &mut md);

    let yardsticks = yardsticks(baselines, &results.scenes(), SEED, TRIALS);
    let mut figures = Vec::new();
    md.push_str("## Metric trends\n\n");
    for metric in Metric::ALL {
        let algorithms: Vec<Variant> = results
            .variants()
            .into_iter()
            .filter(|v| {
                metric != Metric::UniqueBehaviours
                    || v.algorithm.genome_kind() == GenomeKind::Allocation
            })
            .collect();
        if algorithms.is_empty() {
            continue;
        }
        let file = format!("trend-{}.png", metric.key().replace('_', "-"));
        let path = out.join(&file);
        let levels: &[Yardstick] = if metric == Metric::MaxFitness {
            &yardsticks
        } else {
            &[]
        };
        trend_figure(&path, &results, metric, &algorithms, levels)?;
        let _ = writeln!(md, "![{}]({file})\n", metric.title());
        figures.push(path);
    }

    md.push_str("## Solution archives\n\nEach experiment's final archives (SSGA: final populations projected), merged cell by cell keeping the best, flattened onto three planes taking the best along the hidden axis.\n\n");
    for e in &results.experiments {
        let Some(archive) = e.merged_archive() else {
            let _ = writeln!(md, "- {}: no finished run, no archive yet.", e.name);
            continue;
        };
        let file = format!("archive-{}.png", e.name);
        let path = out.join(&file);
        let title = format!(
            "{} ({}, {}): {} runs merged, {} cells filled, QD score {:.2}",
            e.name,
            e.variant(),
            e.difficulty,
            e.runs.iter().filter(|r| r.archive.is_some()).count(),
            archive.size(),
            archive.qd_score()
        );
        archive_figure(
            &path,
            &title,
            &archive,
            &AxisNames::new(&archive, &e.training),
        )?;
        let _ = writeln!(md, "![{}]({file})\n", e.name);
        figures.push(path);
    }

    let (section, mut written) = champions_section(&results, out)?;
    md.push_str(&section);
    figures.append(&mut written);

    if results.scope == Scope::Study || results.experiments.len() >= 2 {
        md.push_str("## Statistical tests at the final generation\n\n");
        let difficulties = results.difficulties();
        for spec in comparison_tables()
            .into_iter()
            .chain(beyond_thesis_tables(&results))
        {
            let rows = table_rows(&spec, &results);
            md.push_str(&comparison_markdown(&spec, &rows, &difficulties));
            md.push('\n');
        }
    } else {
        md.push_str("## Statistical tests at the final generation\n\nOne experiment: the pairwise tests of tables 5.1–5.5 compare algorithms, and need the runs of two or more. Its final values are in the ranking below, beside the baselines.\n\n");
    }
    md.push_str("## Ranking\n\n");
    md.push_str(&ranking_markdown(&results, &yardsticks));
    md.push('\n');
    md.push_str(&thesis_comparison_markdown(
        &results,
        results.scope == Scope::Study && of_the_thesis(&results),
    ));
    md.push('\n');
    match super::corrected::section(&results, out)? {
        Some((section, mut written)) => {
            md.push_str(&section);
            figures.append(&mut written);
        }
        None => {
            let _ = writeln!(
                md,
                "## Corrected metrics (beyond the thesis)\n\nNot measured: `sheepdog corrected {}` re-evaluates every finished run's final elites on fresh trials (`sheepdog batch` does so after each run), which the next report includes.\n",
                results_dir.display()
            );
        }
    }
    md.push_str(&robustness_section(
        results_dir,
        &results,
        out,
        &mut figures,
    )?);

    let markdown = out.join("REPORT.md");
    write_atomic(&markdown, md.as_bytes())
        .with_context(|| format!("cannot write {}", markdown.display()))?;
    Ok(Report {
        markdown,
        figures,
        missing,
    })
}

/// Writes what the report is made of, and returns the study's experiments it lacks.
fn coverage(results: &BatchResults, md: &mut String) -> Vec<String> {
    md.push_str("## Runs\n\n| Experiment | Algorithm | Difficulty | Runs | Finished | Generations (last row of each run) |\n|---|---|---|---|---|---|\n");
    for e in &results.experiments {
        let reached: Vec<u32> = e.runs.iter().map(|r| r.last().generation).collect();
        let (lo, hi) = (
            reached.iter().min().copied().unwrap_or(0),
            reached.iter().max().copied().unwrap_or(0),
        );
        let mut span = if lo == hi {
            format!("{hi} of {}", e.generations)
        } else {
            format!("{lo}–{hi} of {}", e.generations)
        };
        if let Some(b) = e.budget {
            let _ = write!(span, ", or {b} evaluations");
        }
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {span} |",
            e.name,
            e.variant(),
            e.difficulty,
            e.runs.len(),
            e.finished_runs()
        );
    }
    md.push('\n');
    let mut notes = Vec::new();
    for e in &results.experiments {
        for r in &e.runs {
            // A run is finished when it has a final archive (the last generation or its
            // budget of evaluations reached).
            let g = r.last().generation;
            if r.archive.is_none() {
                notes.push(format!(
                    "{} has {g} of {} generations: its last row stands in for the final generation",
                    r.dir.display(),
                    e.generations
                ));
            }
        }
    }
    for dir in &results.empty_runs {
        notes.push(format!(
            "{} holds no metrics yet and is left out",
            dir.display()
        ));
    }
    let mut missing = Vec::new();
    for d in ["easy", "medium", "difficult"]
        .into_iter()
        .filter(|_| of_the_thesis(results))
    {
        for a in Algorithm::THESIS {
            if results.get(a, d).is_none() {
                missing.push(format!("{a} on {d}"));
            }
        }
    }
    if !missing.is_empty() && results.scope == Scope::Study {
        notes.push(format!(
            "Missing from the study's 18 experiments: {}. Tables show \"no runs\" there.",
            missing.join(", ")
        ));
    }
    if !notes.is_empty() {
        md.push_str("**Incomplete results.**\n\n");
        for n in &notes {
            let _ = writeln!(md, "- {n}");
        }
        md.push('\n');
    }
    missing
}

/// The robustness section, from `robustness.csv` and `robustness.ron` in the results
/// directory when `sheepdog robustness` has written them; else a line saying how.
fn robustness_section(
    results_dir: &Path,
    results: &BatchResults,
    out: &Path,
    figures: &mut Vec<PathBuf>,
) -> Result<String> {
    use crate::analysis::measure::robustness::table::{
        BASELINES_CSV, CSV, read_baseline_rows, read_rows, read_settings,
    };
    let csv = results_dir.join(CSV);
    let Some(settings) = read_settings(results_dir)? else {
        return Ok(format!(
            "## Robustness\n\nNot measured: `sheepdog robustness {}` measures every finished run under the perturbations of `scenes/perturbations.ron` and writes {CSV} here, which the next report includes.\n",
            results_dir.display()
        ));
    };
    if !csv.exists() {
        return Ok(format!(
            "## Robustness\n\nA measurement was started but no run is measured yet ({} is missing).\n",
            csv.display()
        ));
    }
    let rows = read_rows(&csv)?;
    let baselines_csv = results_dir.join(BASELINES_CSV);
    let baselines = if baselines_csv.exists() {
        read_baseline_rows(&baselines_csv)?
    } else {
        Vec::new()
    };
    let variant_of = |name: &str, algorithm: Algorithm| {
        results
            .experiments
            .iter()
            .find(|e| e.name == name)
            .map_or(Variant::from(algorithm), |e| e.variant())
    };
    let (mut md, mut written) =
        super::robustness::section(&rows, &baselines, &settings, out, &variant_of)?;
    figures.append(&mut written);
    if let Some(realised) = super::realised::section(&rows, &settings, &variant_of) {
        md.push('\n');
        md.push_str(&realised);
    }
    let (recovery, mut written) = recovery_section(results, &rows, &settings, out)?;
    md.push('\n');
    md.push_str(&recovery);
    figures.append(&mut written);
    if let Some((training, mut written)) =
        super::training::section(&rows, &settings, out, &variant_of)?
    {
        md.push('\n');
        md.push_str(&training);
        figures.append(&mut written);
    }
    Ok(md)
}

/// Whether a study's searches are all the thesis' six, so that it sets out to run the
/// thesis' 18 experiments: a study of searches beyond them (study-search) runs them beside
/// MHOM alone, and misses nothing by leaving the rest out.
fn of_the_thesis(results: &BatchResults) -> bool {
    results
        .variants()
        .iter()
        .all(|v| Algorithm::THESIS.contains(&v.algorithm))
}

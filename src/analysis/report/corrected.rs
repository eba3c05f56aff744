//! The report's corrected-metrics section: table 5.6 raw and corrected side by side, a
//! figure of both per algorithm, the pairwise tables on the corrected metrics with the
//! same tests, and a paragraph on which of the raw conclusions survive correction.

use super::beyond_thesis::beyond_thesis_tables;
use super::plots::{BoxPanel, box_figure};
use super::results::{BatchResults, ExperimentResults, Metric};
use super::tables::{TableSpec, TestRow, comparison_markdown, comparison_tables, table_rows_of};
use crate::analysis::stats;
use crate::evo::Variant;
use anyhow::Result;
use std::fmt::Write;
use std::path::{Path, PathBuf};

const CORE: [Metric; 3] = [Metric::ArchiveSize, Metric::MaxFitness, Metric::QdScore];

/// A metric's final values over the runs that have corrected metrics: raw, or corrected
/// when `metric` is a corrected one.
fn measured_finals(e: &ExperimentResults, metric: Metric) -> Vec<f64> {
    e.runs
        .iter()
        .filter_map(|r| {
            let c = r.corrected.as_ref()?;
            if metric.is_corrected() {
                metric.of_corrected(c)
            } else {
                metric.of(r.last())
            }
        })
        .collect()
}

fn values(results: &BatchResults, metric: Metric, v: Variant, d: &str) -> Vec<f64> {
    results
        .get(v, d)
        .map(|e| measured_finals(e, metric))
        .unwrap_or_default()
}

fn summary(v: &[f64]) -> String {
    match (stats::mean(v), stats::median(v), stats::iqr(v)) {
        (Some(m), Some(med), Some(iqr)) => format!("{m:.2} ({med:.2}, {iqr:.2})"),
        _ => "—".into(),
    }
}

/// The section, its figures written into `out`; None when no run has corrected metrics.
pub fn section(results: &BatchResults, out: &Path) -> Result<Option<(String, Vec<PathBuf>)>> {
    let runs: Vec<u32> = results
        .experiments
        .iter()
        .flat_map(|e| e.runs.iter().filter_map(|r| r.corrected.as_ref()))
        .map(|c| c.trials)
        .collect();
    let finished: usize = results.experiments.iter().map(|e| e.finished_runs()).sum();
    if runs.is_empty() {
        return Ok(None);
    }
    let mut trials = runs.clone();
    trials.sort();
    trials.dedup();
    let trials_text = trials
        .iter()
        .map(u32::to_string)
        .collect::<Vec<_>>()
        .join(", ");
    let mut md = String::from("## Corrected metrics (beyond the thesis)\n\n");
    let _ = writeln!(
        md,
        "A run's archive metrics are the best of noisy 3-trial estimates: a lucky evaluation keeps its cell, and MAP-Elites never re-evaluates it. Here every final elite (MAP-Elites) or final population member (SSGA) is re-evaluated on {trials_text} fresh trials, which no evolution ran, and re-inserted by its mean fitness and descriptors into an empty grid (docs/MODEL.md §18); the corrected metrics are that grid's. {} of {finished} finished runs are measured; the raw values below are over the same runs.\n",
        runs.len()
    );
    let difficulties = results.difficulties();
    let variants = results.variants();

    md.push_str("### Table 5.6, raw and corrected\n\nMean over runs, then median and interquartile range; the rank among the algorithms on that difficulty, raw → corrected.\n\n| Metric | Difficulty | Algorithm | Runs | Raw | Corrected | Corrected − raw | Rank |\n|---|---|---|---|---|---|---|---|\n");
    for metric in CORE {
        let corrected = metric.corrected().expect("an archive metric");
        for d in &difficulties {
            let rank_by = |m: Metric| {
                let mut v: Vec<(Variant, f64)> = variants
                    .iter()
                    .filter_map(|&a| Some((a, stats::mean(&values(results, m, a, d))?)))
                    .collect();
                v.sort_by(|x, y| y.1.total_cmp(&x.1));
                v
            };
            let (raw_ranks, corrected_ranks) = (rank_by(metric), rank_by(corrected));
            let rank_of = |ranks: &[(Variant, f64)], a: Variant| {
                ranks
                    .iter()
                    .position(|x| x.0 == a)
                    .map_or("—".into(), |k| format!("#{}", k + 1))
            };
            for &(a, raw_mean) in &raw_ranks {
                let raw = values(results, metric, a, d);
                let fresh = values(results, corrected, a, d);
                let change =
                    stats::mean(&fresh).map_or("—".into(), |m| format!("{:+.2}", m - raw_mean));
                let _ = writeln!(
                    md,
                    "| {} | {d} | {a} | {} | {} | {} | {change} | {} → {} |",
                    metric.title(),
                    raw.len(),
                    summary(&raw),
                    summary(&fresh),
                    rank_of(&raw_ranks, a),
                    rank_of(&corrected_ranks, a),
                );
            }
        }
    }
    md.push('\n');

    let mut figures = Vec::new();
    for d in &difficulties {
        let panels: Vec<BoxPanel> = CORE
            .iter()
            .map(|&metric| {
                let corrected = metric.corrected().expect("an archive metric");
                BoxPanel {
                    paired: true,
                    title: format!("{}: raw (blue), then corrected (*, orange)", metric.title()),
                    axis: metric.axis().to_string(),
                    boxes: variants
                        .iter()
                        .filter(|&&a| results.get(a, d).is_some())
                        .flat_map(|&a| {
                            [
                                (a.to_string(), values(results, metric, a, d)),
                                (format!("{a}*"), values(results, corrected, a, d)),
                            ]
                        })
                        .collect(),
                }
            })
            .collect();
        let file = format!("corrected-{d}.png");
        let path = out.join(&file);
        box_figure(
            &path,
            &format!("Raw and corrected archive metrics per algorithm, {d}"),
            &panels,
        )?;
        let _ = writeln!(md, "![raw and corrected, {d}]({file})\n");
        figures.push(path);
    }

    let lookup = |m: Metric, a: Variant, d: &str| values(results, m, a, d);
    let mut pairs: Vec<(TestRow, TestRow)> = Vec::new();
    for spec in comparison_tables()
        .into_iter()
        .chain(beyond_thesis_tables(results))
    {
        let raw: Vec<Metric> = spec
            .metrics
            .iter()
            .copied()
            .filter(|m| m.corrected().is_some())
            .collect();
        let corrected_spec = TableSpec {
            metrics: raw.iter().filter_map(|m| m.corrected()).collect(),
            ..spec.clone()
        };
        let raw_spec = TableSpec {
            metrics: raw,
            ..spec
        };
        let corrected_rows = table_rows_of(&corrected_spec, &difficulties, &lookup);
        if corrected_rows
            .iter()
            .all(|r| r.a.is_empty() || r.b.is_empty())
        {
            continue;
        }
        let raw_rows = table_rows_of(&raw_spec, &difficulties, &lookup);
        md.push_str(
            &comparison_markdown(&corrected_spec, &corrected_rows, &difficulties).replacen(
                "### Table ",
                "### Corrected, table ",
                1,
            ),
        );
        md.push('\n');
        pairs.extend(raw_rows.into_iter().zip(corrected_rows));
    }
    md.push_str(&verdict(&pairs));
    Ok(Some((md, figures)))
}

fn significant(r: &TestRow) -> Option<bool> {
    r.student.map(|t| t.p_value < 0.05)
}

fn named(r: &TestRow) -> String {
    format!(
        "{} {} vs {} on {}",
        r.metric.title(),
        r.pairing.a,
        r.pairing.b,
        r.difficulty
    )
}

/// The paragraph: each comparison the thesis' criterion (Student's t-test, p < 0.05)
/// decides on the raw metrics, decided again on the corrected ones over the same runs.
fn verdict(pairs: &[(TestRow, TestRow)]) -> String {
    let (mut survive, mut lost, mut reversed, mut new, mut untested) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), 0);
    for (raw, fresh) in pairs {
        let (Some(rs), Some(fs)) = (significant(raw), significant(fresh)) else {
            untested += 1;
            continue;
        };
        let (rh, fh) = (raw.higher(), fresh.higher());
        match (rs, fs) {
            (true, true) if rh == fh => survive.push(named(raw)),
            (true, true) => reversed.push(format!(
                "{} ({} higher raw, {} corrected)",
                named(raw),
                rh.map_or("neither".into(), |h| h.to_string()),
                fh.map_or("neither".into(), |h| h.to_string())
            )),
            (true, false) => lost.push(format!(
                "{} ({} higher raw)",
                named(raw),
                rh.map_or("neither".into(), |h| h.to_string())
            )),
            (false, true) => new.push(format!(
                "{} ({} higher corrected)",
                named(raw),
                fh.map_or("neither".into(), |h| h.to_string())
            )),
            (false, false) => {}
        }
    }
    let list = |v: &[String]| {
        if v.is_empty() {
            String::new()
        } else {
            format!(": {}", v.join("; "))
        }
    };
    let decided = survive.len() + lost.len() + reversed.len();
    let mut md = String::from("### Which conclusions survive correction\n\n");
    let _ = write!(
        md,
        "Of the {decided} comparisons of the tables above that are significant on the raw metrics by the thesis' criterion (Student's t-test, p < 0.05), {} keep their winner and their significance on the corrected metrics{}. {} lose their significance{}. {} reverse{}. {} comparisons not significant raw become significant corrected{}.",
        survive.len(),
        list(&survive),
        lost.len(),
        list(&lost),
        reversed.len(),
        list(&reversed),
        new.len(),
        list(&new),
    );
    if untested > 0 {
        let _ = write!(
            md,
            " {untested} comparisons cannot be tested (too few runs on a side, or no variance)."
        );
    }
    md.push_str("\n\n");
    md
}

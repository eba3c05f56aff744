//! The report's robustness section: re-evaluated nominal fitness beside the archives'
//! (table 5.6's max fitness, unbiased), fault impact and recovered fitness per algorithm
//! as box plots, per-perturbation means, the same pairwise tests as the rest of the
//! report, and what the numbers say about diversity and robustness.

use super::plots::{BoxPanel, box_figure};
use super::results::{Metric, ordered_difficulties, ordered_variants};
use super::tables::{
    Pairing, TableSpec, TestRow, comparison_markdown, comparison_tables, mean_text, table_rows_of,
};
use crate::analysis::measure::robustness::table::{BaselineRow, MeasureSettings, Row, rows_by_run};
use crate::analysis::stats;
use crate::evo::{Algorithm, Variant};
use anyhow::Result;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One run's values, from its rows.
struct RunValues {
    algorithm: Variant,
    difficulty: String,
    archive: f64,
    nominal: f64,
    /// Medians over the perturbations other than the unperturbed one.
    impact: Option<f64>,
    recovered: Option<f64>,
}

fn run_values(
    rows: &[Row],
    settings: &MeasureSettings,
    variant_of: &dyn Fn(&str, Algorithm) -> Variant,
) -> Vec<RunValues> {
    let unperturbed: Vec<&str> = settings
        .perturbations
        .iter()
        .filter(|p| p.changes.is_empty())
        .map(|p| p.name.as_str())
        .collect();
    rows_by_run(rows)
        .into_iter()
        .map(|mine| {
            let perturbed: Vec<&&Row> = mine
                .iter()
                .filter(|r| !unperturbed.contains(&r.perturbation.as_str()))
                .collect();
            let impacts: Vec<f64> = perturbed.iter().map(|r| r.fault_impact()).collect();
            let recovered: Vec<f64> = perturbed.iter().map(|r| r.recovered).collect();
            RunValues {
                algorithm: variant_of(&mine[0].experiment, mine[0].algorithm),
                difficulty: mine[0].difficulty.clone(),
                archive: mine[0].archive_fitness,
                nominal: mine[0].nominal,
                impact: stats::median(&impacts),
                recovered: stats::median(&recovered),
            }
        })
        .collect()
}

fn values(runs: &[RunValues], metric: Metric, a: Variant, d: &str) -> Vec<f64> {
    runs.iter()
        .filter(|r| r.algorithm == a && r.difficulty == d)
        .filter_map(|r| match metric {
            Metric::MaxFitness => Some(r.archive),
            Metric::ReevaluatedFitness => Some(r.nominal),
            Metric::FaultImpact => r.impact,
            Metric::RecoveredFitness => r.recovered,
            _ => None,
        })
        .collect()
}

/// Each baseline measured on difficulty `d`, with its nominal fitness, in file order.
fn baseline_nominals<'a>(baselines: &'a [BaselineRow], d: &str) -> Vec<(&'a str, f64)> {
    let mut found: Vec<(&str, f64)> = Vec::new();
    for b in baselines.iter().filter(|b| b.difficulty == d) {
        if !found.iter().any(|(name, _)| *name == b.baseline) {
            found.push((&b.baseline, b.nominal));
        }
    }
    found
}

/// The section, its figures written into `out`; `variant_of` says what each experiment
/// (by name, with its algorithm) is: how it re-sampled, or the search run elsewhere it
/// records, which robustness.csv does not say.
pub fn section(
    rows: &[Row],
    baselines: &[BaselineRow],
    settings: &MeasureSettings,
    out: &Path,
    variant_of: &dyn Fn(&str, Algorithm) -> Variant,
) -> Result<(String, Vec<PathBuf>)> {
    let mut md = String::from("## Robustness\n\n");
    let mut figures = Vec::new();
    let runs = run_values(rows, settings, variant_of);
    let difficulties = ordered_difficulties(runs.iter().map(|r| r.difficulty.as_str()));
    let algorithms = ordered_variants(runs.iter().map(|r| r.algorithm));
    let _ = writeln!(
        md,
        "Every finished run's champion (the candidate of highest recorded fitness: the archive's best elite for MAP-Elites, the final population's best for SSGA) re-evaluated on {} fresh trials, unperturbed and under each of {} perturbations, the same trials for every run (docs/MODEL.md §14–15). Fault impact = nominal − perturbed fitness. Recovery: a search of the run's candidates under the perturbation (`{}`: {}) with {} evaluations, its choice re-evaluated on the test trials, which the search never sees. {} runs measured.\n",
        settings.trials,
        settings
            .perturbations
            .iter()
            .filter(|p| !p.changes.is_empty())
            .count(),
        settings.search.name(),
        settings.search.about(),
        settings.budget,
        runs.len()
    );
    md.push_str("| Perturbation | What changes |\n|---|---|\n");
    for p in &settings.perturbations {
        let _ = writeln!(md, "| {} | {} |", p.name, p.about);
    }
    md.push('\n');

    // Table 5.6's max fitness, unbiased.
    md.push_str("### Max fitness re-evaluated (table 5.6, unbiased)\n\nThe archive's max fitness is the best of many noisy 3-trial estimates, and so optimistic; MAP-Elites never re-evaluates an elite. Mean over runs:\n\n| Difficulty | Algorithm | Runs | Archive max fitness | Re-evaluated | Difference |\n|---|---|---|---|---|---|\n");
    let mut changed_rankings = Vec::new();
    for d in &difficulties {
        let mut by_archive = Vec::new();
        let mut by_fresh = Vec::new();
        for &a in &algorithms {
            let (arch, fresh) = (
                values(&runs, Metric::MaxFitness, a, d),
                values(&runs, Metric::ReevaluatedFitness, a, d),
            );
            if arch.is_empty() {
                continue;
            }
            let (ma, mf) = (stats::mean(&arch).unwrap(), stats::mean(&fresh).unwrap());
            by_archive.push((a, ma));
            by_fresh.push((a, mf));
            let _ = writeln!(
                md,
                "| {d} | {a} | {} | {ma:.3} | {mf:.3} | {:+.3} |",
                arch.len(),
                mf - ma
            );
        }
        for (name, nominal) in baseline_nominals(baselines, d) {
            let _ = writeln!(md, "| {d} | baseline {name} | — | — | {nominal:.3} | — |");
        }
        by_archive.sort_by(|x, y| y.1.total_cmp(&x.1));
        by_fresh.sort_by(|x, y| y.1.total_cmp(&x.1));
        let order = |v: &[(Variant, f64)]| {
            v.iter()
                .map(|x| x.0.to_string())
                .collect::<Vec<_>>()
                .join(" > ")
        };
        if by_archive
            .iter()
            .map(|x| x.0)
            .ne(by_fresh.iter().map(|x| x.0))
        {
            changed_rankings.push(format!(
                "on {d}, by archive fitness {}, re-evaluated {}",
                order(&by_archive),
                order(&by_fresh)
            ));
        }
    }
    md.push('\n');
    if changed_rankings.is_empty() {
        md.push_str("Re-evaluation changes no ranking of the algorithms by mean max fitness.\n\n");
    } else {
        let _ = writeln!(
            md,
            "Re-evaluation changes the ranking by mean max fitness: {}.\n",
            changed_rankings.join("; ")
        );
    }

    // Figures.
    for d in &difficulties {
        let figure = VariantFigure {
            file: format!("robustness-{d}.png"),
            alt: format!("Robustness on {d}"),
            caption: format!(
                "Robustness on {d}: a dot per run; fault impact and recovered fitness are its medians over the perturbations"
            ),
            panels: &[
                (Metric::ReevaluatedFitness, "nominal fitness (re-evaluated)"),
                (Metric::FaultImpact, "fault impact"),
                (Metric::RecoveredFitness, "recovered fitness"),
            ],
        };
        let path = figure.draw(out, &algorithms, &|m, a| values(&runs, m, a, d), &mut md)?;
        figures.push(path);
    }

    // Per perturbation.
    md.push_str("### Fitness under each perturbation\n\nMean over runs of the champion's perturbed fitness, then (after the arrow) the recovered fitness; for a baseline, its fitness on the same test trials under the perturbation (a baseline has nothing to recover with).\n\n");
    for d in &difficulties {
        let _ = writeln!(md, "**{d}**\n");
        let mut header = "| Perturbation |".to_string();
        let mut rule = "|---|".to_string();
        for a in &algorithms {
            let _ = write!(header, " {a} |");
            rule.push_str("---|");
        }
        let names: Vec<&str> = baseline_nominals(baselines, d)
            .into_iter()
            .map(|(name, _)| name)
            .collect();
        for name in &names {
            let _ = write!(header, " baseline {name} |");
            rule.push_str("---|");
        }
        let _ = writeln!(md, "{header}\n{rule}");
        for p in &settings.perturbations {
            let mut line = format!("| {} |", p.name);
            for &a in &algorithms {
                let mine: Vec<&Row> = rows
                    .iter()
                    .filter(|r| {
                        variant_of(&r.experiment, r.algorithm) == a
                            && &r.difficulty == d
                            && r.perturbation == p.name
                    })
                    .collect();
                let perturbed: Vec<f64> = mine.iter().map(|r| r.perturbed).collect();
                let recovered: Vec<f64> = mine.iter().map(|r| r.recovered).collect();
                if mine.is_empty() {
                    line.push_str(" — |");
                } else {
                    let _ = write!(
                        line,
                        " {} → {} |",
                        mean_text(&perturbed),
                        mean_text(&recovered)
                    );
                }
            }
            for name in &names {
                match baselines
                    .iter()
                    .find(|b| b.baseline == *name && &b.difficulty == d && b.perturbation == p.name)
                {
                    Some(b) => {
                        let _ = write!(line, " {:.3} |", b.perturbed);
                    }
                    None => line.push_str(" — |"),
                }
            }
            let _ = writeln!(md, "{line}");
        }
        md.push('\n');
    }

    // Tests.
    md.push_str("### Statistical tests\n\nThe pairings of tables 5.1–5.5 on the re-evaluated max fitness, the fault impact and the recovered fitness (per run, medians over perturbations). Lower fault impact is better.\n\n");
    let quantities = vec![
        Metric::ReevaluatedFitness,
        Metric::FaultImpact,
        Metric::RecoveredFitness,
    ];
    let lookup = |m: Metric, a: Variant, d: &str| values(&runs, m, a, d);
    let mut all_rows: Vec<TestRow> = Vec::new();
    for spec in comparison_tables() {
        let spec = TableSpec {
            number: spec.number,
            title: spec.title,
            pairings: spec.pairings,
            metrics: quantities.clone(),
        };
        let rows = table_rows_of(&spec, &difficulties, &lookup);
        if rows.iter().all(|r| r.a.is_empty() || r.b.is_empty()) {
            continue;
        }
        md.push_str(&comparison_markdown(&spec, &rows, &difficulties).replacen(
            "### Table ",
            "### Robustness, table ",
            1,
        ));
        md.push('\n');
        all_rows.extend(rows);
    }
    md.push_str(&verdict(&all_rows));
    Ok((md, figures))
}

/// A figure of box plots, a panel per metric and a box per variant, embedded in the report.
pub(super) struct VariantFigure<'a> {
    pub file: String,
    pub alt: String,
    pub caption: String,
    /// Each panel's metric and title.
    pub panels: &'a [(Metric, &'a str)],
}

impl VariantFigure<'_> {
    /// Draws it into `out` from `values(metric, variant)` (a value per run), embeds it in
    /// `md`, and returns its path.
    pub fn draw(
        &self,
        out: &Path,
        variants: &[Variant],
        values: &dyn Fn(Metric, Variant) -> Vec<f64>,
        md: &mut String,
    ) -> Result<PathBuf> {
        let panels: Vec<BoxPanel> = self
            .panels
            .iter()
            .map(|&(metric, title)| BoxPanel {
                paired: false,
                title: title.to_string(),
                axis: metric.axis().to_string(),
                boxes: variants
                    .iter()
                    .map(|&v| (v.to_string(), values(metric, v)))
                    .collect(),
            })
            .collect();
        let path = out.join(&self.file);
        box_figure(&path, &self.caption, &panels)?;
        let _ = writeln!(md, "![{}]({})\n", self.alt, self.file);
        Ok(path)
    }
}

/// Which side a pairing's diversity is on: MAP-Elites against SSGA, heterogeneous
/// against homogeneous, allocations of archived controllers against evolved ones.
fn diverse_side(p: &Pairing) -> Option<Variant> {
    use Algorithm as A;
    if !(p.a.resampling.is_never() && p.b.resampling.is_never()) {
        return None;
    }
    let diverse_second = [
        (A::SHOM, A::MHOM),
        (A::SHET, A::MHET),
        (A::SHOM, A::SHET),
        (A::MHOM, A::MHET),
        (A::SHET, A::ASHET),
        (A::MHET, A::AMHET),
        (A::SHOM, A::ASHET),
        (A::MHOM, A::AMHET),
    ];
    diverse_second
        .contains(&(p.a.algorithm, p.b.algorithm))
        .then_some(p.b)
}

/// The paragraph: for every pairing that sets a more diverse algorithm against a less
/// diverse one, whether the diverse one lost less to the perturbations and recovered more,
/// by Mann–Whitney with Holm's correction.
fn verdict(rows: &[TestRow]) -> String {
    let mut for_diversity = Vec::new();
    let mut against = Vec::new();
    let mut untested = 0;
    for r in rows {
        if !matches!(r.metric, Metric::FaultImpact | Metric::RecoveredFitness) {
            continue;
        }
        let Some(diverse) = diverse_side(&r.pairing) else {
            continue;
        };
        let Some(p) = r.mann_whitney_holm else {
            untested += 1;
            continue;
        };
        let Some(higher) = r.higher() else { continue };
        if p >= 0.05 {
            continue;
        }
        let other = if diverse == r.pairing.a {
            r.pairing.b
        } else {
            r.pairing.a
        };
        let good_for_diverse = match r.metric {
            Metric::FaultImpact => higher != diverse,
            _ => higher == diverse,
        };
        let what = match r.metric {
            Metric::FaultImpact => "fault impact",
            _ => "recovered fitness",
        };
        let text = format!(
            "{what} on {} ({diverse} {} vs {other} {}, Holm-corrected Mann–Whitney p = {p:.3})",
            r.difficulty,
            mean_text(if diverse == r.pairing.a { &r.a } else { &r.b }),
            mean_text(if diverse == r.pairing.a { &r.b } else { &r.a }),
        );
        if good_for_diverse {
            for_diversity.push(text);
        } else {
            against.push(text);
        }
    }
    let mut md = String::from("### Did diversity buy robustness?\n\n");
    let _ = write!(
        md,
        "Over the pairings that set a more diverse algorithm (MAP-Elites, heterogeneous swarms, allocations of archived controllers) against a less diverse one, {} of the fault-impact and recovered-fitness comparisons favour the more diverse algorithm significantly and {} favour the less diverse one",
        for_diversity.len(),
        against.len()
    );
    if untested > 0 {
        let _ = write!(
            md,
            "; {untested} could not be tested (too few runs on a side)"
        );
    }
    md.push_str(". ");
    md.push_str(match (for_diversity.is_empty(), against.is_empty()) {
        (true, true) => "On these runs, diversity neither bought nor cost robustness measurably.",
        (false, true) => "On these runs, diversity bought robustness where a difference was found.",
        (true, false) => "On these runs, diversity did not buy robustness: where a difference was found, the less diverse algorithm was the more robust.",
        (false, false) => "The evidence is mixed: diversity helped in some comparisons and hurt in others.",
    });
    md.push_str("\n\n");
    for t in &for_diversity {
        let _ = writeln!(md, "- For diversity: {t}.");
    }
    for t in &against {
        let _ = writeln!(md, "- Against diversity: {t}.");
    }
    if !for_diversity.is_empty() || !against.is_empty() {
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "A fault's impact is bounded by the nominal fitness it starts from: a swarm that herds little cannot lose much. Read the impact beside the nominal fitness above.\n"
    );
    md
}

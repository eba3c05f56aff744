//! The report's section on evolving for robustness (docs/MODEL.md §19): swarms trained in
//! random environments beside those evolved in one scene, on the changes some run was
//! trained in (held in) and on those none was (held out), with the tests of the rest of
//! the report and what the numbers say.

use super::results::{Metric, ordered_difficulties, ordered_variants};
use super::robustness::VariantFigure;
use super::tables::{Pairing, TableSpec, TestRow, comparison_markdown, mean_text, table_rows_of};
use crate::analysis::measure::robustness::table::{MeasureSettings, Row, rows_by_run};
use crate::analysis::stats;
use crate::evo::genome::GenomeKind;
use crate::evo::{Algorithm, Resampling, Variant};
use crate::sim::environment::TrainingKind;
use anyhow::Result;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One run's values under the perturbations of its difficulty.
struct RunValues {
    variant: Variant,
    difficulty: String,
    nominal: f64,
    held_in: Option<f64>,
    held_out: Option<f64>,
    held_out_recovered: Option<f64>,
    /// The rule that chose its champion (`recorded`, `grid`).
    champion_rule: String,
}

/// The perturbations (other than the unperturbed scene) that some run of difficulty `d`
/// was trained in, and those that none was, in file order.
fn held_in_and_out<'a>(
    rows: &[Row],
    settings: &'a MeasureSettings,
    d: &str,
) -> (Vec<&'a str>, Vec<&'a str>) {
    settings
        .perturbations
        .iter()
        .filter(|p| !p.changes.is_empty())
        .map(|p| p.name.as_str())
        .filter(|name| {
            rows.iter()
                .any(|r| r.difficulty == d && r.perturbation == *name)
        })
        .partition(|name| {
            rows.iter()
                .any(|r| r.difficulty == d && r.perturbation == *name && r.seen)
        })
}

fn run_values(
    rows: &[Row],
    settings: &MeasureSettings,
    variant_of: &dyn Fn(&str, Algorithm) -> Variant,
) -> Vec<RunValues> {
    rows_by_run(rows)
        .into_iter()
        .map(|mine| {
            let d = &mine[0].difficulty;
            let (held_in, held_out) = held_in_and_out(rows, settings, d);
            let median = |names: &[&str], f: fn(&Row) -> f64| {
                let v: Vec<f64> = mine
                    .iter()
                    .filter(|r| names.contains(&r.perturbation.as_str()))
                    .map(|r| f(r))
                    .collect();
                stats::median(&v)
            };
            RunValues {
                variant: variant_of(&mine[0].experiment, mine[0].algorithm),
                difficulty: d.clone(),
                nominal: mine[0].nominal,
                held_in: median(&held_in, |r| r.perturbed),
                held_out: median(&held_out, |r| r.perturbed),
                held_out_recovered: median(&held_out, |r| r.recovered),
                champion_rule: mine[0].champion_rule.clone(),
            }
        })
        .collect()
}

fn values(runs: &[RunValues], metric: Metric, v: Variant, d: &str) -> Vec<f64> {
    runs.iter()
        .filter(|r| r.variant == v && r.difficulty == d)
        .filter_map(|r| match metric {
            Metric::ReevaluatedFitness => Some(r.nominal),
            Metric::HeldInFitness => r.held_in,
            Metric::HeldOutFitness => r.held_out,
            Metric::HeldOutRecovered => r.held_out_recovered,
            _ => None,
        })
        .collect()
}

const METRICS: [Metric; 4] = [
    Metric::ReevaluatedFitness,
    Metric::HeldInFitness,
    Metric::HeldOutFitness,
    Metric::HeldOutRecovered,
];

/// The comparisons among the variants measured: each one evolved for robustness
/// (randomised training, QED) against the same algorithm evolved in one scene; each
/// randomised SSGA against MAP-Elites of its genome kind evolved in one scene (evolving
/// for robustness against evolving for behavioural diversity); randomised training drawn
/// per trial against common environments; and QED against the same algorithm with
/// randomised training (two ways of evolving for robustness). A pairing is made only when
/// both sides were measured.
fn pairings(variants: &[Variant]) -> Vec<Pairing> {
    let mut found = Vec::new();
    let mut pair = |label: &'static str, a: Variant, b: Variant| {
        if variants.contains(&a) && variants.contains(&b) {
            found.push(Pairing { label, a, b });
        }
    };
    for &v in variants
        .iter()
        .filter(|v| v.training != TrainingKind::OneScene && v.search.is_none())
    {
        let trained = |training| Variant { training, ..v };
        match v.training {
            TrainingKind::Randomised => {
                pair(
                    "One scene vs randomised",
                    trained(TrainingKind::OneScene),
                    v,
                );
                let map_elites = [
                    (Algorithm::SHOM, Algorithm::MHOM),
                    (Algorithm::SHET, Algorithm::MHET),
                ]
                .into_iter()
                .find(|&(ssga, _)| v.resampling == Resampling::Never && v.algorithm == ssga)
                .map(|(_, m)| m);
                if let Some(m) = map_elites {
                    let label = match v.algorithm.genome_kind() {
                        GenomeKind::Homogeneous => "Diversity vs randomised, homogeneous",
                        _ => "Diversity vs randomised, heterogeneous",
                    };
                    pair(label, Variant::from(m), v);
                }
            }
            TrainingKind::RandomisedPerTrial => {
                pair(
                    "One scene vs randomised per trial",
                    trained(TrainingKind::OneScene),
                    v,
                );
                pair(
                    "Per trial vs common environments",
                    v,
                    trained(TrainingKind::Randomised),
                );
            }
            TrainingKind::Qed => {
                pair("One scene vs QED", trained(TrainingKind::OneScene), v);
                pair("Randomised vs QED", trained(TrainingKind::Randomised), v);
            }
            TrainingKind::OneScene => {}
        }
    }
    found
}

/// The section, or None when no run was trained in random environments; its figures are
/// written into `out`.
pub fn section(
    rows: &[Row],
    settings: &MeasureSettings,
    out: &Path,
    variant_of: &dyn Fn(&str, Algorithm) -> Variant,
) -> Result<Option<(String, Vec<PathBuf>)>> {
    let runs = run_values(rows, settings, variant_of);
    if runs
        .iter()
        .all(|r| r.variant.training == TrainingKind::OneScene)
    {
        return Ok(None);
    }
    let difficulties = ordered_difficulties(runs.iter().map(|r| r.difficulty.as_str()));
    let variants = ordered_variants(runs.iter().map(|r| r.variant));
    let mut md = String::from("## Evolving for robustness\n\n");
    md.push_str("Experiments marked -RT were evolved with randomised training in common environments: every trial of every evaluation in an environment of a grid of changes, trial t of every evaluation of a generation in the same one, so that selection compares swarms on the same changes. Those marked -RTP drew each trial's environment from its own seed, so that two swarms of a generation met different changes. Those marked -QED were evolved by quality-environment-diversity: MAP-Elites whose cells are the grid's environments, each evaluation in one drawn environment (docs/MODEL.md §19). The champion column names the rule that chose each experiment's champion (docs/MODEL.md §15): *recorded*, the highest recorded fitness (for QED, of the unperturbed cell); *grid*, of the fittest few by recorded fitness, the best mean over every environment of the grid on selection trials of its own. A perturbation is *held in* on a difficulty when some run of that difficulty was trained in it (robustness.csv's `seen`), and *held out* when none was: the question is whether evolving for robustness helps on the changes it trained for and on those the swarm never saw. Per run, each value is its champion's median over the perturbations of that kind (recovered: the recovery search's choice, on the held-out ones); nominal is its fitness on the test trials, unperturbed.\n\n");
    for d in &difficulties {
        let (held_in, held_out) = held_in_and_out(rows, settings, d);
        let _ = writeln!(
            md,
            "On {d}, held in: {}; held out: {}.\n",
            list_or_none(&held_in),
            list_or_none(&held_out)
        );
    }
    md.push_str("| Difficulty | Algorithm | Champion | Runs | Nominal | Held-in perturbed | Held-out perturbed | Held-out recovered |\n|---|---|---|---|---|---|---|---|\n");
    for d in &difficulties {
        for &v in &variants {
            let nominal = values(&runs, Metric::ReevaluatedFitness, v, d);
            if nominal.is_empty() {
                continue;
            }
            let mut rules: Vec<&str> = runs
                .iter()
                .filter(|r| r.variant == v && r.difficulty == *d)
                .map(|r| r.champion_rule.as_str())
                .collect();
            rules.sort();
            rules.dedup();
            let _ = writeln!(
                md,
                "| {d} | {v} | {} | {} | {} | {} | {} | {} |",
                rules.join(", "),
                nominal.len(),
                mean_text(&nominal),
                mean_text(&values(&runs, Metric::HeldInFitness, v, d)),
                mean_text(&values(&runs, Metric::HeldOutFitness, v, d)),
                mean_text(&values(&runs, Metric::HeldOutRecovered, v, d)),
            );
        }
    }
    md.push_str("\nMeans over runs.\n\n");

    let mut figures = Vec::new();
    for d in &difficulties {
        let figure = VariantFigure {
            file: format!("training-{d}.png"),
            alt: format!("Evolving for robustness on {d}"),
            caption: format!(
                "Evolving for robustness on {d}: a dot per run, medians over each kind of perturbation"
            ),
            panels: &[
                (Metric::ReevaluatedFitness, "nominal"),
                (Metric::HeldInFitness, "held-in perturbed"),
                (Metric::HeldOutFitness, "held-out perturbed"),
                (Metric::HeldOutRecovered, "held-out recovered"),
            ],
        };
        let path = figure.draw(out, &variants, &|m, v| values(&runs, m, v, d), &mut md)?;
        figures.push(path);
    }

    let spec = TableSpec {
        number: "R.1",
        title: "Evolving for robustness (randomised training, QED) against one scene, against behavioural diversity and QED against randomised training (beyond the thesis)",
        pairings: pairings(&variants),
        metrics: METRICS.to_vec(),
    };
    let lookup = |m: Metric, v: Variant, d: &str| values(&runs, m, v, d);
    let tests = table_rows_of(&spec, &difficulties, &lookup);
    if spec.pairings.is_empty() {
        md.push_str("No experiment trained in random environments has a counterpart evolved in one scene to be compared with.\n\n");
    } else {
        md.push_str(&comparison_markdown(&spec, &tests, &difficulties));
        md.push('\n');
    }
    md.push_str(&verdict(&tests));
    Ok(Some((md, figures)))
}

/// Of the comparisons on `metric` against a side evolved in one scene, how many found the
/// side evolved for robustness significantly higher, and how many lower (Mann–Whitney,
/// Holm-corrected).
fn significant_against_one_scene(tests: &[TestRow], metric: Metric) -> (usize, usize) {
    let (mut higher, mut lower) = (0, 0);
    for t in tests
        .iter()
        .filter(|t| t.metric == metric && t.pairing.a.training == TrainingKind::OneScene)
    {
        if let (Some(p), Some(h)) = (t.mann_whitney_holm, t.higher())
            && p < 0.05
        {
            if h == t.pairing.b {
                higher += 1;
            } else {
                lower += 1;
            }
        }
    }
    (higher, lower)
}

fn list_or_none(names: &[&str]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// What the tests say, comparison by comparison: on held-out changes, did the side evolved
/// for robustness do better, worse, or no differently (Mann–Whitney, Holm-corrected within
/// the table), and what did it cost in nominal fitness. Only comparisons against a side
/// evolved in one scene are counted as wins or losses; QED against randomised training is
/// listed beside them.
fn verdict(tests: &[TestRow]) -> String {
    let mut md = String::from("### Did evolving for robustness pay?\n\n");
    let find = |metric: Metric, p: &Pairing, d: &str| {
        tests.iter().find(|t| {
            t.metric == metric && t.pairing.a == p.a && t.pairing.b == p.b && t.difficulty == d
        })
    };
    let mut wins = 0;
    let mut losses = 0;
    let mut lines = Vec::new();
    for t in tests.iter().filter(|t| t.metric == Metric::HeldOutFitness) {
        let said = |row: Option<&TestRow>| -> String {
            let Some(r) = row else {
                return "not measured".into();
            };
            let (ma, mb) = (mean_text(&r.a), mean_text(&r.b));
            match (r.mann_whitney_holm, r.higher()) {
                (Some(p), Some(h)) if p < 0.05 => {
                    format!(
                        "{} {mb} vs {ma}, {} (p = {p:.3})",
                        r.pairing.b,
                        if h == r.pairing.b { "higher" } else { "lower" }
                    )
                }
                (Some(p), _) => format!(
                    "{} {mb} vs {ma}, no significant difference (p = {p:.3})",
                    r.pairing.b
                ),
                (None, _) => format!("{} {mb} vs {ma}, too few runs to test", r.pairing.b),
            }
        };
        if let (Some(p), Some(h)) = (t.mann_whitney_holm, t.higher())
            && p < 0.05
            && t.pairing.a.training == TrainingKind::OneScene
        {
            if h == t.pairing.b {
                wins += 1;
            } else {
                losses += 1;
            }
        }
        lines.push(format!(
            "- On {}, {} vs {}: held out {}; nominal {}; held in {}.",
            t.difficulty,
            t.pairing.b,
            t.pairing.a,
            said(Some(t)),
            said(find(Metric::ReevaluatedFitness, &t.pairing, &t.difficulty)),
            said(find(Metric::HeldInFitness, &t.pairing, &t.difficulty)),
        ));
    }
    let compared = tests
        .iter()
        .filter(|t| {
            t.metric == Metric::HeldOutFitness && t.pairing.a.training == TrainingKind::OneScene
        })
        .count();
    let _ = write!(
        md,
        "Of {compared} comparisons on held-out changes against a swarm evolved in one scene, evolving for robustness was significantly better in {wins} and significantly worse in {losses} (Mann–Whitney, Holm-corrected within table R.1). "
    );
    md.push_str(match (wins, losses) {
        _ if compared == 0 => "There is nothing to compare.",
        (0, 0) => "On these runs, evolving for robustness neither helped nor hurt measurably on changes the swarms never saw.",
        (_, 0) => "On these runs, evolving for robustness paid on changes the swarms never saw.",
        (0, _) => "On these runs, evolving for robustness did worse on changes the swarms never saw.",
        _ => "The evidence is mixed.",
    });
    let (held_in_wins, held_in_losses) =
        significant_against_one_scene(tests, Metric::HeldInFitness);
    let (nominal_wins, nominal_losses) =
        significant_against_one_scene(tests, Metric::ReevaluatedFitness);
    let _ = write!(
        md,
        " On the changes it was trained in (held in) it was significantly better in {held_in_wins} and worse in {held_in_losses} of the same comparisons, and unperturbed (nominal) better in {nominal_wins} and worse in {nominal_losses}."
    );
    md.push_str(" Each comparison, with what it cost in nominal fitness and what it did on the changes it was trained in:\n\n");
    for l in lines {
        let _ = writeln!(md, "{l}");
    }
    md.push('\n');
    md
}

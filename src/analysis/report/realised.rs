//! The report's section on what recovery realises (docs/MODEL.md §15): per algorithm and
//! difficulty, what a run's archive or population holds beyond its champion under a
//! change (the oracle's gain, oracle − perturbed), and what fraction of it each search
//! realises ((recovered − perturbed) / (oracle − perturbed)), over the (run,
//! perturbation) pairs whose gain is worth realising.

use super::results::{Metric, ordered_difficulties, ordered_variants};
use super::tables::{
    Pairing, TableSpec, comparison_markdown, comparison_tables, mean_text, table_rows_of,
};
use crate::analysis::measure::robustness::table::{MeasureSettings, Row, rows_by_run};
use crate::analysis::stats;
use crate::evo::{Algorithm, Variant};
use std::fmt::Write;

/// The oracle gain from which a pair counts in the realised fractions: below it the
/// archive holds too little beyond the champion for a fraction of it to mean much.
pub const WORTH_REALISING: f64 = 0.1;

/// A row measured under a change (not the unperturbed scene), with its oracle.
struct Pair<'a> {
    row: &'a Row,
    oracle: f64,
}

impl Pair<'_> {
    fn held(&self) -> f64 {
        self.oracle - self.row.perturbed
    }

    /// The fraction of the oracle's gain that `recovered` realised, when the gain is
    /// worth realising.
    fn realised(&self, recovered: f64) -> Option<f64> {
        (self.held() >= WORTH_REALISING).then(|| (recovered - self.row.perturbed) / self.held())
    }
}

/// The fitness on the test trials of `search`'s choice in `row`: its own column, or the
/// row's recovered fitness when the row's search was it.
fn searched(row: &Row, search: &str) -> Option<f64> {
    let own = match search {
        "racing" => row.racing,
        _ => row.ite,
    };
    own.or((row.search == search).then_some(row.recovered))
}

/// One run's values.
struct RunValues {
    variant: Variant,
    difficulty: String,
    held: Option<f64>,
    realised: Option<f64>,
}

fn pairs<'a>(rows: &[&'a Row], settings: &MeasureSettings) -> Vec<Pair<'a>> {
    let unperturbed = |name: &str| {
        settings
            .perturbations
            .iter()
            .any(|p| p.name == name && p.changes.is_empty())
    };
    rows.iter()
        .filter(|r| !unperturbed(&r.perturbation))
        .filter_map(|r| r.oracle.map(|oracle| Pair { row: r, oracle }))
        .collect()
}

fn percent_text(v: &[f64]) -> String {
    stats::mean(v).map_or("—".into(), |m| format!("{:.0}%", 100.0 * m))
}

/// The section, or None when no row holds the oracle.
pub fn section(
    rows: &[Row],
    settings: &MeasureSettings,
    variant_of: &dyn Fn(&str, Algorithm) -> Variant,
) -> Option<String> {
    if rows.iter().all(|r| r.oracle.is_none()) {
        return None;
    }
    let by_run = rows_by_run(rows);
    let runs: Vec<RunValues> = by_run
        .iter()
        .map(|mine| {
            let p = pairs(mine, settings);
            let held: Vec<f64> = p.iter().map(|p| p.held()).collect();
            let realised: Vec<f64> = p
                .iter()
                .filter_map(|p| p.realised(p.row.recovered))
                .collect();
            RunValues {
                variant: variant_of(&mine[0].experiment, mine[0].algorithm),
                difficulty: mine[0].difficulty.clone(),
                held: stats::median(&held),
                realised: stats::mean(&realised),
            }
        })
        .collect();
    let difficulties = ordered_difficulties(runs.iter().map(|r| r.difficulty.as_str()));
    let variants = ordered_variants(runs.iter().map(|r| r.variant));
    let search = settings.search.name();
    let oracle_trials = settings.oracle.unwrap_or(0);
    let mut md = String::from("## What the archive holds, and what recovery realises\n\n");
    let _ = writeln!(
        md,
        "Under each change, the *oracle* is the run's candidate best on {oracle_trials} selection trials of its own, scored on the test trials: the most a search of the archive (or population) could recover. What the archive *holds* is oracle − perturbed; a search *realises* (recovered − perturbed) / (oracle − perturbed) of it. Two searches are measured in every row, each within {} evaluations of the run's trials: racing (successive halving over the candidates of highest prior, on trials common to them) and ITE (Intelligent Trial and Error in the archive's own space); the row's recovered fitness is `{search}`'s. docs/MODEL.md §15 states them. Means over the (run, perturbation) pairs of each algorithm and difficulty, the unperturbed scene left out; the realised fractions over the pairs whose oracle gain is at least {WORTH_REALISING}, and *seen* over those whose perturbation the run's training covered.\n",
        settings.budget
    );
    md.push_str(&format!("| Difficulty | Algorithm | Runs | Perturbed | Racing | ITE | Oracle | Held | Pairs ≥ {WORTH_REALISING} | Realised (racing) | Realised (ITE) | Seen pairs | Realised on seen (racing) | Realised on seen (ITE) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"));
    let mut all_racing = Vec::new();
    let mut all_ite = Vec::new();
    for d in &difficulties {
        for &v in &variants {
            let mine: Vec<&Vec<&Row>> = by_run
                .iter()
                .filter(|r| {
                    r[0].difficulty == *d && variant_of(&r[0].experiment, r[0].algorithm) == v
                })
                .collect();
            if mine.is_empty() {
                continue;
            }
            let p: Vec<Pair> = mine.iter().flat_map(|r| pairs(r, settings)).collect();
            let column =
                |f: &dyn Fn(&Pair) -> Option<f64>| -> Vec<f64> { p.iter().filter_map(f).collect() };
            let racing = |p: &Pair| searched(p.row, "racing");
            let ite = |p: &Pair| searched(p.row, "ite");
            let realised = |of: &dyn Fn(&Pair) -> Option<f64>, seen_only: bool| {
                column(&|p| {
                    if seen_only && !p.row.seen {
                        return None;
                    }
                    of(p).and_then(|r| p.realised(r))
                })
            };
            let (raced, ited) = (realised(&racing, false), realised(&ite, false));
            all_racing.extend(&raced);
            all_ite.extend(&ited);
            let seen = realised(&racing, true);
            let _ = writeln!(
                md,
                "| {d} | {v} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                mine.len(),
                mean_text(&column(&|p| Some(p.row.perturbed))),
                mean_text(&column(&racing)),
                mean_text(&column(&ite)),
                mean_text(&column(&|p| Some(p.oracle))),
                mean_text(&column(&|p| Some(p.held()))),
                raced.len().max(ited.len()),
                percent_text(&raced),
                percent_text(&ited),
                seen.len().max(realised(&ite, true).len()),
                percent_text(&seen),
                percent_text(&realised(&ite, true)),
            );
        }
    }
    md.push('\n');
    let _ = writeln!(
        md,
        "Over every pair whose oracle gain is at least {WORTH_REALISING} ({} of them), racing realised {} of what the archive held on average and ITE {}.\n",
        all_racing.len().max(all_ite.len()),
        percent_text(&all_racing),
        percent_text(&all_ite)
    );

    let values = |m: Metric, v: Variant, d: &str| -> Vec<f64> {
        runs.iter()
            .filter(|r| r.variant == v && r.difficulty == d)
            .filter_map(|r| match m {
                Metric::HeldByArchive => r.held,
                Metric::RealisedFraction => r.realised,
                _ => None,
            })
            .collect()
    };
    let mut pairings: Vec<Pairing> = Vec::new();
    for p in comparison_tables().into_iter().flat_map(|t| t.pairings) {
        let known = pairings.iter().any(|q| q.a == p.a && q.b == p.b);
        if !known && variants.contains(&p.a) && variants.contains(&p.b) {
            pairings.push(p);
        }
    }
    if pairings.is_empty() {
        md.push_str("No two measured algorithms form a pairing of the thesis' tables to be compared on what their archives hold.\n");
        return Some(md);
    }
    let spec = TableSpec {
        number: "R.2",
        title: "What the archive holds and what recovery realises, per run, in the thesis' pairings (beyond the thesis)",
        pairings,
        metrics: vec![Metric::HeldByArchive, Metric::RealisedFraction],
    };
    let tests = table_rows_of(&spec, &difficulties, &values);
    md.push_str(&comparison_markdown(&spec, &tests, &difficulties));
    md.push_str("\nPer run: the median over its perturbations of what its archive held, and the mean of its realised fractions over the pairs whose gain is worth realising.\n");
    Some(md)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::measure::robustness::champion::ChampionSettings;
    use crate::analysis::measure::robustness::recovery::SearchKind;
    use crate::sim::SIMULATION_VERSION;
    use crate::sim::perturbation::Perturbation;

    fn row(run: u32, perturbation: &str, values: [f64; 4]) -> Row {
        let [perturbed, recovered, racing, oracle] = values;
        Row {
            experiment: "mhom-easy".into(),
            run,
            perturbation: perturbation.into(),
            nominal: 0.9,
            perturbed,
            recovered,
            trials: 10,
            budget: 4,
            algorithm: Algorithm::MHOM,
            difficulty: "easy".into(),
            archive_fitness: 0.95,
            recovered_choice: "cell 1-1-1".into(),
            seen: false,
            champion_rule: "recorded".into(),
            champion: "cell 0-0-0".into(),
            search: "ite".into(),
            racing: Some(racing),
            racing_choice: "champion".into(),
            ite: Some(recovered),
            ite_choice: "cell 1-1-1".into(),
            oracle: Some(oracle),
            oracle_choice: "cell 2-2-2".into(),
        }
    }

    #[test]
    fn the_realised_fractions_are_over_the_pairs_worth_realising() {
        let noise = Perturbation {
            name: "noise".into(),
            about: String::new(),
            changes: vec![crate::sim::perturbation::TimedChange {
                from_step: 0,
                change: crate::sim::perturbation::Change::SensorNoise { sigma: 0.3 },
            }],
        };
        let mut slow = noise.clone();
        slow.name = "slow".into();
        let settings = MeasureSettings {
            simulation_version: SIMULATION_VERSION,
            seed: 1,
            trials: 10,
            budget: 4,
            perturbations: vec![Perturbation::none(), noise, slow],
            baselines: Vec::new(),
            champion: ChampionSettings::recorded(),
            search: SearchKind::Ite,
            both_searches: true,
            oracle: Some(30),
        };
        // Run 0 under noise: held 0.4, ite realises 0.3 / 0.4, racing 0.1 / 0.4. Under
        // slow: held 0.05, below 0.1, so out of the fractions. The unperturbed row is out
        // of everything.
        let rows = vec![
            row(0, "nominal", [0.9, 0.9, 0.9, 0.95]),
            row(0, "noise", [0.2, 0.5, 0.3, 0.6]),
            row(0, "slow", [0.5, 0.5, 0.5, 0.55]),
        ];
        let md = section(&rows, &settings, &|_, a| Variant::from(a)).unwrap();
        assert!(
            md.contains(
                "| easy | MHOM | 1 | 0.350 | 0.400 | 0.500 | 0.575 | 0.225 | 1 | 25% | 75% | 0 | — | — |"
            ),
            "{md}"
        );
        assert!(
            md.contains(
                "(1 of them), racing realised 25% of what the archive held on average and ITE 75%"
            ),
            "{md}"
        );
        let without: Vec<Row> = rows
            .into_iter()
            .map(|r| Row { oracle: None, ..r })
            .collect();
        assert!(section(&without, &settings, &|_, a| Variant::from(a)).is_none());
    }
}

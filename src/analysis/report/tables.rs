//! The study's tables (thesis tables 5.1–5.6) as Markdown: pairwise tests at the final
//! generation, the ranking of final means, and this implementation beside the thesis.

use super::results::{BatchResults, Metric};
use crate::analysis::measure::robustness::baselines::Yardstick;
use crate::analysis::stats::{self, MannWhitney, TTest};
use crate::evo::{Algorithm, Variant};
use crate::experiment::csv_file::parse_rows;
use std::fmt::Write;

/// One pairing of a table, e.g. "Homogeneous: SHOM vs MHOM".
#[derive(Clone, Copy, Debug)]
pub struct Pairing {
    pub label: &'static str,
    pub a: Variant,
    pub b: Variant,
}

#[derive(Clone, Debug)]
pub struct TableSpec {
    pub number: &'static str,
    pub title: &'static str,
    pub pairings: Vec<Pairing>,
    pub metrics: Vec<Metric>,
}

/// The five comparison tables of the thesis, in its layout.
pub fn comparison_tables() -> Vec<TableSpec> {
    let core = vec![Metric::ArchiveSize, Metric::MaxFitness, Metric::QdScore];
    let p = |label, a: Algorithm, b: Algorithm| Pairing {
        label,
        a: a.into(),
        b: b.into(),
    };
    vec![
        TableSpec {
            number: "5.1",
            title: "Behaviour evolution: SSGA vs MAP-Elites",
            pairings: vec![
                p("Homogeneous", Algorithm::SHOM, Algorithm::MHOM),
                p("Heterogeneous", Algorithm::SHET, Algorithm::MHET),
            ],
            metrics: core.clone(),
        },
        TableSpec {
            number: "5.2",
            title: "Behaviour evolution: homogeneous vs heterogeneous",
            pairings: vec![
                p("SSGA", Algorithm::SHOM, Algorithm::SHET),
                p("MAP-Elites", Algorithm::MHOM, Algorithm::MHET),
            ],
            metrics: core.clone(),
        },
        TableSpec {
            number: "5.3",
            title: "Allocation evolution: SSGA vs MAP-Elites reference archives",
            pairings: vec![p("Heterogeneous", Algorithm::ASHET, Algorithm::AMHET)],
            metrics: Metric::ALL.to_vec(),
        },
        TableSpec {
            number: "5.4",
            title: "Heterogeneous behaviour evolution vs allocation evolution",
            pairings: vec![
                p("SSGA", Algorithm::SHET, Algorithm::ASHET),
                p("MAP-Elites", Algorithm::MHET, Algorithm::AMHET),
            ],
            metrics: core.clone(),
        },
        TableSpec {
            number: "5.5",
            title: "Homogeneous behaviour evolution vs allocation evolution",
            pairings: vec![
                p("SSGA", Algorithm::SHOM, Algorithm::ASHET),
                p("MAP-Elites", Algorithm::MHOM, Algorithm::AMHET),
            ],
            metrics: core,
        },
    ]
}

/// One test of a table: a metric, a pairing, a difficulty.
#[derive(Clone, Debug)]
pub struct TestRow {
    pub metric: Metric,
    pub pairing: Pairing,
    pub difficulty: String,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub student: Option<TTest>,
    pub welch: Option<TTest>,
    pub mann_whitney: Option<MannWhitney>,
    pub welch_holm: Option<f64>,
    pub mann_whitney_holm: Option<f64>,
}

impl TestRow {
    /// The algorithm with the higher mean (None when a side has no runs or they tie).
    pub fn higher(&self) -> Option<Variant> {
        let (ma, mb) = (stats::mean(&self.a)?, stats::mean(&self.b)?);
        if ma > mb {
            Some(self.pairing.a)
        } else if mb > ma {
            Some(self.pairing.b)
        } else {
            None
        }
    }
}

/// The rows of a table of final metrics, Holm's correction applied within it (per test).
pub fn table_rows(spec: &TableSpec, results: &BatchResults) -> Vec<TestRow> {
    let finals = |metric, alg, difficulty: &str| {
        results
            .get(alg, difficulty)
            .map(|e| e.finals(metric))
            .unwrap_or_default()
    };
    table_rows_of(spec, &results.difficulties(), &finals)
}

/// The rows of a table of any per-run values (`values(metric, algorithm, difficulty)`, one
/// per run), Holm's correction applied within it (per test).
pub fn table_rows_of(
    spec: &TableSpec,
    difficulties: &[String],
    values: &dyn Fn(Metric, Variant, &str) -> Vec<f64>,
) -> Vec<TestRow> {
    let mut rows = Vec::new();
    for &metric in &spec.metrics {
        for &pairing in &spec.pairings {
            for difficulty in difficulties {
                let (a, b) = (
                    values(metric, pairing.a, difficulty),
                    values(metric, pairing.b, difficulty),
                );
                rows.push(TestRow {
                    metric,
                    pairing,
                    difficulty: difficulty.to_string(),
                    student: stats::student_t_test(&a, &b),
                    welch: stats::welch_t_test(&a, &b),
                    mann_whitney: stats::mann_whitney_u(&a, &b),
                    a,
                    b,
                    welch_holm: None,
                    mann_whitney_holm: None,
                });
            }
        }
    }
    let correct =
        |rows: &mut Vec<TestRow>, p: fn(&TestRow) -> Option<f64>, set: fn(&mut TestRow, f64)| {
            let tested: Vec<usize> = (0..rows.len()).filter(|&k| p(&rows[k]).is_some()).collect();
            let ps: Vec<f64> = tested.iter().map(|&k| p(&rows[k]).unwrap()).collect();
            if let Some(adjusted) = stats::holm(&ps) {
                for (&k, q) in tested.iter().zip(adjusted) {
                    set(&mut rows[k], q);
                }
            }
        };
    correct(
        &mut rows,
        |r| r.welch.map(|t| t.p_value),
        |r, q| r.welch_holm = Some(q),
    );
    correct(
        &mut rows,
        |r| r.mann_whitney.map(|m| m.p_value),
        |r, q| r.mann_whitney_holm = Some(q),
    );
    rows
}

const ALPHA: f64 = 0.05;

fn p_text(p: Option<f64>) -> String {
    match p {
        Some(p) if p < 1e-4 => format!("{p:.1e}"),
        Some(p) => format!("{p:.4}"),
        None => "—".into(),
    }
}

fn mark(p: Option<f64>) -> &'static str {
    match p {
        Some(p) if p < ALPHA => "✓",
        Some(_) => "×",
        None => "",
    }
}

fn difficulty_letter(d: &str) -> String {
    let mut c = d.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

/// A table in the thesis' layout (higher side, ✓ for p < 0.05 by Student's t-test, as the
/// thesis used), then every test in full.
pub fn comparison_markdown(spec: &TableSpec, rows: &[TestRow], difficulties: &[String]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "### Table {}: {}\n", spec.number, spec.title);
    let mut header = "| Metric |".to_string();
    let mut rule = "|---|".to_string();
    for p in &spec.pairings {
        for d in difficulties {
            let _ = write!(
                header,
                " {} {} vs {}, {} |",
                p.label,
                p.a,
                p.b,
                difficulty_letter(d)
            );
            rule.push_str("---|");
        }
    }
    let _ = writeln!(md, "{header}\n{rule}");
    for &metric in &spec.metrics {
        let mut line = format!("| {} |", metric.title());
        for p in &spec.pairings {
            for d in difficulties {
                let row = rows.iter().find(|r| {
                    r.metric == metric
                        && r.pairing.a == p.a
                        && r.pairing.b == p.b
                        && &r.difficulty == d
                });
                let cell = match row {
                    Some(r) if r.a.is_empty() || r.b.is_empty() => "no runs".to_string(),
                    Some(r) => match r.higher() {
                        Some(h) => format!("{h} ↑ {}", mark(r.student.map(|t| t.p_value))),
                        None => "equal".to_string(),
                    },
                    None => "—".to_string(),
                };
                let _ = write!(line, " {cell} |");
            }
        }
        let _ = writeln!(md, "{line}");
    }
    let _ = writeln!(
        md,
        "\n✓: p < 0.05 by Student's two-sample t-test (equal variances, uncorrected: the thesis' test); ×: not significant. The tests in full, with Welch's t-test and Mann–Whitney U (two-sided, normal approximation with tie and continuity corrections) and Holm's correction within this table:\n"
    );
    let _ = writeln!(
        md,
        "| Metric | Comparison | Difficulty | n | Mean A | Mean B | Higher | Student p | Welch p | Welch p (Holm) | U | M–W p | M–W p (Holm) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let mean = |v: &[f64]| stats::mean(v).map_or("—".into(), |m| format!("{m:.3}"));
        let _ = writeln!(
            md,
            "| {} | {} vs {} | {} | {}/{} | {} | {} | {} | {} {} | {} | {} {} | {} | {} | {} {} |",
            r.metric.title(),
            r.pairing.a,
            r.pairing.b,
            r.difficulty,
            r.a.len(),
            r.b.len(),
            mean(&r.a),
            mean(&r.b),
            r.higher().map_or("—".into(), |h| h.to_string()),
            p_text(r.student.map(|t| t.p_value)),
            mark(r.student.map(|t| t.p_value)),
            p_text(r.welch.map(|t| t.p_value)),
            p_text(r.welch_holm),
            mark(r.welch_holm),
            r.mann_whitney.map_or("—".into(), |m| format!("{}", m.u)),
            p_text(r.mann_whitney.map(|m| m.p_value)),
            p_text(r.mann_whitney_holm),
            mark(r.mann_whitney_holm),
        );
    }
    md
}

/// Table 5.6: algorithms ranked by final mean, per metric and difficulty; below the ranks,
/// each baseline's fitness on each difficulty's test trials (the yardsticks), under max
/// fitness (a baseline has no archive).
pub fn ranking_markdown(results: &BatchResults, yardsticks: &[Yardstick]) -> String {
    let metrics = [Metric::ArchiveSize, Metric::MaxFitness, Metric::QdScore];
    let difficulties = results.difficulties();
    let mut md = String::from(
        "### Table 5.6: Ranking by final mean\n\nEach cell: algorithm, mean over runs at the final generation, then median and interquartile range.\n\n",
    );
    let mut header = "| Rank |".to_string();
    let mut rule = "|---|".to_string();
    for m in metrics {
        for d in &difficulties {
            let _ = write!(header, " {} {} |", m.title(), difficulty_letter(d));
            rule.push_str("---|");
        }
    }
    let _ = writeln!(md, "{header}\n{rule}");
    let columns: Vec<Vec<String>> = metrics
        .iter()
        .flat_map(|&m| difficulties.iter().map(move |d| (m, d.clone())))
        .map(|(m, d)| {
            let mut ranked: Vec<(Variant, f64, f64, f64)> = results
                .variants()
                .into_iter()
                .filter_map(|a| {
                    let v = results.get(a, &d)?.finals(m);
                    Some((a, stats::mean(&v)?, stats::median(&v)?, stats::iqr(&v)?))
                })
                .collect();
            ranked.sort_by(|x, y| y.1.total_cmp(&x.1));
            ranked
                .iter()
                .map(|(a, mean, med, iqr)| format!("{a} {mean:.2} ({med:.2}, {iqr:.2})"))
                .collect()
        })
        .collect();
    let depth = columns.iter().map(Vec::len).max().unwrap_or(0);
    for rank in 0..depth {
        let mut line = format!("| #{} |", rank + 1);
        for c in &columns {
            let _ = write!(line, " {} |", c.get(rank).map_or("", String::as_str));
        }
        let _ = writeln!(md, "{line}");
    }
    let names = crate::analysis::measure::robustness::baselines::names(yardsticks);
    for name in &names {
        let mut line = format!("| baseline {name} |");
        for m in metrics {
            for d in &difficulties {
                let y = yardsticks
                    .iter()
                    .find(|y| y.baseline == *name && &y.difficulty == d);
                match (m, y) {
                    (Metric::MaxFitness, Some(y)) => {
                        let _ = write!(line, " {:.2} ({} trials) |", y.fitness, y.trials);
                    }
                    _ => line.push_str(" — |"),
                }
            }
        }
        let _ = writeln!(md, "{line}");
    }
    if !names.is_empty() {
        md.push_str("\nThe baselines are hand-designed controllers (docs/MODEL.md §16), each scored once on fresh test trials; the algorithms' max fitness is the best of their archive's noisy 3-trial estimates, which flatters them (the robustness section re-evaluates it on the same test trials).\n");
    }
    md
}

/// A published final mean of the thesis' table 5.6.
#[derive(Clone, Debug, PartialEq)]
pub struct PublishedMean {
    pub metric: String,
    pub difficulty: String,
    pub algorithm: Algorithm,
    pub mean: f64,
}

/// The thesis' table 5.6, from `data/thesis-table-5.6.csv`.
pub fn thesis_means() -> Vec<PublishedMean> {
    const TEXT: &str = include_str!("../../../data/thesis-table-5.6.csv");
    #[derive(serde::Deserialize)]
    struct Row {
        metric: String,
        difficulty: String,
        algorithm: String,
        mean: f64,
    }
    let path = std::path::Path::new("data/thesis-table-5.6.csv");
    let known = |r: &Row| {
        let metric = Metric::ALL.iter().any(|m| m.key() == r.metric);
        let algorithm = r.algorithm.parse::<Algorithm>().is_ok();
        (!(metric && algorithm)).then(|| format!("unknown metric or algorithm in {}", r.metric))
    };
    parse_rows(
        path,
        TEXT.as_bytes(),
        Some(&["metric", "difficulty", "algorithm", "mean"]),
        known,
    )
    .expect("data/thesis-table-5.6.csv is built in and valid")
    .into_iter()
    .map(|r| PublishedMean {
        algorithm: r.algorithm.parse().expect("checked above"),
        metric: r.metric,
        difficulty: r.difficulty,
        mean: r.mean,
    })
    .collect()
}

/// This implementation's final means beside the thesis' published ones: every published
/// mean (those without runs marked so) or, unless `all`, only those with runs.
pub fn thesis_comparison_markdown(results: &BatchResults, all: bool) -> String {
    let mut md = String::from(
        "### This implementation against the thesis (table 5.6)\n\nThe thesis' numbers come from its own code, with the defects docs/MODEL.md §12 lists and fixes: they are a neighbourhood to land in, not digits to match.\n\n| Metric | Difficulty | Algorithm | Thesis | This implementation | Runs | Difference |\n|---|---|---|---|---|---|---|\n",
    );
    for p in thesis_means() {
        let metric = Metric::ALL
            .into_iter()
            .find(|m| m.key() == p.metric)
            .expect("known metric");
        let ours = results
            .get(p.algorithm, &p.difficulty)
            .map(|e| e.finals(metric));
        if ours.is_none() && !all {
            continue;
        }
        let (value, n, diff) = match ours
            .as_deref()
            .and_then(|v| stats::mean(v).map(|m| (m, v.len())))
        {
            Some((m, n)) => (
                format!("{m:.2}"),
                n.to_string(),
                format!("{:+.2}", m - p.mean),
            ),
            None => ("—".into(), "0".into(), "—".into()),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {value} | {n} | {diff} |",
            metric.title(),
            p.difficulty,
            p.algorithm,
            p.mean
        );
    }
    md
}

/// A table cell of the mean of `v` to three decimals, "—" when `v` is empty.
pub fn mean_text(v: &[f64]) -> String {
    stats::mean(v).map_or("—".into(), |m| format!("{m:.3}"))
}

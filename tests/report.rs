//! `sheepdog report` over real (small) batches: every file written, tables built from the
//! runs' own numbers, incomplete results reported as such, corrupt files refused by name.

mod common;

use common::files::in_crate;
use common::setup::stopping_after;
use common::spawn::{run, run_ok, sheepdog};
use sheepdog::analysis::report::results::{Metric, read_batch, read_metrics};
use sheepdog::analysis::report::write_report;
use sheepdog::analysis::stats;
use sheepdog::experiment::run::metrics::MetricsRow;
use sheepdog::experiment::study::batch::{
    BatchObserver, BatchOptions, PlannedRun, plan, run_batch,
};
use sheepdog::experiment::{RunDir, RunStatus, load_study};
use std::path::{Path, PathBuf};

struct Silent;
impl BatchObserver for Silent {
    fn run_started(&mut self, _: usize, _: usize, _: &PlannedRun, _: &RunStatus) {}
    fn generation(&mut self, _: &MetricsRow, _: &sheepdog::evo::Evolution, _: &PlannedRun) {}
    fn run_ended(&mut self, _: usize, _: usize, _: &PlannedRun, _: bool) {}
}

/// A batch of `names` from the shipped study: 2 runs of 3 generations of 6 individuals.
fn small_batch(out: &Path, names: &[&str]) {
    let study = load_study(&in_crate("scenes/study.ron")).unwrap();
    let options = BatchOptions {
        runs: Some(2),
        generations: Some(3),
        population: Some(6),
        only: Some(names.iter().map(|s| s.to_string()).collect()),
        run: None,
    };
    run_batch(&plan(&study, out, &options).unwrap(), &mut Silent, None).unwrap();
}

fn final_mean(dir: &Path, experiment: &str, column: Metric) -> f64 {
    let values: Vec<f64> = (0..2)
        .map(|k| {
            let rows =
                read_metrics(&dir.join(experiment).join(format!("run-{k}/metrics.csv"))).unwrap();
            column.of(rows.last().unwrap()).unwrap()
        })
        .collect();
    values.iter().sum::<f64>() / 2.0
}

#[test]
fn a_report_over_a_small_batch_writes_every_file_from_the_runs_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    small_batch(
        &runs,
        &["shom-easy", "mhom-easy", "ashet-easy", "amhet-easy"],
    );
    let out = tmp.path().join("report");
    let report = write_report(&runs, &out).unwrap();
    let md = std::fs::read_to_string(&report.markdown).unwrap();
    for file in [
        "trend-archive-size.png",
        "trend-max-fitness.png",
        "trend-qd-score.png",
        "trend-unique-behaviours.png",
        "archive-shom-easy.png",
        "archive-mhom-easy.png",
        "archive-ashet-easy.png",
        "archive-amhet-easy.png",
    ] {
        let path = out.join(file);
        let bytes = std::fs::read(&path).unwrap_or_else(|_| panic!("{file} is written"));
        assert_eq!(&bytes[1..4], b"PNG", "{file} is a PNG");
        assert!(md.contains(&format!("]({file})")), "REPORT.md links {file}");
    }
    // The best champion's trial beside its experiment's archive, as an animation that
    // decodes (tests/animation.rs checks its pixels).
    let gif = out.join("champion-easy.gif");
    let decoder = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(&gif).unwrap())
        .unwrap();
    assert_eq!((decoder.width(), decoder.height()), (360, 360));
    assert_eq!(
        decoder.into_iter().count(),
        201,
        "800 steps, a frame every 4"
    );
    assert!(
        md.contains("](champion-easy.gif) | !["),
        "beside an archive: {md}"
    );
    let best = ["shom-easy", "mhom-easy", "ashet-easy", "amhet-easy"]
        .into_iter()
        .flat_map(|e| (0..2).map(move |k| (e, k)))
        .map(|(e, k)| {
            let archive = sheepdog::experiment::RunDir::new(&runs.join(e).join(format!("run-{k}")))
                .archive()
                .unwrap();
            (e, k, archive.best().unwrap().fitness)
        })
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .unwrap();
    assert!(
        md.contains(&format!("| easy: {} (", best.0))
            && md.contains(&format!(
                "run {}, champion of recorded fitness {:.3}",
                best.1, best.2
            )),
        "the champion shown is the best of all runs, {best:?}: {md}"
    );
    assert_eq!(report.figures.len(), 9);
    // The ranking names each algorithm with the mean of its runs' last rows.
    let mhom_size = final_mean(&runs, "mhom-easy", Metric::ArchiveSize);
    assert!(
        md.contains(&format!("MHOM {mhom_size:.2} (")),
        "ranking holds MHOM's archive size {mhom_size:.2}"
    );
    let shom_fitness = final_mean(&runs, "shom-easy", Metric::MaxFitness);
    assert!(
        md.contains(&format!("SHOM {shom_fitness:.2} (")),
        "ranking holds SHOM's max fitness"
    );
    // Table 5.1 compares SHOM and MHOM on the easy scene with the runs' values.
    let row = md
        .lines()
        .find(|l| l.starts_with("| Archive size | SHOM vs MHOM | easy | 2/2 |"))
        .expect("a 5.1 row");
    assert!(row.contains(&format!("{mhom_size:.3}")), "{row}");
    let expected_higher = if mhom_size > final_mean(&runs, "shom-easy", Metric::ArchiveSize) {
        "MHOM"
    } else {
        "SHOM"
    };
    assert!(row.contains(&format!("| {expected_higher} |")), "{row}");
    // Unique behaviours is tested for the allocation pair only.
    assert!(md.contains("| Unique behaviours | ASHET vs AMHET | easy | 2/2 |"));
    assert!(!md.contains("| Unique behaviours | SHOM vs MHOM"));
    // The thesis comparison holds the published number and ours.
    assert!(md.contains("| Archive size | easy | MHOM | 130.90 |"));
    assert!(md.contains("Missing from the study's 18 experiments"));
    assert!(md.contains("| mhom-easy | MHOM | easy | 2 | 2 | 3 of 3 |"));
}

#[test]
fn a_report_over_incomplete_results_says_what_is_missing() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    small_batch(&runs, &["mhom-easy"]);
    // A third run stopped after one generation.
    let first = RunDir::new(&runs.join("mhom-easy/run-0"));
    let experiment = first.experiment().unwrap();
    let short = RunDir::new(&runs.join("mhom-easy/run-2"));
    let mut e = experiment.clone();
    e.seed = 99;
    short
        .run(Some(&e), None, &stopping_after(1), |_, _| {})
        .unwrap();
    let report = write_report(&runs, &tmp.path().join("r")).unwrap();
    let md = std::fs::read_to_string(&report.markdown).unwrap();
    assert!(
        md.contains("| mhom-easy | MHOM | easy | 3 | 2 | 1–3 of 3 |"),
        "{md}"
    );
    assert!(md.contains("run-2 has 1 of 3 generations"), "{md}");
    assert!(report.missing.contains(&"SHOM on easy".to_string()));
    assert_eq!(report.missing.len(), 17);
    assert!(md.contains("no runs"));
    // The unfinished run still counts in the tests, by its last row.
    let results = read_batch(&runs).unwrap();
    let finals = results.experiments[0].finals(Metric::ArchiveSize);
    assert_eq!(finals.len(), 3);
    assert!(stats::mean(&finals).is_some());
}

#[test]
fn a_corrupt_metrics_file_is_refused_by_name_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    small_batch(&runs, &["shom-easy"]);
    let path: PathBuf = runs.join("shom-easy/run-1/metrics.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let broken = text.replacen(",0.", ",zero.", 1);
    std::fs::write(&path, broken).unwrap();
    let err = write_report(&runs, &tmp.path().join("r"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("run-1/metrics.csv:2:") && err.contains("not a number"),
        "{err}"
    );

    std::fs::write(&path, "generation,fitness\n1,0.5\n").unwrap();
    let err = read_metrics(&path).unwrap_err().to_string();
    assert!(
        err.contains("metrics.csv:1:") && err.contains("header"),
        "{err}"
    );

    let out = run(&["report", runs.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("metrics.csv"));
}

#[test]
fn an_empty_directory_is_refused_clearly() {
    let tmp = tempfile::tempdir().unwrap();
    let err = write_report(tmp.path(), &tmp.path().join("r"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("no runs under"), "{err}");
}

/// One run from `evolve`, or one experiment's runs, is a report too: of what applies.
#[test]
fn a_single_run_and_a_single_experiment_get_reports_of_their_own() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    small_batch(&runs, &["mhom-easy"]);
    // The experiment twice: its first report, written inside it, does not make it a study.
    for (dir, what, count) in [
        (runs.join("mhom-easy/run-1"), "one run", 1),
        (runs.join("mhom-easy"), "one experiment's runs", 2),
        (runs.join("mhom-easy"), "one experiment's runs", 2),
    ] {
        let out = dir.join("report");
        run_ok(sheepdog().args([
            "report",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]));
        let md = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
        assert!(md.contains(what), "{md}");
        assert!(
            md.contains(&format!(
                "| mhom-easy | MHOM | easy | {count} | {count} | 3 of 3 |"
            )),
            "{md}"
        );
        assert!(md.contains("archive-mhom-easy.png"));
        assert!(md.contains("need the runs of two or more"), "{md}");
        assert!(
            !md.contains("Missing from the study's 18 experiments"),
            "a run is not a study with 17 experiments missing"
        );
        // The thesis comparison keeps the rows of this experiment only.
        assert!(md.contains("| Max fitness | easy | MHOM |"), "{md}");
        assert!(!md.contains("| Max fitness | easy | SHOM |"), "{md}");
    }
}

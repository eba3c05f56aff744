//! `sheepdog robustness` (docs/MODEL.md §15): a champion's fitness comes from fresh trials,
//! not its record; a measurement resumes and refuses to mix settings; the same bits on any
//! number of threads; bad perturbation files are refused where they are wrong.

mod common;

use common::files::forge_final_population;
use common::setup::{experiment, in_pool, run_experiment, shipped_path};
use common::spawn::{assert_refused, output, run_ok, sheepdog};
use sheepdog::analysis::measure::robustness::champion::ChampionSettings;
use sheepdog::analysis::measure::robustness::measure::{Measure, test_seed};
use sheepdog::analysis::measure::robustness::recovery::SearchSettings;
use sheepdog::analysis::measure::robustness::table::{
    BASELINES_CSV, CSV, Row, read_baseline_rows, read_rows,
};
use sheepdog::analysis::measure::robustness::{Observer, Summary, measure};
use sheepdog::analysis::runs::MeasuredRun;
use sheepdog::evo::{Algorithm, Genome, Individual, trial_seed};
use sheepdog::experiment::baseline_file::load_baselines;
use sheepdog::experiment::experiment_file::default_settings;
use sheepdog::experiment::{RunDir, RunOptions};
use sheepdog::sim::baseline::Baseline;
use sheepdog::sim::network::GENES;
use sheepdog::sim::{Descriptors, Simulator, Team};
use std::path::{Path, PathBuf};

/// A small SSGA run on the easy scene in `dir`.
fn evolve(dir: &Path, seed: u64) {
    let e = experiment(Algorithm::SHOM, "easy", 6, 2, seed);
    run_experiment(dir, &e, None, RunOptions::default());
}

fn perturbation_file(dir: &Path) -> PathBuf {
    let path = dir.join("p.ron");
    std::fs::write(
        &path,
        r#"PerturbationSet(perturbations: [
    (name: "nominal", changes: []),
    (name: "all-stop", changes: [(from_step: 0, change: DogsStop(dogs: 20))]),
    (name: "all-blind", changes: [(from_step: 0, change: DogsBlind(dogs: 20))]),
    (name: "noisy", changes: [(from_step: 100, change: SensorNoise(sigma: 0.5))]),
])"#,
    )
    .unwrap();
    path
}

#[derive(Default)]
struct Seen {
    skipped: usize,
    measured: usize,
}

impl Observer for Seen {
    fn run_started(&mut self, _: usize, _: usize, _: &MeasuredRun, done: bool) {
        self.skipped += done as usize;
    }
    fn run_ended(&mut self, _: usize, _: usize, _: &[Row]) {
        self.measured += 1;
    }
}

/// The study in `study` measured into itself.
fn measured_into_itself(
    study: &Path,
    pfile: &Path,
    how: &Measure,
    stop: &dyn Fn() -> bool,
    observer: &mut dyn Observer,
) -> Summary {
    measure(study, study, Some(pfile), how, false, stop, observer).unwrap()
}

fn how(trials: u32, budget: u32) -> Measure {
    Measure {
        seed: 3,
        trials,
        search: SearchSettings::with_budget(budget),
        oracle: Some(3),
        baselines: load_baselines(None).unwrap(),
        champion: ChampionSettings::recorded(),
    }
}

#[test]
fn a_swarm_that_never_moves_is_scored_by_fresh_trials_not_by_its_record() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run-0");
    evolve(&run, 4);
    // Its population claims perfect fitness for dogs whose networks are all zero: their
    // speed and turn are 0 whatever they sense, so they never move.
    let still: Vec<Individual> = (0..6)
        .map(|k| Individual {
            genome: Genome::Weights(vec![0.0; GENES]),
            fitness: 1.0,
            descriptors: Descriptors {
                dog_dog: 0.1 * k as f64,
                dog_sheep: 0.5,
                dog_pen: 0.5,
            },
            seeds: (0..3).map(|t| trial_seed(4, 2, k, t)).collect(),
            environment: vec![],
        })
        .collect();
    forge_final_population(&run, still);
    let out = dir.path().join("out");
    let pfile = perturbation_file(dir.path());
    measure(
        &run,
        &out,
        Some(&pfile),
        &how(12, 3),
        false,
        &|| false,
        &mut Seen::default(),
    )
    .unwrap();
    let rows = read_rows(&out.join(CSV)).unwrap();
    assert_eq!(rows.len(), 4);

    // What those dogs truly score: the mean of the test trials, computed here directly.
    let scene = RunDir::new(&run).experiment().unwrap().scene;
    let sim = Simulator::new(&scene);
    let zero = [0.0; GENES];
    let truth = (0..12)
        .map(|t| {
            sim.run_trial(Team::Homogeneous(&zero), test_seed(3, t))
                .score
        })
        .sum::<f64>()
        / 12.0;
    for r in &rows {
        assert_eq!(r.archive_fitness, 1.0, "the record");
        assert_eq!(
            r.nominal, truth,
            "{}: the nominal fitness is the trials'",
            r.perturbation
        );
        // Stopped, blind or noisy, dogs that never move do exactly what they did.
        assert_eq!(r.perturbed, r.nominal, "{}", r.perturbation);
        assert_eq!(r.recovered, r.nominal, "{}", r.perturbation);
        assert_eq!((r.trials, r.budget), (12, 3));
    }
    assert!(truth < 0.5, "idle dogs pen few sheep: {truth}");

    // The baselines on the same test trials: nominal as computed directly, and with every
    // dog stopped from the start exactly the idle networks' score.
    let baselines = read_baseline_rows(&out.join(BASELINES_CSV)).unwrap();
    assert_eq!(baselines.len(), 2 * 4, "two baselines × four perturbations");
    for b in load_baselines(None).unwrap() {
        let direct = (0..12)
            .map(|t| sim.run_trial(Team::Baseline(&b), test_seed(3, t)).score)
            .sum::<f64>()
            / 12.0;
        let mine: Vec<_> = baselines
            .iter()
            .filter(|r| r.baseline == b.name())
            .collect();
        assert_eq!(mine.len(), 4);
        for r in &mine {
            assert_eq!((r.difficulty.as_str(), r.trials), ("easy", 12));
            assert_eq!(r.nominal, direct, "{} nominal", b.name());
        }
        let stopped = mine.iter().find(|r| r.perturbation == "all-stop").unwrap();
        assert_eq!(
            stopped.perturbed,
            truth,
            "{} with every dog stopped",
            b.name()
        );
    }
}

#[test]
fn a_stopped_measurement_resumes_to_the_same_rows_and_other_settings_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("study");
    evolve(&study.join("shom-easy/run-0"), 5);
    evolve(&study.join("shom-easy/run-1"), 6);
    let pfile = perturbation_file(dir.path());
    let mut seen = Seen::default();
    measured_into_itself(&study, &pfile, &how(6, 2), &|| false, &mut seen);
    assert_eq!((seen.measured, seen.skipped), (2, 0));
    let csv = study.join(CSV);
    let whole = std::fs::read_to_string(&csv).unwrap();

    // Each run's rows are in its own files too, and the study's file is their merge.
    let own = |k: u32| {
        std::fs::read_to_string(study.join(format!("shom-easy/run-{k}")).join(CSV)).unwrap()
    };
    assert_eq!(
        whole,
        own(0)
            + own(1)
                .lines()
                .skip(1)
                .map(|l| format!("{l}\n"))
                .collect::<String>()
                .as_str()
    );
    // As if stopped after the first run: the second's files missing, the merge of the
    // first only.
    for file in [CSV, "robustness.ron"] {
        std::fs::remove_file(study.join("shom-easy/run-1").join(file)).unwrap();
    }
    let first: Vec<&str> = whole
        .lines()
        .filter(|l| !l.starts_with("shom-easy,1,"))
        .collect();
    std::fs::write(&csv, first.join("\n") + "\n").unwrap();
    let mut seen = Seen::default();
    measured_into_itself(&study, &pfile, &how(6, 2), &|| false, &mut seen);
    assert_eq!(
        (seen.measured, seen.skipped),
        (1, 1),
        "only the missing run"
    );
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), whole);
    // A study measured before runs had files of their own: its rows are taken, not
    // measured again, and each run gets its files from them.
    for k in 0..2 {
        for file in [CSV, "robustness.ron"] {
            std::fs::remove_file(study.join(format!("shom-easy/run-{k}")).join(file)).unwrap();
        }
    }
    let mut seen = Seen::default();
    measured_into_itself(&study, &pfile, &how(6, 2), &|| false, &mut seen);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), whole);
    assert_eq!(
        own(1),
        std::fs::read_to_string(study.join("shom-easy/run-1").join(CSV)).unwrap()
    );
    // A stop before the second run: the first's rows merged, the second left for the next
    // measurement, and the baselines too.
    std::fs::remove_file(study.join("shom-easy/run-1").join(CSV)).unwrap();
    std::fs::remove_file(&csv).unwrap();
    let stop_after_first = std::cell::Cell::new(0);
    let stop = || {
        stop_after_first.set(stop_after_first.get() + 1);
        stop_after_first.get() > 1
    };
    let summary = measured_into_itself(&study, &pfile, &how(6, 2), &stop, &mut Seen::default());
    assert!(summary.stopped && summary.left == 1, "{}", summary.left);
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap(),
        first.join("\n") + "\n"
    );
    measured_into_itself(&study, &pfile, &how(6, 2), &|| false, &mut Seen::default());
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), whole);
    // The baselines were measured once and kept on resuming; other baseline parameters
    // are measured again without measuring the runs again.
    let baselines_csv = study.join(BASELINES_CSV);
    let measured_baselines = std::fs::read_to_string(&baselines_csv).unwrap();
    let mut other = how(6, 2);
    let Baseline::Herder(h) = &mut other.baselines[0] else {
        panic!("the first baseline is the herder")
    };
    h.gain = 2.0;
    let mut seen = Seen::default();
    measured_into_itself(&study, &pfile, &other, &|| false, &mut seen);
    assert_eq!((seen.measured, seen.skipped), (0, 2));
    let remeasured = std::fs::read_to_string(&baselines_csv).unwrap();
    assert_ne!(remeasured, measured_baselines, "the herder's rows changed");
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), whole);
    measured_into_itself(&study, &pfile, &how(6, 2), &|| false, &mut seen);
    assert_eq!(
        std::fs::read_to_string(&baselines_csv).unwrap(),
        measured_baselines
    );

    let e = measure(
        &study,
        &study,
        Some(&pfile),
        &how(7, 2),
        false,
        &|| false,
        &mut Seen::default(),
    )
    .err()
    .expect("other settings are refused");
    assert!(
        e.to_string().contains("trials") && e.to_string().contains("--force"),
        "{e}"
    );
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap(),
        whole,
        "and nothing is lost"
    );
    // A report over the study has the section and its figure.
    let report =
        sheepdog::analysis::report::write_report(&study, &dir.path().join("report")).unwrap();
    let md = std::fs::read_to_string(&report.markdown).unwrap();
    assert!(
        md.contains("## Robustness") && md.contains("robustness-easy.png"),
        "{md}"
    );
    // The baselines as yardsticks: in table 5.6 and beside the runs under perturbations.
    assert!(md.contains("| baseline herder |"), "{md}");
    assert!(md.contains("| easy | baseline strombom | — | — |"), "{md}");
    assert!(
        md.contains(" baseline herder | baseline strombom |"),
        "{md}"
    );
    assert!(dir.path().join("report/robustness-easy.png").exists());
    // The perturbation of largest mean fault impact, its fault and recovery side by side.
    let rows = sheepdog::analysis::measure::robustness::table::read_rows(&csv).unwrap();
    let impact = |name: &str| {
        let mine: Vec<f64> = rows
            .iter()
            .filter(|r| r.perturbation == name)
            .map(|r| r.fault_impact())
            .collect();
        mine.iter().sum::<f64>() / mine.len() as f64
    };
    let mut names: Vec<&str> = rows
        .iter()
        .map(|r| r.perturbation.as_str())
        .filter(|n| *n != "nominal")
        .collect();
    names.dedup();
    let worst = names
        .iter()
        .copied()
        .max_by(|a, b| impact(a).total_cmp(&impact(b)))
        .unwrap();
    assert!(
        md.contains(&format!("**easy**: {worst} (")),
        "{worst} has the largest fault impact: {md}"
    );
    assert!(md.contains("](recovery-easy.gif)"), "{md}");
    let decoder = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(dir.path().join("report/recovery-easy.gif")).unwrap())
        .unwrap();
    assert_eq!(
        (decoder.width(), decoder.height()),
        (720, 360),
        "two arenas side by side"
    );
}

#[test]
fn the_same_rows_on_one_thread_and_on_two() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run-0");
    evolve(&run, 7);
    let pfile = perturbation_file(dir.path());
    let measured = |threads: usize, out: &Path| {
        in_pool(threads, || {
            measure(
                &run,
                out,
                Some(&pfile),
                &how(8, 4),
                false,
                &|| false,
                &mut Seen::default(),
            )
        })
        .unwrap();
        std::fs::read_to_string(out.join(CSV)).unwrap()
    };
    let one = measured(1, &dir.path().join("one"));
    let two = measured(2, &dir.path().join("two"));
    assert_eq!(one, two);
    assert_eq!(
        one.lines().count(),
        5,
        "a header and a row per perturbation"
    );
}

#[test]
fn a_bad_perturbation_file_is_refused_with_its_place_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run-0");
    evolve(&run, 8);
    let pfile = dir.path().join("bad.ron");
    std::fs::write(
        &pfile,
        "PerturbationSet(perturbations: [\n  (name: \"x\", changes: [(from_step: 0, change: SensorNoise(sigma: -0.1))]),\n])\n",
    )
    .unwrap();
    let out = output(
        sheepdog()
            .args(["robustness", "--quiet", "--perturbations"])
            .arg(&pfile)
            .arg(&run),
    );
    let err = assert_refused(&out);
    assert!(
        err.contains("bad.ron:2:") && err.contains("perturbations[0].changes[0].change.sigma"),
        "{err}"
    );
    assert!(!run.join(CSV).exists());
}

#[test]
fn a_study_that_asks_for_it_ends_with_the_robustness_phase() {
    let dir = tempfile::tempdir().unwrap();
    perturbation_file(dir.path());
    let scene = shipped_path("easy");
    let study = dir.path().join("study.ron");
    let settings = ron::to_string(&default_settings()).unwrap();
    std::fs::write(
        &study,
        format!(
            "Study(runs: 1, seed: 2, settings: {settings}, experiments: [(name: \"mhom-easy\", algorithm: Mhom, scene: {:?})], robustness: Some((perturbations: Some(\"p.ron\"), trials: 4, budget: 2, seed: 9)))",
            scene.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    run_ok(
        sheepdog()
            .args([
                "batch",
                "--quiet",
                "--generations",
                "1",
                "--population",
                "6",
                "--study",
            ])
            .arg(&study)
            .arg("--out")
            .arg(&out),
    );
    let rows = read_rows(&out.join(CSV)).unwrap();
    assert_eq!(rows.len(), 4, "one run, four perturbations");
    assert!(
        rows.iter()
            .all(|r| r.trials == 4 && r.budget == 2 && r.experiment == "mhom-easy")
    );
}

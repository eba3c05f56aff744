//! Randomised training (docs/MODEL.md §19): runs whose every trial is drawn in an
//! environment of a grid — recorded, resumed, replayed and measured as such — and the
//! training's cover of the perturbations that robustness is measured under.

mod common;

use common::evolve::evolve;
use common::files::{in_crate, metrics_without_time, read};
use common::setup::{experiment, resuming, run_experiment, shipped_scene, stopping_after};
use common::spawn::{assert_refused, printed, run, run_ok, sheepdog};
use sheepdog::analysis::measure::robustness::table::read_rows;
use sheepdog::evo::{Algorithm, Resampling};
use sheepdog::experiment::environment_file::load_environments;
use sheepdog::experiment::perturbation_file::load_perturbations;
use sheepdog::experiment::run::archive::ARCHIVE;
use sheepdog::experiment::{Experiment, RunDir, RunOptions, RunOutcome, load_experiment};
use sheepdog::sim::environment::{Dimension, EnvironmentGrid, Training};
use sheepdog::sim::perturbation::Perturbation;

fn shipped_grid() -> EnvironmentGrid {
    load_environments(None, &[&shipped_scene("easy")]).unwrap()
}

fn trained(mut e: Experiment, grid: EnvironmentGrid) -> Experiment {
    e.training = Training::RandomisedPerTrial(grid);
    e
}

/// `e` trained with common environments in `grid`.
fn common(mut e: Experiment, grid: EnvironmentGrid) -> Experiment {
    e.training = Training::RandomisedCommon(grid);
    e
}

#[test]
fn training_in_level_0_alone_gives_the_fixed_runs_bits() {
    let tmp = tempfile::tempdir().unwrap();
    let only_zero = EnvironmentGrid {
        dimensions: vec![Dimension {
            name: "noise".into(),
            about: String::new(),
            levels: vec![Perturbation::none()],
        }],
    };
    let kinds: [fn(Experiment, EnvironmentGrid) -> Experiment; 2] = [trained, common];
    for (algorithm, kind) in [Algorithm::SHOM, Algorithm::MHOM]
        .into_iter()
        .flat_map(|a| kinds.map(|k| (a, k)))
    {
        let mut fixed = experiment(algorithm, "easy", 8, 3, 4);
        if algorithm == Algorithm::MHOM {
            fixed.resampling = Resampling::Adaptive;
        }
        let (a, b) = (tmp.path().join("fixed"), tmp.path().join("zero"));
        run_experiment(&a, &fixed, None, RunOptions::default());
        run_experiment(
            &b,
            &kind(fixed, only_zero.clone()),
            None,
            RunOptions::default(),
        );
        assert_eq!(
            metrics_without_time(&a),
            metrics_without_time(&b),
            "{algorithm}"
        );
        assert_eq!(read(&a, ARCHIVE), read(&b, ARCHIVE), "{algorithm}");
        assert_ne!(
            read(&a, "experiment.ron"),
            read(&b, "experiment.ron"),
            "the run records its training"
        );
        std::fs::remove_dir_all(&a).unwrap();
        std::fs::remove_dir_all(&b).unwrap();
    }
}

#[test]
fn a_randomised_run_differs_from_the_fixed_one_and_resumes_to_the_same_result() {
    let tmp = tempfile::tempdir().unwrap();
    let mut e = experiment(Algorithm::MHOM, "easy", 8, 4, 5);
    e.resampling = Resampling::Adaptive;
    let fixed = tmp.path().join("fixed");
    run_experiment(&fixed, &e, None, RunOptions::default());
    let e = common(e, shipped_grid());
    let (whole, split) = (tmp.path().join("whole"), tmp.path().join("split"));
    run_experiment(&whole, &e, None, RunOptions::default());
    assert_ne!(
        metrics_without_time(&fixed),
        metrics_without_time(&whole),
        "trials in drawn environments score otherwise"
    );
    assert_eq!(
        run_experiment(&split, &e, None, stopping_after(2)),
        RunOutcome::Stopped { generation: 2 }
    );
    assert_eq!(
        run_experiment(&split, &e, None, resuming()),
        RunOutcome::Finished
    );
    assert_eq!(metrics_without_time(&whole), metrics_without_time(&split));
    assert_eq!(read(&whole, ARCHIVE), read(&split, ARCHIVE));

    // The same directory resumed under another grid, or the same grid drawn per trial,
    // is another experiment.
    let mut other = shipped_grid();
    other.dimensions.pop();
    for changed in [common(e.clone(), other), trained(e, shipped_grid())] {
        let refused = RunDir::new(&split)
            .run(Some(&changed), None, &resuming(), |_, _| {})
            .unwrap_err()
            .to_string();
        assert!(refused.contains("training"), "{refused}");
    }
}

/// Runs recorded before common environments name their training `Randomised`: they are
/// read as drawn per trial, and resume as they were made.
#[test]
fn a_run_recorded_as_randomised_resumes_as_drawn_per_trial() {
    let tmp = tempfile::tempdir().unwrap();
    let e = trained(experiment(Algorithm::MHOM, "easy", 8, 4, 5), shipped_grid());
    let (whole, split) = (tmp.path().join("whole"), tmp.path().join("split"));
    run_experiment(&whole, &e, None, RunOptions::default());
    assert_eq!(
        run_experiment(&split, &e, None, stopping_after(2)),
        RunOutcome::Stopped { generation: 2 }
    );
    let path = split.join("experiment.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("training: RandomisedPerTrial("), "{text}");
    std::fs::write(&path, text.replace("RandomisedPerTrial(", "Randomised(")).unwrap();
    assert_eq!(
        RunDir::new(&split).experiment().unwrap().training,
        e.training
    );
    assert_eq!(
        run_experiment(&split, &e, None, resuming()),
        RunOutcome::Finished
    );
    assert_eq!(read(&whole, ARCHIVE), read(&split, ARCHIVE));
}

#[test]
fn evolve_with_training_records_it_and_replays_each_elite_in_its_environments() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    evolve()
        .scene("easy")
        .algorithm("mhom")
        .population(8)
        .generations(2)
        .arg("--training")
        .arg(in_crate("scenes/environments.ron").display().to_string())
        .out(&out)
        .run_ok();
    let e = RunDir::new(&out).experiment().unwrap();
    assert_eq!(e.name, "mhom-rt-easy");
    assert_eq!(e.training, Training::RandomisedCommon(shipped_grid()));
    let archive = out.join(ARCHIVE).display().to_string();
    let replayed =
        run_ok(sheepdog().args(["replay", "--archive", &archive, "--best", "--headless"]));
    let text = printed(&replayed);
    assert!(text.contains("matches the archive's record"), "{text}");
    let out_json = run_ok(sheepdog().args([
        "replay",
        "--archive",
        &archive,
        "--best",
        "--headless",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_slice(&out_json.stdout).unwrap();
    assert_eq!(v["matches_record"], true);
    let grid = shipped_grid();
    let seeds: Vec<u64> = v["seeds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_u64().unwrap())
        .collect();
    for (seed, named) in seeds.iter().zip(v["environments"].as_array().unwrap()) {
        let p = grid.perturbation(&grid.draw(*seed));
        match named.as_str() {
            None => assert!(p.changes.is_empty(), "seed {seed}"),
            Some(name) => assert_eq!(name, p.name, "seed {seed}"),
        }
    }
}

#[test]
fn a_bad_training_file_is_refused_before_any_run_starts() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.ron");
    std::fs::write(
        &bad,
        "EnvironmentGrid(dimensions: [(name: \"stop\", levels: [\n  (name: \"none\", changes: []),\n  (name: \"stop-40\", changes: [(from_step: 200, change: DogsStop(dogs: 40))]),\n])])\n",
    )
    .unwrap();
    let out = tmp.path().join("run");
    let err = assert_refused(&run(&[
        "evolve",
        "--scene",
        "easy",
        "--algorithm",
        "shom",
        "--training",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        err.contains("bad.ron:3:")
            && err.contains("dimensions[0].levels[1].changes[0].change.dogs"),
        "{err}"
    );
    assert!(!out.exists(), "nothing was written");

    // An experiment file names its training relative to itself.
    let file = tmp.path().join("e.ron");
    let scene = in_crate("scenes/easy.ron");
    let settings = std::fs::read_to_string(in_crate("scenes/evolution.ron")).unwrap();
    std::fs::write(
        &file,
        format!(
            "Experiment(name: \"t\", algorithm: Shom, scene: {scene:?}, training: Randomised(\"bad.ron\"), seed: 1, settings: {settings})"
        ),
    )
    .unwrap();
    let text = load_experiment(&file).unwrap_err().to_string();
    assert!(text.contains("bad.ron:3:"), "{text}");
    std::fs::copy(
        in_crate("scenes/environments.ron"),
        tmp.path().join("bad.ron"),
    )
    .unwrap();
    assert_eq!(
        load_experiment(&file).unwrap().training,
        Training::RandomisedCommon(shipped_grid())
    );

    // A run's experiment.ron is held to the same checks when it is read back.
    let run_dir = tmp.path().join("stopped");
    let e = trained(experiment(Algorithm::SHOM, "easy", 6, 3, 1), shipped_grid());
    run_experiment(&run_dir, &e, None, stopping_after(1));
    let stored = read(&run_dir, "experiment.ron");
    let damaged = stored.replacen("sigma: 0.3", "sigma: -0.3", 1);
    assert_ne!(damaged, stored);
    std::fs::write(run_dir.join("experiment.ron"), &damaged).unwrap();
    let err = assert_refused(&evolve().out(&run_dir).resume().run());
    let line = damaged[..damaged.find("sigma: -0.3").unwrap()]
        .matches('\n')
        .count()
        + 1;
    assert!(
        err.contains(&format!("experiment.ron:{line}:"))
            && err.contains("training.dimensions[1].levels[2].changes[0].change.sigma"),
        "{err}"
    );
    assert_eq!(read(&run_dir, "experiment.ron"), damaged, "left as it was");
}

/// Which shipped perturbations the shipped training covers: the six that are levels of
/// its grid, and the unperturbed scene; fixed training covers only the latter.
#[test]
fn the_shipped_training_covers_its_own_levels_and_holds_the_rest_out() {
    let easy = shipped_scene("easy");
    let perturbations = load_perturbations(None, &[&easy]).unwrap();
    let randomised = Training::RandomisedPerTrial(shipped_grid());
    let seen: Vec<&str> = perturbations
        .iter()
        .filter(|p| randomised.covers(p))
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(
        seen,
        [
            "nominal",
            "stop-2",
            "stop-5",
            "noise-0.1",
            "noise-0.3",
            "slow-dogs-0.75",
            "slow-dogs-0.5"
        ]
    );
    let fixed: Vec<&str> = perturbations
        .iter()
        .filter(|p| Training::Fixed.covers(p))
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(fixed, ["nominal"]);
    assert!(
        perturbations.len() - seen.len() >= 15,
        "most of the shipped perturbations are held out"
    );
}

#[test]
fn robustness_marks_each_row_seen_by_the_runs_training() {
    let tmp = tempfile::tempdir().unwrap();
    let study = tmp.path().join("study");
    let e = experiment(Algorithm::SHOM, "easy", 6, 2, 2);
    run_experiment(
        &study.join("shom-easy/run-0"),
        &e,
        None,
        RunOptions::default(),
    );
    let e = common(experiment(Algorithm::SHOM, "easy", 6, 2, 2), shipped_grid());
    let e = Experiment {
        name: "shom-rt-easy".into(),
        ..e
    };
    run_experiment(
        &study.join("shom-rt-easy/run-0"),
        &e,
        None,
        RunOptions::default(),
    );
    let perturbations = tmp.path().join("p.ron");
    std::fs::write(
        &perturbations,
        "PerturbationSet(perturbations: [\n  (name: \"nominal\", changes: []),\n  (name: \"noise-0.1\", changes: [(from_step: 0, change: SensorNoise(sigma: 0.1))]),\n  (name: \"both\", changes: [(from_step: 0, change: DogMaxSpeed(scale: 0.5)), (from_step: 200, change: DogsStop(dogs: 2))]),\n  (name: \"blind-2\", changes: [(from_step: 0, change: DogsBlind(dogs: 2))]),\n])\n",
    )
    .unwrap();
    run_ok(sheepdog().args([
        "robustness",
        study.to_str().unwrap(),
        "--quiet",
        "--trials",
        "2",
        "--budget",
        "1",
        "--perturbations",
        perturbations.to_str().unwrap(),
    ]));
    let rows = read_rows(&study.join("robustness.csv")).unwrap();
    let seen: Vec<(String, String, bool)> = rows
        .iter()
        .map(|r| (r.experiment.clone(), r.perturbation.clone(), r.seen))
        .collect();
    let expected: Vec<(String, String, bool)> = [
        ("shom-easy", "nominal", true),
        ("shom-easy", "noise-0.1", false),
        ("shom-easy", "both", false),
        ("shom-easy", "blind-2", false),
        ("shom-rt-easy", "nominal", true),
        ("shom-rt-easy", "noise-0.1", true),
        ("shom-rt-easy", "both", true),
        ("shom-rt-easy", "blind-2", false),
    ]
    .iter()
    .map(|(e, p, s)| (e.to_string(), p.to_string(), *s))
    .collect();
    assert_eq!(seen, expected);
    let csv = read(&study, "robustness.csv");
    assert!(
        csv.lines().next().unwrap().ends_with(
            ",seen,champion_rule,champion,search,racing,racing_choice,ite,ite_choice,oracle,oracle_choice"
        ),
        "{csv}"
    );
    // By default the trained run's champion is chosen on its grid, the other's by its
    // recorded fitness.
    for r in &rows {
        let rule = if r.experiment == "shom-rt-easy" {
            "grid"
        } else {
            "recorded"
        };
        assert_eq!(r.champion_rule, rule, "{r:?}");
        assert!(r.champion.starts_with("member "), "{r:?}");
    }
    // The grid rule for every run needs a grid for the one evolved in one scene.
    let refused = assert_refused(&run(&[
        "robustness",
        study.to_str().unwrap(),
        "--quiet",
        "--out",
        tmp.path().join("grid").to_str().unwrap(),
        "--champion",
        "grid",
    ]));
    assert!(
        refused.contains("shom-easy run 0 was evolved in one scene")
            && refused.contains("--champion-grid FILE"),
        "{refused}"
    );

    // The report compares them on the changes held in and held out.
    run_ok(sheepdog().args(["report", study.to_str().unwrap()]));
    let md = read(&study.join("report"), "REPORT.md");
    let section = md
        .split("## Evolving for robustness")
        .nth(1)
        .unwrap_or_else(|| panic!("no section on evolving for robustness:\n{md}"));
    assert!(
        section.contains("On easy, held in: noise-0.1, both; held out: blind-2."),
        "{section}"
    );
    assert!(
        section.contains("| easy | SHOM-RT | grid | 1 |"),
        "{section}"
    );
    assert!(
        section.contains("| easy | SHOM | recorded | 1 |"),
        "{section}"
    );
    assert!(
        section.contains("One scene vs randomised SHOM vs SHOM-RT"),
        "{section}"
    );
    assert!(
        section.contains("### Did evolving for robustness pay?"),
        "{section}"
    );
    assert!(study.join("report/training-easy.png").exists());
}

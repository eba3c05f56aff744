//! QED (docs/MODEL.md §19): MAP-Elites whose cells are the environments of a grid, each
//! evaluation in the one its first trial seed draws. Its runs keep an elite per
//! environment, resume to the same result after kill -9, replay each elite in its cell's
//! environment, re-sample and correct elites there, and measure robustness from the
//! unperturbed cell's elite; what cannot be QED is refused.

mod common;

use common::evolve::evolve;
use common::files::{in_crate, metrics_without_time, read};
use common::setup::{experiment, resuming, run_experiment, shipped_scene, stopping_after};
use common::spawn::{assert_refused, printed, run, run_ok, sheepdog};
use common::started::killed_after_first_checkpoint;
use sheepdog::analysis::measure::corrected::correct;
use sheepdog::analysis::runs::MeasuredRun;
use sheepdog::evo::{Algorithm, Archive, Resampling};
use sheepdog::experiment::environment_file::load_environments;
use sheepdog::experiment::run::archive::ARCHIVE;
use sheepdog::experiment::{RunDir, RunOptions, RunOutcome};
use sheepdog::sim::environment::{EnvironmentGrid, Training};

fn shipped_grid() -> EnvironmentGrid {
    load_environments(None, &[&shipped_scene("easy")]).unwrap()
}

fn environments_file() -> String {
    in_crate("scenes/environments.ron").display().to_string()
}

/// Every elite sits in the cell of the environment its first trial seed drew.
fn assert_cells_are_environments(archive: &Archive, grid: &EnvironmentGrid) {
    assert_eq!(archive.levels, vec![3, 3, 3]);
    assert!(archive.size() > 1, "more than one environment was filled");
    for e in archive.elites() {
        assert_eq!(e.environment, grid.draw(e.seeds[0]), "{:?}", e.cell);
        assert_eq!(
            e.cell.to_vec(),
            e.environment,
            "the cell is the environment"
        );
    }
}

#[test]
fn a_killed_qed_run_resumes_to_the_same_result_with_an_elite_per_environment() {
    let tmp = tempfile::tempdir().unwrap();
    let (killed, whole) = (tmp.path().join("killed"), tmp.path().join("whole"));
    let run = evolve()
        .scene("easy")
        .algorithm("mhom")
        .population(10)
        .generations(6)
        .seed(3)
        .arg("--qed")
        .arg(environments_file());
    killed_after_first_checkpoint(&mut run.clone().out(&killed).command(), &killed);
    evolve().out(&killed).resume().run_ok();
    run.out(&whole).run_ok();
    assert_eq!(metrics_without_time(&killed), metrics_without_time(&whole));
    assert_eq!(read(&killed, ARCHIVE), read(&whole, ARCHIVE));

    let rd = RunDir::new(&whole);
    let e = rd.experiment().unwrap();
    assert_eq!(e.name, "mhom-qed-easy");
    assert_eq!(e.training, Training::Qed(shipped_grid()));
    assert_eq!(e.variant().to_string(), "MHOM-QED");
    assert_cells_are_environments(&rd.archive().unwrap(), &shipped_grid());
    let text = read(&whole, ARCHIVE);
    assert!(
        text.contains("levels: [3, 3, 3]"),
        "the archive records its grid"
    );
}

#[test]
fn a_qed_elite_replays_in_its_cell_s_environment() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    evolve()
        .scene("easy")
        .algorithm("mhom")
        .population(10)
        .generations(3)
        .arg("--qed")
        .arg(environments_file())
        .out(&out)
        .run_ok();
    let grid = shipped_grid();
    let archive = RunDir::new(&out).archive().unwrap();
    let perturbed = archive
        .elites()
        .iter()
        .find(|e| e.environment.iter().any(|&l| l > 0))
        .expect("some cell is a perturbed environment");
    let cell = format!(
        "{},{},{}",
        perturbed.cell[0], perturbed.cell[1], perturbed.cell[2]
    );
    let path = out.join(ARCHIVE).display().to_string();
    let replay = |more: &[&str]| {
        let args = ["replay", "--archive", &path, "--cell", &cell, "--headless"];
        run_ok(sheepdog().args(args).args(more))
    };
    let ran = replay(&["--json"]);
    let v: serde_json::Value = serde_json::from_slice(&ran.stdout).unwrap();
    assert_eq!(v["matches_record"], true, "{v}");
    let name = grid.perturbation(&perturbed.environment).name;
    for named in v["environments"].as_array().unwrap() {
        assert_eq!(
            named.as_str(),
            Some(name.as_str()),
            "every trial in the cell's environment"
        );
    }
    let text = printed(&replay(&[]));
    assert!(text.contains("matches the archive's record"), "{text}");
    assert!(
        text.contains(&format!("in training environment {name}")),
        "{text}"
    );
}

#[test]
fn qed_re_samples_and_corrects_elites_in_their_own_environments_and_measures_the_unperturbed_cell()
{
    let tmp = tempfile::tempdir().unwrap();
    // Long enough that some offspring challenges an elite, which is then re-evaluated.
    let mut e = experiment(Algorithm::MHOM, "easy", 10, 8, 7);
    e.resampling = Resampling::Adaptive;
    e.training = Training::Qed(shipped_grid());
    let (whole, split) = (tmp.path().join("whole"), tmp.path().join("split"));
    run_experiment(&whole, &e, None, RunOptions::default());
    assert_eq!(
        run_experiment(&split, &e, None, stopping_after(2)),
        RunOutcome::Stopped { generation: 2 }
    );
    assert_eq!(
        run_experiment(&split, &e, None, resuming()),
        RunOutcome::Finished
    );
    assert_eq!(read(&whole, ARCHIVE), read(&split, ARCHIVE));
    let archive = RunDir::new(&whole).archive().unwrap();
    assert_cells_are_environments(&archive, &shipped_grid());
    assert!(
        archive.elites().iter().any(|e| e.seeds.len() > 3),
        "some elite was re-evaluated (in its own environment: the checks above hold)"
    );

    let measured = MeasuredRun::read(&whole).unwrap();
    let champion = &measured.candidates[measured.champion()];
    assert_eq!(
        champion.environment,
        vec![0, 0, 0],
        "the unperturbed cell's elite"
    );
    let best_anywhere = measured
        .candidates
        .iter()
        .map(|c| c.fitness)
        .fold(0.0, f64::max);
    assert!(champion.fitness <= best_anywhere);

    // More cells than bins³ (27 against 8): every elite re-sampled each generation still
    // fits the accounting the checkpoint is held to.
    let mut small = e.clone();
    small.settings.bins = 2;
    small.resampling = Resampling::Archive;
    let dir = tmp.path().join("small");
    assert_eq!(
        run_experiment(&dir, &small, None, RunOptions::default()),
        RunOutcome::Finished
    );
    assert!(RunDir::new(&dir).archive().unwrap().size() > 8);

    let (corrected, _) = correct(&measured, 4);
    assert_eq!(corrected.levels, archive.levels);
    for c in corrected.elites() {
        let original = archive
            .get(c.cell)
            .expect("an elite stays in its environment's cell");
        assert_eq!(c.environment, original.environment);
    }
}

#[test]
fn what_cannot_be_qed_is_refused_with_its_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let file = environments_file();
    let ssga = assert_refused(&run(&[
        "evolve",
        "--scene",
        "easy",
        "--algorithm",
        "shom",
        "--qed",
        &file,
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        ssga.contains(
            "--qed: QED indexes an archive of elites by environment: SHOM keeps a population"
        ),
        "{ssga}"
    );
    let both = assert_refused(&run(&[
        "evolve",
        "--scene",
        "easy",
        "--algorithm",
        "mhom",
        "--qed",
        &file,
        "--training",
        &file,
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(both.contains("--training"), "{both}");
    // Four dimensions do not fit three axes.
    let mut four = shipped_grid();
    four.dimensions.push(four.dimensions[1].clone());
    four.dimensions[3].name = "again".into();
    let big = tmp.path().join("four.ron");
    std::fs::write(&big, ron::to_string(&four).unwrap()).unwrap();
    let dims = assert_refused(&run(&[
        "evolve",
        "--scene",
        "easy",
        "--algorithm",
        "mhet",
        "--qed",
        big.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(dims.contains("this grid has 4 dimensions"), "{dims}");
    assert!(!out.exists(), "nothing was written");
}

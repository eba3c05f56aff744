//! What an experiment trained in a grid may set beside its grid (docs/MODEL.md §19): the
//! objective (the mean of the worst share of an evaluation's trials) and the trials per
//! evaluation, whose generations are scaled to spend the same trials.

mod common;

use common::files::in_crate;
use common::spawn::{assert_refused, printed, run, run_ok, sheepdog};
use sheepdog::evo::Objective;
use sheepdog::experiment::RunDir;
use sheepdog::experiment::run::archive::ARCHIVE;

/// `sheepdog evolve` of `algorithm` on easy with the shipped training and `more`
/// arguments, into `out`.
fn evolve_trained(algorithm: &str, more: &[&str], out: &std::path::Path) {
    let scene = in_crate("scenes/easy.ron").display().to_string();
    let grid = in_crate("scenes/environments.ron").display().to_string();
    run_ok(
        sheepdog()
            .args(["evolve", "--scene", &scene, "--algorithm", algorithm])
            .args([
                "--training",
                &grid,
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ])
            .args(more),
    );
}

/// The objective of the worst share of the trials: every recorded fitness is the mean of
/// its evaluation's worst trial, which a replay recomputes.
#[test]
fn a_run_scored_by_its_worst_trials_records_and_replays_them() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let worst = [
        "--objective",
        "worst-0.34",
        "--population",
        "8",
        "--generations",
        "3",
    ];
    evolve_trained("mhom", &worst, &out);
    let e = RunDir::new(&out).experiment().unwrap();
    assert_eq!(e.objective, Objective::Worst(0.34));
    let archive = out.join(ARCHIVE).display().to_string();
    let replayed = printed(&run_ok(sheepdog().args([
        "replay",
        "--archive",
        &archive,
        "--best",
        "--headless",
    ])));
    assert!(
        replayed.contains("matches the archive's record"),
        "{replayed}"
    );
    let scene = in_crate("scenes/easy.ron").display().to_string();
    let grid = in_crate("scenes/environments.ron").display().to_string();
    let bad_out = tmp.path().join("bad").display().to_string();
    let bad = assert_refused(&run(&[
        "evolve",
        "--scene",
        &scene,
        "--algorithm",
        "mhom",
        "--training",
        &grid,
        "--objective",
        "worst-2",
        "--quiet",
        "--out",
        &bad_out,
    ]));
    assert!(bad.contains("(0, 1]"), "{bad}");
    let fixed = assert_refused(&run(&[
        "evolve",
        "--scene",
        &scene,
        "--algorithm",
        "mhom",
        "--training-trials",
        "9",
        "--quiet",
        "--out",
        &bad_out,
    ]));
    assert!(
        fixed.contains("--training-trials: sets the trials of training in a grid"),
        "{fixed}"
    );
}

/// Nine trials per evaluation under training spend the trials of three: a third of the
/// generations.
#[test]
fn training_trials_scale_the_generations_to_the_same_trials() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let nine = [
        "--training-trials",
        "9",
        "--population",
        "6",
        "--generations",
        "7",
    ];
    evolve_trained("shom", &nine, &out);
    let e = RunDir::new(&out).experiment().unwrap();
    assert_eq!(
        (e.settings.trials, e.settings.generations),
        (9, 3),
        "⌈7 · 3 / 9⌉ = 3"
    );
}

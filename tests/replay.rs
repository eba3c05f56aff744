//! `sheepdog replay --headless`: an archived elite replayed from its recorded seeds gives
//! exactly its recorded fitness and descriptors.

mod common;

use common::setup::{experiment, run_experiment, shipped_path};
use common::spawn::{Ran, assert_refused, json, output, sheepdog};
use sheepdog::evo::{Algorithm, Archive};
use sheepdog::experiment::run::merge::merge_runs;
use sheepdog::experiment::{RunDir, RunOptions};
use std::path::Path;

/// A small run of `algorithm` on the medium scene in `dir`.
fn evolve(dir: &Path, algorithm: Algorithm, reference: Option<&Archive>) {
    let e = experiment(algorithm, "medium", 6, 2, 8);
    run_experiment(dir, &e, reference, RunOptions::default());
}

/// `sheepdog replay --headless --json args…`.
fn replay(args: &[&str]) -> Ran {
    output(
        sheepdog()
            .args(["replay", "--headless", "--json"])
            .args(args),
    )
}

#[test]
fn every_elite_of_a_run_replays_to_its_record() {
    let tmp = tempfile::tempdir().unwrap();
    let mhet = tmp.path().join("mhet");
    evolve(&mhet, Algorithm::MHET, None);
    let archive = RunDir::new(&mhet).archive().unwrap();
    let path = mhet.join("archive.ron");
    for elite in archive.elites() {
        let cell = format!("{},{},{}", elite.cell[0], elite.cell[1], elite.cell[2]);
        let json = json(&replay(&[
            "--archive",
            path.to_str().unwrap(),
            "--cell",
            &cell,
        ]));
        assert_eq!(json["matches_record"], true, "cell {cell}");
        assert_eq!(json["fitness"].as_f64().unwrap(), elite.fitness);
    }
    let json = json(&replay(&["--archive", path.to_str().unwrap(), "--best"]));
    // With the workbench built in, the replay runs through its ECS systems, not the
    // evaluator that wrote the record.
    #[cfg(feature = "gui")]
    assert_eq!(json["driver"], "headless Bevy ECS app");
    assert_eq!(
        json["fitness"].as_f64().unwrap(),
        archive.best().unwrap().fitness
    );
}

#[test]
fn allocation_elites_replay_through_their_reference_archive() {
    let tmp = tempfile::tempdir().unwrap();
    let source = tmp.path().join("shom");
    evolve(&source, Algorithm::SHOM, None);
    let reference = merge_runs(std::slice::from_ref(&source)).unwrap();
    let ashet = tmp.path().join("ashet");
    evolve(&ashet, Algorithm::ASHET, Some(&reference));
    let json = json(&replay(&[
        "--archive",
        ashet.join("archive.ron").to_str().unwrap(),
        "--best",
    ]));
    assert_eq!(json["matches_record"], true);
    assert_eq!(json["captured"].as_array().unwrap().len(), 3);
}

#[test]
fn replay_errors_name_the_problem() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("mhom");
    evolve(&run, Algorithm::MHOM, None);
    let path = run.join("archive.ron");
    let err = assert_refused(&replay(&[
        "--archive",
        path.to_str().unwrap(),
        "--cell",
        "8,8,8",
    ]));
    assert!(err.contains("cell 8,8,8") && err.contains("empty"), "{err}");
    let err = assert_refused(&replay(&[
        "--archive",
        path.to_str().unwrap(),
        "--cell",
        "1,2",
    ]));
    assert!(err.contains("three bin indices"), "{err}");
    let alone = tmp.path().join("alone.ron");
    std::fs::copy(&path, &alone).unwrap();
    let err = assert_refused(&replay(&["--archive", alone.to_str().unwrap(), "--best"]));
    assert!(err.contains("--scene"), "{err}");
    let scene = shipped_path("medium");
    let json = json(&replay(&[
        "--archive",
        alone.to_str().unwrap(),
        "--best",
        "--scene",
        scene.to_str().unwrap(),
    ]));
    assert!(json["matches_record"] == true, "{json}");
}

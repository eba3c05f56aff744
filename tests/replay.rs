//! `sheepdog replay --headless`: an archived elite replayed from its recorded seeds gives
//! exactly its recorded fitness and descriptors.

mod common;

use common::Bounded;
use sheepdog::evo::Algorithm;
use sheepdog::experiment::experiment_file::default_settings;
use sheepdog::experiment::run::merge::merge_runs;
use sheepdog::experiment::{Experiment, RunDir, RunOptions, load_scene};
use std::path::Path;
use std::process::Command;

fn evolve(dir: &Path, algorithm: Algorithm, reference: Option<&sheepdog::evo::Archive>) {
    let mut settings = default_settings();
    settings.population = 6;
    settings.generations = 2;
    let e = Experiment {
        name: "r".into(),
        algorithm,
        resampling: Default::default(),
        seed: 8,
        settings,
        scene: load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/medium.ron"))
            .unwrap(),
    };
    RunDir::new(dir)
        .run(Some(&e), reference, &RunOptions::default(), |_, _| {})
        .unwrap();
}

fn replay(args: &[&str]) -> (bool, serde_json::Value, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sheepdog"))
        .args(["replay", "--headless", "--json"])
        .args(args)
        .bounded_output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let json = serde_json::from_slice(&out.stdout).unwrap_or(serde_json::Value::Null);
    (out.status.success(), json, err)
}

#[test]
fn every_elite_of_a_run_replays_to_its_record() {
    let tmp = tempfile::tempdir().unwrap();
    let mhet = tmp.path().join("mhet");
    evolve(&mhet, Algorithm::Mhet, None);
    let archive = RunDir::new(&mhet).archive().unwrap();
    let path = mhet.join("archive.ron");
    for elite in archive.elites() {
        let cell = format!("{},{},{}", elite.cell[0], elite.cell[1], elite.cell[2]);
        let (ok, json, err) = replay(&["--archive", path.to_str().unwrap(), "--cell", &cell]);
        assert!(ok, "{err}");
        assert_eq!(json["matches_record"], true, "cell {cell}");
        assert_eq!(json["fitness"].as_f64().unwrap(), elite.fitness);
    }
    let (ok, json, _) = replay(&["--archive", path.to_str().unwrap(), "--best"]);
    assert!(ok);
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
    evolve(&source, Algorithm::Shom, None);
    let reference = merge_runs(std::slice::from_ref(&source)).unwrap();
    let ashet = tmp.path().join("ashet");
    evolve(&ashet, Algorithm::Ashet, Some(&reference));
    let (ok, json, err) = replay(&[
        "--archive",
        ashet.join("archive.ron").to_str().unwrap(),
        "--best",
    ]);
    assert!(ok, "{err}");
    assert_eq!(json["matches_record"], true);
    assert_eq!(json["captured"].as_array().unwrap().len(), 3);
}

#[test]
fn replay_errors_name_the_problem() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("mhom");
    evolve(&run, Algorithm::Mhom, None);
    let path = run.join("archive.ron");
    let (ok, _, err) = replay(&["--archive", path.to_str().unwrap(), "--cell", "8,8,8"]);
    assert!(
        !ok && err.contains("cell 8,8,8") && err.contains("empty"),
        "{err}"
    );
    let (ok, _, err) = replay(&["--archive", path.to_str().unwrap(), "--cell", "1,2"]);
    assert!(!ok && err.contains("three bin indices"), "{err}");
    let alone = tmp.path().join("alone.ron");
    std::fs::copy(&path, &alone).unwrap();
    let (ok, _, err) = replay(&["--archive", alone.to_str().unwrap(), "--best"]);
    assert!(!ok && err.contains("--scene"), "{err}");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/medium.ron");
    let (ok, json, err) = replay(&[
        "--archive",
        alone.to_str().unwrap(),
        "--best",
        "--scene",
        scene.to_str().unwrap(),
    ]);
    assert!(ok && json["matches_record"] == true, "{err}");
}

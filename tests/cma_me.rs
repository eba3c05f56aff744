//! Native CMA-ME as a run: stopped and resumed (on either thread count) it gives the bits
//! of a run done at once; its emitters' memory is checked when read back; its elites
//! replay to their records.

mod common;

use common::spawn::{assert_ok, output, sheepdog};
use std::path::Path;

fn evolve(dir: &Path, extra: &[&str]) {
    let mut c = sheepdog();
    c.args([
        "evolve",
        "--scene",
        "easy",
        "--algorithm",
        "cma-me",
        "--population",
        "10",
        "--generations",
        "5",
        "--seed",
        "3",
        "--quiet",
        "--out",
    ])
    .arg(dir)
    .args(extra);
    assert_ok(&output(&mut c));
}

fn file(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn a_stopped_run_resumes_to_the_same_bits_on_any_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    evolve(&whole, &[]);
    let split = tmp.path().join("split");
    evolve(&split, &["--stop-after", "2"]);
    let checkpoint = file(&split, "checkpoint.ron");
    assert!(
        checkpoint.contains("memory:"),
        "the emitters are in the checkpoint"
    );
    let mut resume = sheepdog();
    resume
        .env("RAYON_NUM_THREADS", "1")
        .args(["evolve", "--resume", "--quiet", "--out"])
        .arg(&split);
    assert_ok(&output(&mut resume));
    for name in ["archive.ron", "population.ron"] {
        assert_eq!(file(&split, name), file(&whole, name), "{name}");
    }
    let replay = output(
        sheepdog()
            .args(["replay", "--best", "--headless", "--json", "--archive"])
            .arg(whole.join("archive.ron")),
    );
    assert_ok(&replay);
    let json: serde_json::Value = serde_json::from_slice(&replay.stdout).unwrap();
    assert_eq!(json["matches_record"], true);
}

#[test]
fn damaged_emitters_are_refused_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    evolve(&dir, &["--stop-after", "2"]);
    let checkpoint = file(&dir, "checkpoint.ron");
    // A negative step size in the first emitter.
    let memory = checkpoint.find("memory:").expect("the emitters");
    let at = memory + checkpoint[memory..].find("sigma:").expect("a step size") + "sigma:".len();
    let end = at + checkpoint[at..].find(',').unwrap();
    let damaged = format!("{}-1.0{}", &checkpoint[..at], &checkpoint[end..]);
    std::fs::write(dir.join("checkpoint.ron"), damaged).unwrap();
    let out = output(
        sheepdog()
            .args(["evolve", "--resume", "--quiet", "--out"])
            .arg(&dir),
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("evolution.memory.emitters[0].strategy") && err.contains("step size"),
        "{err}"
    );
}

#[test]
fn a_population_the_emitters_cannot_share_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = output(
        sheepdog()
            .args([
                "evolve",
                "--scene",
                "easy",
                "--algorithm",
                "cma-me",
                "--population",
                "12",
                "--out",
            ])
            .arg(tmp.path().join("run")),
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not a multiple of 5"), "{err}");
}

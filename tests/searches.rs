//! The searches beyond the thesis that keep a memory (CMA-ME's emitters, Deep-Grid's
//! cells) as runs: stopped and resumed (on either thread count) each gives the bits of a
//! run done at once, and its elites replay to their records; a damaged memory is refused
//! by the field that is wrong.

mod common;

use common::spawn::{assert_ok, output, sheepdog};
use std::path::Path;

fn evolve(dir: &Path, algorithm: &str, extra: &[&str]) {
    let mut c = sheepdog();
    c.args([
        "evolve",
        "--scene",
        "easy",
        "--algorithm",
        algorithm,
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

/// Stopped after 2 generations and resumed on one thread, a run of `algorithm` ends as
/// one done at once on the default threads, and its best elite replays to its record.
fn resumes_to_the_same_bits(algorithm: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    evolve(&whole, algorithm, &[]);
    let split = tmp.path().join("split");
    evolve(&split, algorithm, &["--stop-after", "2"]);
    let checkpoint = file(&split, "checkpoint.ron");
    assert!(
        checkpoint.contains("memory:"),
        "{algorithm}'s memory is in the checkpoint"
    );
    let mut resume = sheepdog();
    resume
        .env("RAYON_NUM_THREADS", "1")
        .args(["evolve", "--resume", "--quiet", "--out"])
        .arg(&split);
    assert_ok(&output(&mut resume));
    for name in ["archive.ron", "population.ron"] {
        assert_eq!(
            file(&split, name),
            file(&whole, name),
            "{algorithm}: {name}"
        );
    }
    let replay = output(
        sheepdog()
            .args(["replay", "--best", "--headless", "--json", "--archive"])
            .arg(whole.join("archive.ron")),
    );
    assert_ok(&replay);
    let json: serde_json::Value = serde_json::from_slice(&replay.stdout).unwrap();
    assert_eq!(json["matches_record"], true, "{algorithm}");
}

#[test]
fn a_stopped_cma_me_run_resumes_to_the_same_bits_on_any_thread_count() {
    resumes_to_the_same_bits("cma-me");
}

#[test]
fn a_stopped_deep_grid_run_resumes_to_the_same_bits_on_any_thread_count() {
    resumes_to_the_same_bits("deep-grid");
}

/// The error of resuming a run of `algorithm` stopped after 2 generations, once `damage`
/// has changed its checkpoint's text.
fn resumed_after_damage(algorithm: &str, damage: impl Fn(&str) -> String) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    evolve(&dir, algorithm, &["--stop-after", "2"]);
    let damaged = damage(&file(&dir, "checkpoint.ron"));
    std::fs::write(dir.join("checkpoint.ron"), damaged).unwrap();
    let out = output(
        sheepdog()
            .args(["evolve", "--resume", "--quiet", "--out"])
            .arg(&dir),
    );
    assert_eq!(out.status.code(), Some(2));
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn damaged_emitters_are_refused_by_name() {
    // A negative step size in the first emitter.
    let err = resumed_after_damage("cma-me", |checkpoint| {
        let memory = checkpoint.find("memory:").expect("the emitters");
        let at =
            memory + checkpoint[memory..].find("sigma:").expect("a step size") + "sigma:".len();
        let end = at + checkpoint[at..].find(',').unwrap();
        format!("{}-1.0{}", &checkpoint[..at], &checkpoint[end..])
    });
    assert!(
        err.contains("evolution.memory.emitters[0].strategy") && err.contains("step size"),
        "{err}"
    );
}

#[test]
fn damaged_cells_are_refused_by_name() {
    // The first cell's first individual made fitter than any score can be.
    let err = resumed_after_damage("deep-grid", |checkpoint| {
        let memory = checkpoint.find("memory:").expect("the cells");
        let at = memory + checkpoint[memory..].find("fitness:[").expect("a cell") + 9;
        let end = at + checkpoint[at..].find([',', ']']).unwrap();
        format!("{}1.5{}", &checkpoint[..at], &checkpoint[end..])
    });
    assert!(
        err.contains("evolution.memory.cells[0]") && err.contains("fitness 1.5 is not in [0, 1]"),
        "{err}"
    );
    // Three genes (32 base64 characters) cut from the first cell.
    let err = resumed_after_damage("deep-grid", |checkpoint| {
        let memory = checkpoint.find("memory:").expect("the cells");
        let at = memory + checkpoint[memory..].find("genes:").expect("genes") + 6;
        let start = at + checkpoint[at..].find('"').unwrap() + 1;
        checkpoint[..start].to_string() + &checkpoint[start + 32..]
    });
    assert!(
        err.contains("evolution.memory.cells[0]") && err.contains("genes where its"),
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

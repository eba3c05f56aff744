//! Every long phase stops cleanly on SIGTERM (as Slurm stops a job before its time limit,
//! or `scancel`): `sheepdog robustness`, `sheepdog corrected` and a batch measuring its
//! finished runs each stop once the run in progress has its files written, say so, leave
//! no temporary file, and the same command again ends with the bits of a measurement that
//! was never stopped.

mod common;

use common::files::{snapshot, temporary_files};
use common::setup::shipped_path;
use common::spawn::{printed, run_ok, sheepdog};
use common::started::start;
use std::path::{Path, PathBuf};
use std::time::Duration;

const RUNS: u32 = 3;

/// A study of three small SHOM runs on the easy scene whose measurements take seconds
/// each: corrected metrics on 200 trials, robustness on 30 test trials under the shipped
/// perturbations.
fn study_file(dir: &Path) -> PathBuf {
    let path = dir.join("study.ron");
    std::fs::write(
        &path,
        format!(
            "Study(runs: {RUNS}, seed: 4, settings: (population: 6, generations: 2, trials: 3, tournament_size: 3, crossover_probability: 0.5, mutation_probability: 0.2, weight_gene_probability: 0.05, weight_sigma: 1.0, allocation_gene_probability: 0.1, bins: 9), experiments: [(name: \"shom-easy\", algorithm: Shom, scene: {:?})], robustness: Some((perturbations: None, trials: 30, budget: 2, seed: 1)), corrected_trials: 200)",
            shipped_path("easy").display().to_string()
        ),
    )
    .unwrap();
    path
}

/// The study evolved, not measured, in `dir/evolved`.
fn evolved(dir: &Path) -> (PathBuf, PathBuf) {
    let study = study_file(dir);
    let out = dir.join("evolved");
    run_ok(
        sheepdog()
            .args([
                "batch",
                "--quiet",
                "--no-robustness",
                "--no-corrected",
                "--study",
            ])
            .arg(&study)
            .arg("--out")
            .arg(&out),
    );
    (study, out)
}

/// The study evolved, and two copies of it to measure: one whole, one stopped midway.
fn evolved_twice(dir: &Path) -> (PathBuf, PathBuf, PathBuf, PathBuf) {
    let (study, evolved) = evolved(dir);
    let (whole, stopped) = (dir.join("whole"), dir.join("stopped"));
    copy(&evolved, &whole);
    copy(&evolved, &stopped);
    (study, evolved, whole, stopped)
}

/// A copy of the study directory `from` in `to`.
fn copy(from: &Path, to: &Path) {
    for (name, bytes) in snapshot(from) {
        let path = to.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, bytes).unwrap();
    }
}

/// How many runs have `file`.
fn runs_with(out: &Path, file: &str) -> u32 {
    (0..RUNS)
        .filter(|k| out.join(format!("shom-easy/run-{k}")).join(file).exists())
        .count() as u32
}

/// The measurement files of `out`, to compare two studies by.
fn measured(out: &Path) -> Vec<(String, Vec<u8>)> {
    snapshot(out)
        .into_iter()
        .filter(|(name, _)| name.contains("robustness") || name.ends_with("corrected.ron"))
        .collect()
}

/// Starts `args` (a command over `out`), sends SIGTERM once `started` holds, and checks
/// that it stopped cleanly, saying `says`, with `left` holding (some runs not measured);
/// then runs it again to the end.
fn stop_and_resume(
    args: &[&str],
    out: &Path,
    started: impl Fn() -> bool,
    left: impl Fn() -> bool,
    says: &str,
) {
    let mut child = start(sheepdog().args(args));
    child.wait_for("a first run measured", Duration::from_secs(300), &started);
    child.signal("TERM");
    let stopped = child.wait_within(Duration::from_secs(300));
    let said = printed(&stopped);
    assert_eq!(stopped.status.code(), Some(2), "{said}");
    assert!(said.contains("stop signal received"), "{said}");
    assert!(said.contains(says), "{said}");
    assert!(
        left(),
        "every run was measured before the signal took effect: {said}"
    );
    assert!(
        temporary_files(out).is_empty(),
        "a temporary file was left: {:?}",
        temporary_files(out)
    );
    run_ok(sheepdog().args(args));
}

#[test]
fn a_robustness_measurement_stopped_by_sigterm_resumes_to_the_same_bits() {
    let dir = tempfile::tempdir().unwrap();
    let (_, _, whole, stopped) = evolved_twice(dir.path());
    let measure = ["robustness", "--quiet", "--trials", "30", "--budget", "2"];
    run_ok(sheepdog().args(measure).arg(&whole));
    let mut args = measure.to_vec();
    args.push(stopped.to_str().unwrap());
    stop_and_resume(
        &args,
        &stopped,
        || runs_with(&stopped, "robustness.csv") >= 1,
        || runs_with(&stopped, "robustness.csv") < RUNS,
        "robustness measurement stopped by a signal",
    );
    assert_eq!(measured(&whole), measured(&stopped));
    assert!(whole.join("robustness.csv").exists());
}

#[test]
fn corrected_metrics_stopped_by_sigterm_resume_to_the_same_bits() {
    let dir = tempfile::tempdir().unwrap();
    let (_, _, whole, stopped) = evolved_twice(dir.path());
    run_ok(
        sheepdog()
            .args(["corrected", "--quiet", "--trials", "200"])
            .arg(&whole),
    );
    let o = stopped.to_str().unwrap();
    stop_and_resume(
        &["corrected", "--quiet", "--trials", "200", o],
        &stopped,
        || runs_with(&stopped, "corrected.ron") >= 1,
        || runs_with(&stopped, "corrected.ron") < RUNS,
        "corrected metrics stopped by a signal",
    );
    assert_eq!(measured(&whole), measured(&stopped));
    assert_eq!(runs_with(&whole, "corrected.ron"), RUNS);
}

#[test]
fn a_batch_stopped_while_measuring_its_runs_resumes_to_the_same_bits() {
    let dir = tempfile::tempdir().unwrap();
    let (study, evolved, whole, stopped) = evolved_twice(dir.path());
    let s = study.to_str().unwrap();
    run_ok(sheepdog().args([
        "batch",
        "--quiet",
        "--study",
        s,
        "--out",
        whole.to_str().unwrap(),
    ]));
    let o = stopped.to_str().unwrap();
    stop_and_resume(
        &["batch", "--quiet", "--study", s, "--out", o],
        &stopped,
        || runs_with(&stopped, "corrected.ron") >= 1,
        || runs_with(&stopped, "robustness.csv") < RUNS,
        "stopped by a signal once",
    );
    assert_eq!(measured(&whole), measured(&stopped));
    // The same bits as the two measurements of the whole study, made after its runs.
    let after = dir.path().join("after");
    copy(&evolved, &after);
    let a = after.to_str().unwrap();
    run_ok(sheepdog().args(["corrected", "--quiet", "--trials", "200", a]));
    run_ok(sheepdog().args([
        "robustness",
        "--quiet",
        "--trials",
        "30",
        "--budget",
        "2",
        a,
    ]));
    assert_eq!(measured(&whole), measured(&after));
    // Each run measured as soon as it was finished, and the study's file their merge.
    assert_eq!(runs_with(&whole, "robustness.csv"), RUNS);
    assert_eq!(runs_with(&whole, "corrected.ron"), RUNS);
    assert!(whole.join("robustness.csv").exists());
    assert!(whole.join("robustness-baselines.csv").exists());
}

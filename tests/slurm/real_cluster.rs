//! A study on a real Slurm cluster: each run measured while others still evolve, the same
//! bits as a local batch, a task cancelled mid-run and a measurement task cancelled
//! mid-measurement, each submitted again to the same bits.

use crate::cluster::{Cluster, Completed, job_ids, logs};
use crate::common::files::snapshot;
use crate::common::setup::{shipped_path, skipped};
use crate::common::spawn::{json, output, printed, run_ok, sheepdog};
use crate::common::started::wait_for;
use crate::study::{EXPERIMENTS, STUDY, assert_same_results, count_rows};
use sheepdog::experiment::{RunDir, RunStatus};
use std::path::Path;
use std::time::{Duration, Instant};

/// Every measurement file under a study (each run's and the merged ones), with its bytes.
fn measurements(out: &Path) -> Vec<(String, Vec<u8>)> {
    snapshot(out)
        .into_iter()
        .filter(|(name, _)| {
            !name.starts_with("report/")
                && (name.contains("robustness") || name.ends_with("corrected.ron"))
        })
        .collect()
}

#[track_caller]
fn assert_same_measurements(a: &Path, b: &Path) {
    let (ma, mb) = (measurements(a), measurements(b));
    let names = |m: &[(String, Vec<u8>)]| m.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&ma), names(&mb));
    for ((name, x), (_, y)) in ma.iter().zip(&mb) {
        assert!(x == y, "{name} differs");
    }
}

/// When each job (all its tasks) started and ended, from the first start, in seconds; in
/// the order they started.
fn timeline(completed: &[Completed]) -> Vec<(String, i64, i64, usize)> {
    let zero = completed.iter().map(|c| c.start).min().unwrap_or(0);
    let mut jobs: Vec<(String, i64, i64, usize)> = Vec::new();
    for c in completed {
        match jobs.iter_mut().find(|j| j.0 == c.name) {
            Some(j) => {
                j.1 = j.1.min(c.start - zero);
                j.2 = j.2.max(c.end - zero);
                j.3 += 1;
            }
            None => jobs.push((c.name.clone(), c.start - zero, c.end - zero, 1)),
        }
    }
    jobs.sort_by_key(|j| (j.1, j.2));
    jobs
}

#[test]
fn a_study_on_a_real_slurm_cluster_is_the_local_batch_bit_for_bit() {
    let cluster = match Cluster::start() {
        Ok(c) => c,
        Err(why) => {
            skipped(
                "a_study_on_a_real_slurm_cluster_is_the_local_batch_bit_for_bit",
                "Slurm and munge, run as root",
                &why,
            );
            return;
        }
    };
    let dir = tempfile::tempdir().unwrap();
    let local = dir.path().join("local");
    run_ok(sheepdog().args([
        "batch",
        "--study",
        STUDY,
        "--out",
        local.to_str().unwrap(),
        "--quiet",
    ]));

    // The whole study, submitted: one task of each array at a time, so that the runs
    // evolve on one CPU and the finished ones are measured on the other.
    let cluster_out = dir.path().join("cluster");
    let submitted_at = Instant::now();
    let submitted = run_ok(cluster.sheepdog().args([
        "slurm",
        "--study",
        STUDY,
        "--out",
        cluster_out.to_str().unwrap(),
        "--max-parallel",
        "1",
        "--time",
        "00:30:00",
        "--measure-time",
        "00:10:00",
    ]));
    // Behaviour runs and their measurements; per difficulty a merge, the allocation runs
    // and theirs; the report.
    assert_eq!(job_ids(&cluster_out).len(), 12, "{}", printed(&submitted));
    cluster.wait_idle(Duration::from_secs(1800));
    let wall = submitted_at.elapsed().as_secs();
    let logs_said = logs(&cluster_out);
    assert!(!logs_said.contains("panicked"), "{logs_said}");
    let completed = cluster.completed();
    let stages = timeline(&completed);
    eprintln!(
        "the small study on the single-node cluster, submission to an empty queue {wall} s; each job's tasks from the first start (s):"
    );
    for (name, start, end, tasks) in &stages {
        eprintln!("  {name:28} {start:>4} – {end:>4}  ({tasks} tasks or jobs)");
    }
    let of = |name: &str| {
        completed
            .iter()
            .filter(|c| c.name == name)
            .collect::<Vec<_>>()
    };
    assert!(
        of("behaviour")
            .iter()
            .chain(&of("measure-behaviour"))
            .all(|c| c.state == "COMPLETED"),
        "{completed:?}"
    );
    let first_measured = of("measure-behaviour").iter().map(|c| c.start).min();
    let last_evolved = of("behaviour").iter().map(|c| c.end).max();
    assert!(
        first_measured.is_some() && first_measured < last_evolved,
        "no run was measured while others evolved: {stages:?}"
    );
    assert_same_results(&local, &cluster_out, &EXPERIMENTS, 2);
    assert_same_measurements(&local, &cluster_out);
    assert!(cluster_out.join("robustness.csv").exists());
    assert!(cluster_out.join("report/REPORT.md").exists(), "{logs_said}");
    let status = output(
        cluster
            .sheepdog()
            .args(["status", cluster_out.to_str().unwrap()]),
    );
    assert!(
        printed(&status).contains("36 of 36 runs finished, 0 started, 0 missing; 36 of 36 with corrected metrics; 36 of 36 measured for robustness"),
        "{}",
        printed(&status)
    );
    // Everything finished: nothing more to submit.
    let again = output(cluster.sheepdog().args([
        "slurm",
        "--study",
        STUDY,
        "--out",
        cluster_out.to_str().unwrap(),
    ]));
    assert!(
        printed(&again).contains("nothing to submit"),
        "{}",
        printed(&again)
    );

    // One long run, cancelled mid-run and submitted again.
    let long = [
        "--only",
        "mhet-easy",
        "--runs",
        "1",
        "--generations",
        "60",
        "--population",
        "20",
        "--no-robustness",
    ];
    let local_long = dir.path().join("local-long");
    let mut args = vec![
        "batch",
        "--study",
        STUDY,
        "--out",
        local_long.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(long);
    run_ok(sheepdog().args(args));
    let cancelled = dir.path().join("cancelled");
    let submit = || {
        run_ok(
            cluster
                .sheepdog()
                .args([
                    "slurm",
                    "--study",
                    STUDY,
                    "--out",
                    cancelled.to_str().unwrap(),
                ])
                .args(long),
        );
    };
    submit();
    let metrics = cancelled.join("mhet-easy/run-0/metrics.csv");
    wait_for(
        "the run's first generation",
        Duration::from_secs(600),
        || count_rows(&metrics) >= 1,
    );
    let (behaviour, _) = job_ids(&cancelled)
        .into_iter()
        .find(|(_, n)| n == "behaviour")
        .unwrap();
    run_ok(cluster.command("scancel").arg(&behaviour));
    cluster.wait_idle(Duration::from_secs(300));
    let said = logs(&cancelled);
    assert!(said.contains("stop signal received"), "{said}");
    assert!(
        matches!(
            RunDir::new(&cancelled.join("mhet-easy/run-0"))
                .status()
                .unwrap(),
            RunStatus::InProgress { .. }
        ),
        "the run finished before it was cancelled: {said}"
    );
    // The report after a partial study still ran, and says what is missing.
    assert!(cancelled.join("report/REPORT.md").exists(), "{said}");
    submit();
    cluster.wait_idle(Duration::from_secs(600));
    assert_same_results(&local_long, &cancelled, &["mhet-easy"], 1);

    cancelled_while_measuring(&cluster, dir.path());
    assert!(!cluster.log().contains("fatal"), "{}", cluster.log());
}

/// A study whose measurements take seconds a run, its jobs cancelled while a measurement
/// task is measuring: the task stops once the run it measures is written, and the study
/// submitted again ends with the bits of a local batch.
fn cancelled_while_measuring(cluster: &Cluster, dir: &Path) {
    let study = dir.join("measured.ron");
    std::fs::write(
        &study,
        format!(
            "Study(runs: 2, seed: 3, settings: (population: 6, generations: 3, trials: 3, tournament_size: 3, crossover_probability: 0.5, mutation_probability: 0.2, weight_gene_probability: 0.05, weight_sigma: 1.0, allocation_gene_probability: 0.1, bins: 9), experiments: [(name: \"mhom-easy\", algorithm: Mhom, scene: {:?})], robustness: Some((perturbations: None, trials: 60, budget: 2, seed: 1)))",
            shipped_path("easy").display().to_string()
        ),
    )
    .unwrap();
    let local = dir.join("measured-local");
    run_ok(
        sheepdog()
            .args(["batch", "--quiet", "--study"])
            .arg(&study)
            .arg("--out")
            .arg(&local),
    );
    let out = dir.join("measured-cluster");
    let submit = || {
        run_ok(
            cluster
                .sheepdog()
                .args(["slurm", "--max-parallel", "1", "--study"])
                .arg(&study)
                .arg("--out")
                .arg(&out),
        )
    };
    submit();
    let run0 = out.join("mhom-easy/run-0");
    // Its corrected metrics written, its robustness being measured.
    wait_for(
        "a measurement task measuring",
        Duration::from_secs(600),
        || run0.join("corrected.ron").exists(),
    );
    let ids: Vec<String> = job_ids(&out).into_iter().map(|(id, _)| id).collect();
    run_ok(cluster.command("scancel").args(&ids));
    cluster.wait_idle(Duration::from_secs(300));
    let said = logs(&out);
    assert!(said.contains("stop signal received"), "{said}");
    let status = json(&output(
        cluster.sheepdog().args(["status", "--json"]).arg(&out),
    ));
    assert!(
        status["totals"]["robustness"].as_u64() < Some(2) && !out.join("robustness.csv").exists(),
        "the study was measured before the jobs were cancelled: {status}\n{said}"
    );
    assert!(
        crate::common::files::temporary_files(&out).is_empty(),
        "a temporary file was left"
    );
    submit();
    cluster.wait_idle(Duration::from_secs(600));
    assert_same_results(&local, &out, &["mhom-easy"], 2);
    assert_same_measurements(&local, &out);
}

//! A study on a real Slurm cluster: the same bits as a local batch, and a task cancelled
//! mid-run and submitted again.

use crate::cluster::{Cluster, job_ids, logs};
use crate::common::setup::skipped;
use crate::common::spawn::{output, printed, run_ok, sheepdog};
use crate::common::started::wait_for;
use crate::study::{EXPERIMENTS, STUDY, assert_same_results, count_rows};
use sheepdog::experiment::{RunDir, RunStatus};
use std::time::Duration;

#[test]
fn a_study_on_a_real_slurm_cluster_is_the_local_batch_bit_for_bit() {
    let cluster = match Cluster::start() {
        Ok(c) => c,
        Err(why) => {
            skipped(
                "a_study_on_a_real_slurm_cluster_is_the_local_batch_bit_for_bit",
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

    // The whole study, submitted.
    let cluster_out = dir.path().join("cluster");
    let submitted = run_ok(cluster.sheepdog().args([
        "slurm",
        "--study",
        STUDY,
        "--out",
        cluster_out.to_str().unwrap(),
        "--max-parallel",
        "2",
        "--time",
        "00:30:00",
    ]));
    assert_eq!(job_ids(&cluster_out).len(), 8, "{}", printed(&submitted));
    cluster.wait_idle(Duration::from_secs(1200));
    let logs_said = logs(&cluster_out);
    assert!(!logs_said.contains("panicked"), "{logs_said}");
    assert_same_results(&local, &cluster_out, &EXPERIMENTS, 2);
    assert!(
        std::fs::read(local.join("robustness.csv")).unwrap()
            == std::fs::read(cluster_out.join("robustness.csv")).unwrap(),
        "robustness.csv differs"
    );
    assert!(cluster_out.join("report/REPORT.md").exists(), "{logs_said}");
    let status = output(
        cluster
            .sheepdog()
            .args(["status", cluster_out.to_str().unwrap()]),
    );
    assert!(
        printed(&status).contains("36 of 36 runs finished, 0 started, 0 missing"),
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
    assert!(!cluster.log().contains("fatal"), "{}", cluster.log());
}

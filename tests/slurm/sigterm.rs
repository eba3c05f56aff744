//! A batch stopped by SIGTERM, as Slurm stops a job before its time limit, and what
//! `sheepdog status` says of it.

use crate::common::{self, Bounded, printed, run, sheepdog};
use crate::study::{STUDY, assert_same_results, count_rows, wait_child, wait_for};
use sheepdog::experiment::{RunDir, RunStatus};
use std::process::{Command, Stdio};
use std::time::Duration;

#[test]
fn sigterm_stops_a_batch_after_a_checkpoint_and_status_shows_where_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let o = out.to_str().unwrap();
    let args = [
        "batch",
        "--study",
        STUDY,
        "--out",
        o,
        "--only",
        "mhet-easy",
        "--generations",
        "60",
        "--population",
        "20",
        "--quiet",
    ];
    let mut child = sheepdog()
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let metrics = out.join("mhet-easy/run-0/metrics.csv");
    wait_for("a first generation", Duration::from_secs(300), || {
        count_rows(&metrics) >= 1
    });
    let term = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .bounded_output()
        .unwrap();
    assert!(term.status.success());
    let status = wait_child(&mut child, Duration::from_secs(300));
    let mut said = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut said).unwrap();
    assert_eq!(status.code(), Some(2), "{said}");
    assert!(said.contains("stop signal received"), "{said}");
    assert!(
        said.contains("stopped by a signal after generation"),
        "{said}"
    );
    let RunStatus::InProgress { generation, .. } =
        RunDir::new(&out.join("mhet-easy/run-0")).status().unwrap()
    else {
        panic!("the run finished before the signal: give it more generations");
    };
    assert!(
        common::snapshot(&out)
            .iter()
            .all(|(name, _)| !name.contains(".tmp")),
        "a temporary file was left"
    );
    let s = run(&["status", o]);
    assert!(s.status.success(), "{}", printed(&s));
    let shown = printed(&s);
    assert!(
        shown.contains(&format!("mhet-easy run 0: generation {generation} of 60")),
        "{shown}"
    );
    assert!(
        shown.contains("0 of 36 runs finished, 1 started, 35 missing"),
        "{shown}"
    );
    assert!(shown.contains("mhet-easy missing runs: 1"), "{shown}");
    // Resumed to the end, it is the run that was never stopped.
    let o2 = run(&args);
    assert!(o2.status.success(), "{}", printed(&o2));
    let whole = dir.path().join("whole");
    let mut whole_args = args;
    whole_args[4] = whole.to_str().unwrap();
    let o3 = run(&whole_args);
    assert!(o3.status.success(), "{}", printed(&o3));
    assert_same_results(&whole, &out, &["mhet-easy"], 2);
    let s = run(&["status", o]);
    assert!(
        printed(&s).contains("2 of 36 runs finished, 0 started, 34 missing"),
        "{}",
        printed(&s)
    );
}

//! A batch stopped by SIGTERM, as Slurm stops a job before its time limit, and what
//! `sheepdog status` says of it.

use crate::common::files::temporary_files;
use crate::common::spawn::{json, printed, run, run_ok, sheepdog};
use crate::common::started::start;
use crate::study::{STUDY, assert_same_results, count_rows};
use sheepdog::experiment::{RunDir, RunStatus};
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
    let mut child = start(sheepdog().args(args));
    let metrics = out.join("mhet-easy/run-0/metrics.csv");
    child.wait_for("first generation", Duration::from_secs(300), || {
        count_rows(&metrics) >= 1
    });
    child.signal("TERM");
    let stopped = child.wait_within(Duration::from_secs(300));
    let said = String::from_utf8_lossy(&stopped.stderr);
    assert_eq!(stopped.status.code(), Some(2), "{said}");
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
        temporary_files(&out).is_empty(),
        "a temporary file was left"
    );
    let s = run_ok(sheepdog().args(["status", o]));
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
    let s = json(&run_ok(sheepdog().args(["status", "--json", o])));
    assert_eq!(
        (
            &s["totals"]["total"],
            &s["totals"]["finished"],
            &s["totals"]["started"],
            &s["totals"]["missing"],
            &s["totals"]["corrected"]
        ),
        (&36.into(), &0.into(), &1.into(), &35.into(), &0.into()),
        "{s}"
    );
    let mhet = s["experiments"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["name"] == "mhet-easy")
        .unwrap();
    assert_eq!(mhet["runs"][0]["state"], "started", "{mhet}");
    assert_eq!(mhet["runs"][0]["generation"], generation, "{mhet}");
    assert_eq!(mhet["runs"][1]["state"], "missing", "{mhet}");
    // Resumed to the end, it is the run that was never stopped.
    run_ok(sheepdog().args(args));
    let whole = dir.path().join("whole");
    let mut whole_args = args;
    whole_args[4] = whole.to_str().unwrap();
    run_ok(sheepdog().args(whole_args));
    assert_same_results(&whole, &out, &["mhet-easy"], 2);
    let s = run(&["status", o]);
    assert!(
        printed(&s).contains("2 of 36 runs finished, 0 started, 34 missing"),
        "{}",
        printed(&s)
    );
}

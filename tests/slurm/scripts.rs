//! The scripts `sheepdog slurm --dry-run` writes, read and partly run by bash: no cluster
//! needed.

use crate::common::spawn::{printed, run, run_ok, sheepdog};
use crate::study::{EXPERIMENTS, STUDY, is_allocation};
use std::path::Path;
use std::process::Command;

fn dry_run(out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["slurm", "--study", STUDY, "--out", out.to_str().unwrap()];
    args.extend(extra);
    args.push("--dry-run");
    let o = run_ok(sheepdog().args(args));
    String::from_utf8(o.stdout).unwrap()
}

/// `sheepdog batch` of the study into `out`, with `extra` arguments.
fn batch(out: &Path, extra: &[&str]) {
    let mut args = vec![
        "batch",
        "--study",
        STUDY,
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(extra);
    run_ok(sheepdog().args(args));
}

fn script(out: &Path, name: &str) -> String {
    std::fs::read_to_string(out.join("slurm").join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The `sbatch` line of submit.sh that submits `script`.
fn submit_line<'a>(submit: &'a str, script: &str) -> &'a str {
    submit
        .lines()
        .find(|l| l.contains("sbatch") && l.contains(&format!(" {script} ")))
        .unwrap_or_else(|| panic!("no sbatch of {script} in\n{submit}"))
}

/// What an array script runs for task `id`: its mapping executed by bash, with the final
/// `exec` replaced by printing the experiment and run it was given.
fn task_of(array_script: &str, id: u32) -> String {
    let body: String = array_script
        .lines()
        .map(|l| {
            if l.starts_with("exec ") {
                "echo \"$experiment $run\"".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let o = run_ok(
        Command::new("bash")
            .arg("-c")
            .arg(body)
            .env("SLURM_ARRAY_TASK_ID", id.to_string()),
    );
    String::from_utf8(o.stdout).unwrap().trim().to_string()
}

#[test]
fn dry_run_scripts_state_the_task_rule_the_dependencies_and_the_throttle() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let options = [
        "--max-parallel",
        "3",
        "--time",
        "00:10:00",
        "--partition",
        "debug",
        "--account",
        "lab",
        "--cpus-per-task",
        "2",
        "--measure-time",
        "00:20:00",
    ];
    let submit = dry_run(&out, &options);
    let behaviour = script(&out, "behaviour.sh");
    for line in [
        "#SBATCH --array=0-23%3",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --time=00:10:00",
        "#SBATCH --partition=debug",
        "#SBATCH --account=lab",
        "#SBATCH --signal=B:TERM@120",
        "#SBATCH --requeue",
    ] {
        assert!(
            behaviour.lines().any(|l| l == line),
            "{line} in\n{behaviour}"
        );
    }
    assert!(
        behaviour.contains("--no-robustness --no-corrected"),
        "{behaviour}"
    );
    // Each run is measured by a task of its own, with the same ID as the run's task and
    // its own time limit, that waits for that task only.
    let measure = script(&out, "measure-behaviour.sh");
    for line in [
        "#SBATCH --array=0-23%3",
        "#SBATCH --time=00:20:00",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --signal=B:TERM@120",
    ] {
        assert!(measure.lines().any(|l| l == line), "{line} in\n{measure}");
    }
    assert!(measure.contains("--measure-only"), "{measure}");
    assert!(
        submit_line(&submit, "measure-behaviour.sh")
            .contains("--dependency=aftercorr:${behaviour} "),
        "{submit}"
    );
    assert!(
        submit_line(&submit, "measure-allocation-easy.sh")
            .contains("--dependency=aftercorr:${allocation_easy} "),
        "{submit}"
    );
    // The rule the script states is the one it runs: task i is run i % 2 of the i / 2-th
    // behaviour experiment, in the study's order.
    let behaviours: Vec<&str> = EXPERIMENTS
        .iter()
        .copied()
        .filter(|e| !is_allocation(e))
        .collect();
    for id in 0..24 {
        let expected = format!("{} {}", behaviours[id as usize / 2], id % 2);
        assert_eq!(task_of(&behaviour, id), expected, "task {id}");
        assert_eq!(task_of(&measure, id), expected, "measurement task {id}");
    }
    for scene in ["easy", "medium", "difficult"] {
        let allocation = script(&out, &format!("allocation-{scene}.sh"));
        assert!(allocation.contains("#SBATCH --array=0-3%3"), "{allocation}");
        for (id, expected) in [
            (0, format!("ashet-{scene} 0")),
            (1, format!("ashet-{scene} 1")),
            (2, format!("amhet-{scene} 0")),
            (3, format!("amhet-{scene} 1")),
        ] {
            assert_eq!(task_of(&allocation, id), expected, "{scene} task {id}");
        }
        let merge = script(&out, &format!("merge-{scene}.sh"));
        for (target, source) in [("ashet", "shom"), ("amhet", "mhom")] {
            let line = merge
                .lines()
                .find(|l| l.contains(&format!("{target}-{scene}/reference.ron")))
                .unwrap_or_else(|| panic!("{merge}"));
            assert!(line.contains(" reference --out "), "{line}");
            for k in 0..2 {
                assert!(
                    line.contains(&format!("{source}-{scene}/run-{k}'")),
                    "{line}"
                );
            }
        }
    }
    // The merge of a difficulty waits for exactly its SHOM and MHOM tasks; its allocations
    // for its merge; the report for everything, however it ended.
    let easy = submit_line(&submit, "merge-easy.sh");
    assert!(
        easy.contains(
            "--dependency=afterok:${behaviour}_0:${behaviour}_1:${behaviour}_4:${behaviour}_5 "
        ),
        "{easy}"
    );
    let difficult = submit_line(&submit, "merge-difficult.sh");
    assert!(
        difficult.contains(
            "--dependency=afterok:${behaviour}_16:${behaviour}_17:${behaviour}_20:${behaviour}_21 "
        ),
        "{difficult}"
    );
    let allocation = submit_line(&submit, "allocation-medium.sh");
    assert!(
        allocation.contains("--dependency=afterok:${merge_medium} "),
        "{allocation}"
    );
    let report = submit_line(&submit, "report.sh");
    assert!(
        report.contains("--dependency=afterany:${behaviour}:${measure_behaviour}:${merge_easy}:${allocation_easy}:${measure_allocation_easy}:${merge_medium}:${allocation_medium}:${measure_allocation_medium}:${merge_difficult}:${allocation_difficult}:${measure_allocation_difficult} "),
        "{report}"
    );
    // Every job is submitted after those it depends on.
    let order: Vec<usize> = [
        "behaviour.sh",
        "merge-easy.sh",
        "allocation-easy.sh",
        "report.sh",
    ]
    .iter()
    .map(|s| submit.find(submit_line(&submit, s)).unwrap())
    .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{submit}");
    assert!(!out.join("slurm").join("jobs.txt").exists());

    // With the easy SHOM and MHOM runs finished, a second submission leaves them out and
    // the easy merge waits for nothing.
    batch(&out, &["--only", "shom-easy,mhom-easy"]);
    let submit = dry_run(&out, &options);
    let behaviour = script(&out, "behaviour.sh");
    assert!(
        behaviour.contains("#SBATCH --array=2-3,6-23%3"),
        "{behaviour}"
    );
    // The rule is the same in every submission: task 8 is still shom-medium run 0.
    assert_eq!(task_of(&behaviour, 8), "shom-medium 0");
    let easy = submit_line(&submit, "merge-easy.sh");
    assert!(!easy.contains("--dependency"), "{easy}");
    let medium = submit_line(&submit, "merge-medium.sh");
    assert!(medium.contains("afterok:${behaviour}_8:"), "{medium}");
    // The batch measured the runs it finished: no measurement is left of them.
    assert!(!submit.contains("measure-finished.sh"), "{submit}");
    assert!(
        script(&out, "measure-behaviour.sh").contains("#SBATCH --array=2-3,6-23%3"),
        "{submit}"
    );

    // Runs evolved and not measured are measured by an array of their own that waits
    // for nothing; its tasks follow the study's order of every experiment.
    batch(
        &out,
        &["--only", "shet-easy", "--no-robustness", "--no-corrected"],
    );
    let submit = dry_run(&out, &options);
    let finished = script(&out, "measure-finished.sh");
    assert!(finished.contains("#SBATCH --array=2-3%3"), "{finished}");
    assert_eq!(task_of(&finished, 3), "shet-easy 1");
    assert!(
        !submit_line(&submit, "measure-finished.sh").contains("--dependency"),
        "{submit}"
    );

    // Only the easy allocations, from the finished runs: a merge and an array, no
    // behaviour job; anything else the study has stays unsubmitted.
    let submit = dry_run(&out, &["--only", "ashet-easy,amhet-easy"]);
    assert!(!submit.contains("behaviour.sh"), "{submit}");
    assert!(
        !out.join("slurm/behaviour.sh").exists(),
        "a stale script was left"
    );
    assert!(submit_line(&submit, "merge-easy.sh").contains("sbatch --parsable merge-easy.sh"));
    assert!(!submit.contains("merge-medium.sh"), "{submit}");
}

#[test]
fn bad_slurm_arguments_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let out = out.to_str().unwrap();
    for (extra, says) in [
        (vec!["--time", "4h"], "--time 4h"),
        (vec!["--measure-time", "1:2:3:4"], "--measure-time 1:2:3:4"),
        (
            vec!["--max-parallel", "0"],
            "--max-parallel must be at least 1",
        ),
        (
            vec!["--cpus-per-task", "0"],
            "--cpus-per-task must be at least 1",
        ),
        (vec!["--only", "nope"], "no experiment `nope`"),
        (
            vec!["--only", "ashet-easy"],
            "not finished and not part of this submission",
        ),
    ] {
        let mut args = vec!["slurm", "--study", STUDY, "--out", out, "--dry-run"];
        args.extend(&extra);
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", printed(&o));
        assert!(printed(&o).contains(says), "{extra:?}: {}", printed(&o));
    }
}

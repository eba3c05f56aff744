//! `sheepdog slurm` and `sheepdog status`: the scripts as written (no cluster needed), a
//! run stopped by SIGTERM, and a real single-node Slurm cluster running a small study to
//! the same bits as a local batch, with a task cancelled mid-run and resubmitted.

mod common;

use common::{Bounded, output, printed, run, sheepdog, skipped};
use sheepdog::experiment::{RunDir, RunStatus};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const STUDY: &str = "tests/data/study-small.ron";

/// The study's experiments in its order, and which are allocations.
const EXPERIMENTS: [&str; 18] = [
    "shom-easy",
    "shet-easy",
    "mhom-easy",
    "mhet-easy",
    "ashet-easy",
    "amhet-easy",
    "shom-medium",
    "shet-medium",
    "mhom-medium",
    "mhet-medium",
    "ashet-medium",
    "amhet-medium",
    "shom-difficult",
    "shet-difficult",
    "mhom-difficult",
    "mhet-difficult",
    "ashet-difficult",
    "amhet-difficult",
];

fn is_allocation(name: &str) -> bool {
    name.starts_with("ashet") || name.starts_with("amhet")
}

fn dry_run(out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["slurm", "--study", STUDY, "--out", out.to_str().unwrap()];
    args.extend(extra);
    args.push("--dry-run");
    let o = run(&args);
    assert!(o.status.success(), "{}", printed(&o));
    String::from_utf8(o.stdout).unwrap()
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
    let o = Command::new("bash")
        .arg("-c")
        .arg(body)
        .env("SLURM_ARRAY_TASK_ID", id.to_string())
        .bounded_output()
        .unwrap();
    assert!(o.status.success(), "task {id}: {}", printed(&o));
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
    assert!(behaviour.contains("--no-robustness"), "{behaviour}");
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
        report.contains("--dependency=afterany:${behaviour}:${merge_easy}:${allocation_easy}:${merge_medium}:${allocation_medium}:${merge_difficult}:${allocation_difficult} "),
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
    let o = run(&[
        "batch",
        "--study",
        STUDY,
        "--out",
        out.to_str().unwrap(),
        "--only",
        "shom-easy,mhom-easy",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", printed(&o));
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

/// The lines of metrics.csv without its wall-time column: everything else is a pure
/// function of the run.
fn metrics_without_time(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let time = header.iter().position(|h| *h == "elapsed_s").unwrap();
    text.lines()
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(k, _)| *k != time)
                .map(|(_, f)| f)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect()
}

/// Every run of `experiments` (runs 0..runs) in `a` and `b` has the same results.
fn assert_same_results(a: &Path, b: &Path, experiments: &[&str], runs: u32) {
    for e in experiments {
        for k in 0..runs {
            let (ra, rb) = (
                a.join(e).join(format!("run-{k}")),
                b.join(e).join(format!("run-{k}")),
            );
            assert_eq!(
                RunDir::new(&rb).status().unwrap(),
                RunStatus::Finished,
                "{}",
                rb.display()
            );
            for file in ["archive.ron", "population.ron"] {
                assert!(
                    std::fs::read(ra.join(file)).unwrap() == std::fs::read(rb.join(file)).unwrap(),
                    "{e} run {k}: {file} differs"
                );
            }
            assert_eq!(
                metrics_without_time(&ra.join("metrics.csv")),
                metrics_without_time(&rb.join("metrics.csv")),
                "{e} run {k}: metrics.csv differs"
            );
        }
        if is_allocation(e) {
            let file = |d: &Path| std::fs::read(d.join(e).join("reference.ron")).unwrap();
            assert!(file(a) == file(b), "{e}: reference.ron differs");
        }
    }
}

fn count_rows(metrics: &Path) -> usize {
    std::fs::read_to_string(metrics).map_or(0, |t| t.lines().count().saturating_sub(1))
}

/// Waits (bounded) until `done` holds.
fn wait_for(what: &str, limit: Duration, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < limit, "waited {limit:?} for {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn wait_child(child: &mut Child, limit: Duration) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("the command did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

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

/// A single-node Slurm cluster of this machine, private to the test: its own munge key
/// and socket, configuration, ports and state, all in a temporary directory. Stopped (by
/// pid) when dropped.
struct Cluster {
    dir: tempfile::TempDir,
    pids: Vec<u32>,
}

const DAEMONS: [&str; 3] = [
    "/usr/sbin/munged",
    "/usr/sbin/slurmctld",
    "/usr/sbin/slurmd",
];

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn read_pid(path: &Path) -> Option<u32> {
    std::fs::read_to_string(path).ok()?.trim().parse().ok()
}

impl Cluster {
    /// The cluster, or why it cannot run here.
    fn start() -> Result<Cluster, String> {
        for d in DAEMONS.iter().chain(&["/usr/bin/sbatch"]) {
            if !Path::new(d).exists() {
                return Err(format!(
                    "{d} is missing: install slurm-wlm and munge (.ci/run does)"
                ));
            }
        }
        let uid = Command::new("id").arg("-u").bounded_output().unwrap();
        if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
            return Err("the test cluster runs its daemons as root".to_string());
        }
        let host = Command::new("hostname").arg("-s").bounded_output().unwrap();
        let host = String::from_utf8_lossy(&host.stdout).trim().to_string();
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        for sub in ["state", "spool", "munge"] {
            std::fs::create_dir(d.join(sub)).unwrap();
        }
        let mut key = vec![0u8; 1024];
        std::io::Read::read_exact(&mut std::fs::File::open("/dev/urandom").unwrap(), &mut key)
            .unwrap();
        std::fs::write(d.join("munge.key"), key).unwrap();
        let private = |p: &Path, mode| {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode)).unwrap();
        };
        private(&d.join("munge.key"), 0o600);
        private(&d.join("munge"), 0o700);
        let conf = format!(
            "ClusterName=sheepdog-test\nSlurmctldHost={host}\nSlurmUser=root\nSlurmdUser=root\n\
             AuthType=auth/munge\nAuthInfo=socket={d}/munge/socket\nCredType=cred/munge\n\
             ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nMpiDefault=none\n\
             SchedulerType=sched/backfill\nSchedulerParameters=sched_interval=2\n\
             SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n\
             StateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
             SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
             SlurmctldLogFile={d}/slurmctld.log\nSlurmdLogFile={d}/slurmd.log\n\
             SlurmctldPort={}\nSlurmdPort={}\nReturnToService=2\nKillWait=60\n\
             JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
             NodeName={host} CPUs={cpus} State=UNKNOWN\n\
             PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
            free_port(),
            free_port(),
            d = d.display()
        );
        std::fs::write(d.join("slurm.conf"), conf).unwrap();
        let mut cluster = Cluster {
            dir,
            pids: Vec::new(),
        };
        let d = cluster.dir.path().to_path_buf();
        let daemon = |cluster: &mut Cluster, cmd: &mut Command, pid_file: &Path| {
            let o = cmd.bounded_output().unwrap();
            if !o.status.success() {
                return Err(format!("{cmd:?} failed: {}", printed(&o)));
            }
            let mut pid = None;
            wait_for("a daemon's pid file", Duration::from_secs(30), || {
                pid = read_pid(pid_file);
                pid.is_some()
            });
            cluster.pids.push(pid.unwrap());
            Ok(())
        };
        let munge = |f: &str| format!("--{f}={}", d.join("munge").join(f).display());
        daemon(
            &mut cluster,
            Command::new(DAEMONS[0]).args([
                "--force".to_string(),
                format!("--key-file={}", d.join("munge.key").display()),
                format!("--socket={}", d.join("munge/socket").display()),
                munge("pid-file"),
                munge("log-file"),
                munge("seed-file"),
            ]),
            &d.join("munge/pid-file"),
        )?;
        let conf = d.join("slurm.conf");
        daemon(
            &mut cluster,
            Command::new(DAEMONS[1]).arg("-i").arg("-f").arg(&conf),
            &d.join("slurmctld.pid"),
        )?;
        daemon(
            &mut cluster,
            Command::new(DAEMONS[2]).arg("-f").arg(&conf),
            &d.join("slurmd.pid"),
        )?;
        wait_for("the node to be idle", Duration::from_secs(120), || {
            let o = cluster
                .command("sinfo")
                .args(["--noheader", "--format=%T"])
                .bounded_output()
                .unwrap();
            String::from_utf8_lossy(&o.stdout).trim() == "idle"
        });
        Ok(cluster)
    }

    /// A command talking to this cluster.
    fn command(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", self.dir.path().join("slurm.conf"));
        c
    }

    fn sheepdog(&self) -> Command {
        let mut c = sheepdog();
        c.env("SLURM_CONF", self.dir.path().join("slurm.conf"));
        c
    }

    /// Waits (bounded) until no job is queued or running.
    fn wait_idle(&self, limit: Duration) {
        wait_for("every job to end", limit, || {
            let o = self
                .command("squeue")
                .args(["--noheader"])
                .bounded_output()
                .unwrap();
            o.status.success() && o.stdout.is_empty()
        });
    }

    fn log(&self) -> String {
        ["slurmctld.log", "slurmd.log"]
            .iter()
            .map(|f| std::fs::read_to_string(self.dir.path().join(f)).unwrap_or_default())
            .collect()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        for &pid in self.pids.iter().rev() {
            let _ = Command::new("kill").arg(pid.to_string()).bounded_output();
            let proc = PathBuf::from(format!("/proc/{pid}"));
            let start = Instant::now();
            while proc.exists() && start.elapsed() < Duration::from_secs(20) {
                std::thread::sleep(Duration::from_millis(50));
            }
            if proc.exists() {
                let _ = Command::new("kill")
                    .args(["-KILL", &pid.to_string()])
                    .bounded_output();
            }
        }
    }
}

fn job_ids(out: &Path) -> Vec<(String, String)> {
    std::fs::read_to_string(out.join("slurm/jobs.txt"))
        .unwrap()
        .lines()
        .map(|l| {
            let (id, name) = l.split_once(' ').unwrap();
            (id.to_string(), name.to_string())
        })
        .collect()
}

fn logs(out: &Path) -> String {
    common::snapshot(&out.join("slurm/logs"))
        .into_iter()
        .map(|(name, bytes)| format!("== {name}\n{}", String::from_utf8_lossy(&bytes)))
        .collect()
}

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
    let o = run(&[
        "batch",
        "--study",
        STUDY,
        "--out",
        local.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", printed(&o));

    // The whole study, submitted.
    let cluster_out = dir.path().join("cluster");
    let submitted = output(cluster.sheepdog().args([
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
    assert!(submitted.status.success(), "{}", printed(&submitted));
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
    let o = run(&args);
    assert!(o.status.success(), "{}", printed(&o));
    let cancelled = dir.path().join("cancelled");
    let submit = || {
        let o = output(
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
        assert!(o.status.success(), "{}", printed(&o));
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
    let o = cluster
        .command("scancel")
        .arg(&behaviour)
        .bounded_output()
        .unwrap();
    assert!(o.status.success(), "{}", printed(&o));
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

//! A private single-node Slurm cluster for the tests, started and stopped by pid.

use crate::common::files::snapshot;
use crate::common::spawn::{output, printed, sheepdog};
use crate::common::started::{send, wait_for};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// A single-node Slurm cluster of this machine, private to the test: its own munge key
/// and socket, configuration, ports and state, all in a temporary directory. Stopped (by
/// pid) when dropped.
pub struct Cluster {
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
    pub fn start() -> Result<Cluster, String> {
        for d in DAEMONS.iter().chain(&["/usr/bin/sbatch"]) {
            if !Path::new(d).exists() {
                return Err(format!(
                    "{d} is missing: install slurm-wlm and munge (.ci/run does)"
                ));
            }
        }
        let uid = output(Command::new("id").arg("-u"));
        if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
            return Err("the test cluster runs its daemons as root".to_string());
        }
        let host = output(Command::new("hostname").arg("-s"));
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
             JobCompType=jobcomp/filetxt\nJobCompLoc={d}/jobcomp.log\n\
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
            let o = output(cmd);
            if !o.status.success() {
                return Err(format!("{} failed: {}", o.command, printed(&o)));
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
            let o = output(cluster.command("sinfo").args(["--noheader", "--format=%T"]));
            String::from_utf8_lossy(&o.stdout).trim() == "idle"
        });
        Ok(cluster)
    }

    /// A command talking to this cluster.
    pub fn command(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", self.dir.path().join("slurm.conf"));
        c
    }

    pub fn sheepdog(&self) -> Command {
        let mut c = sheepdog();
        c.env("SLURM_CONF", self.dir.path().join("slurm.conf"));
        c
    }

    /// Waits (bounded) until no job is queued or running.
    pub fn wait_idle(&self, limit: Duration) {
        wait_for("every job to end", limit, || {
            let o = output(self.command("squeue").args(["--noheader"]));
            o.status.success() && o.stdout.is_empty()
        });
    }

    /// Every job and array task that ended, as Slurm's job-completion log records it (what
    /// `sacct` reports where a cluster keeps accounting, which needs a database daemon this
    /// private cluster does not run).
    pub fn completed(&self) -> Vec<Completed> {
        let text = std::fs::read_to_string(self.dir.path().join("jobcomp.log")).unwrap_or_default();
        text.lines().filter_map(Completed::parse).collect()
    }

    pub fn log(&self) -> String {
        ["slurmctld.log", "slurmd.log"]
            .iter()
            .map(|f| std::fs::read_to_string(self.dir.path().join(f)).unwrap_or_default())
            .collect()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        for &pid in self.pids.iter().rev() {
            send(pid, "TERM");
            let proc = PathBuf::from(format!("/proc/{pid}"));
            let start = Instant::now();
            while proc.exists() && start.elapsed() < Duration::from_secs(20) {
                std::thread::sleep(Duration::from_millis(50));
            }
            if proc.exists() {
                send(pid, "KILL");
            }
        }
    }
}

/// The jobs `submit.sh` submitted (`slurm/jobs.txt`): their ids and names.
pub fn job_ids(out: &Path) -> Vec<(String, String)> {
    std::fs::read_to_string(out.join("slurm/jobs.txt"))
        .unwrap()
        .lines()
        .map(|l| {
            let (id, name) = l.split_once(' ').unwrap();
            (id.to_string(), name.to_string())
        })
        .collect()
}

/// Every log the study's jobs wrote, one after another.
pub fn logs(out: &Path) -> String {
    snapshot(&out.join("slurm/logs"))
        .into_iter()
        .map(|(name, bytes)| format!("== {name}\n{}", String::from_utf8_lossy(&bytes)))
        .collect()
}

/// One line of the job-completion log: a job, or a task of an array.
#[derive(Clone, Debug)]
pub struct Completed {
    /// The job's name without `sheepdog-`: the script's stem (`behaviour`, `report`, …).
    pub name: String,
    pub state: String,
    /// Seconds since the epoch (the log's local times, read as UTC: only differences count).
    pub start: i64,
    pub end: i64,
}

impl Completed {
    fn parse(line: &str) -> Option<Completed> {
        let field = |key: &str| {
            line.split_whitespace()
                .find_map(|w| w.strip_prefix(key)?.strip_prefix('='))
        };
        Some(Completed {
            name: field("Name")?
                .strip_prefix("sheepdog-")
                .unwrap_or(field("Name")?)
                .to_string(),
            state: field("JobState")?.to_string(),
            start: seconds(field("StartTime")?)?,
            end: seconds(field("EndTime")?)?,
        })
    }
}

/// `YYYY-MM-DDTHH:MM:SS` as seconds since 1970-01-01T00:00:00.
fn seconds(time: &str) -> Option<i64> {
    let (date, clock) = time.split_once('T')?;
    let d: Vec<i64> = date
        .split('-')
        .map(|p| p.parse().ok())
        .collect::<Option<_>>()?;
    let c: Vec<i64> = clock
        .split(':')
        .map(|p| p.parse().ok())
        .collect::<Option<_>>()?;
    if d.len() != 3 || c.len() != 3 {
        return None;
    }
    // Days from the civil date (Howard Hinnant's algorithm).
    let (y, m) = if d[1] <= 2 {
        (d[0] - 1, d[1] + 9)
    } else {
        (d[0], d[1] - 3)
    };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * m + 2) / 5 + d[2] - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some(days * 86_400 + c[0] * 3600 + c[1] * 60 + c[2])
}

//! `sheepdog slurm`: the study as Slurm jobs, written into OUT/slurm/ and submitted.

use super::slurm_tools::{queued, tool_output};
use crate::analysis::measure::measured::Measurements;
use crate::experiment::atomic::write_atomic;
use crate::experiment::load_study;
use crate::experiment::run::dir::RunStatus;
use crate::experiment::study::batch::{checked_status, effective_study, plan};
use crate::experiment::study::plan::write_plan;
use crate::experiment::study::slurm::scripts::{JobOptions, slurm_dir};
use crate::experiment::study::slurm::submission::{
    Dependency, Done, JOBS_FILE, Submission, recorded_jobs, submission,
};
use anyhow::{Context, Result, bail};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(clap::Args)]
pub struct Args {
    /// Study file (RON), e.g. scenes/study.ron (required).
    #[arg(long)]
    study: PathBuf,
    /// The study's directory on a filesystem every node sees: OUT/<experiment>/run-<k>/,
    /// the plan in OUT/plan/, the job scripts and their logs in OUT/slurm/ (required).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    overrides: super::study_overrides::StudyOverrides,
    /// Slurm partition of every job [default: the cluster's].
    #[arg(long)]
    partition: Option<String>,
    /// Time limit of every job (and array task), HH:MM:SS [default: the partition's].
    #[arg(long)]
    time: Option<String>,
    /// Time limit of each measurement task (a run's corrected metrics and robustness),
    /// when it differs from a run's [default: --time].
    #[arg(long)]
    measure_time: Option<String>,
    /// CPUs of every job; a run uses as many threads.
    #[arg(long, default_value_t = 1)]
    cpus_per_task: u32,
    /// At most this many tasks of an array at once [default: as many as Slurm allows].
    #[arg(long, value_name = "K")]
    max_parallel: Option<u32>,
    /// Slurm account to charge [default: yours].
    #[arg(long)]
    account: Option<String>,
    /// Skip the robustness phase the study file asks for.
    #[arg(long)]
    no_robustness: bool,
    /// Write the scripts and print the sbatch commands, but submit nothing.
    #[arg(long)]
    dry_run: bool,
}

pub fn run(args: Args) -> Result<()> {
    let study = load_study(&args.study)?;
    let options = args.overrides.options(None);
    // The jobs run elsewhere: every path they are given is absolute.
    let out = std::path::absolute(&args.out)
        .with_context(|| format!("cannot resolve {}", args.out.display()))?;
    let effective = effective_study(&study, &options)?;
    let planned = plan(&study, &out, &options)?;
    let mut finished = HashSet::new();
    let mut measured = HashSet::new();
    let measurements = Measurements::of(&effective, args.no_robustness)?;
    for p in &planned {
        if checked_status(p)? == RunStatus::Finished {
            finished.insert(p.dir.clone());
            if measurements.state(&p.dir)?.is_complete() {
                measured.insert(p.dir.clone());
            }
        }
    }
    let sheepdog = std::env::current_exe().context("cannot find the sheepdog binary")?;
    let jobs = JobOptions {
        partition: args.partition,
        time: args.time,
        measure_time: args.measure_time,
        cpus_per_task: args.cpus_per_task,
        max_parallel: args.max_parallel,
        account: args.account,
        no_robustness: args.no_robustness,
    };
    let done = Done {
        finished: &|p| finished.contains(&p.dir),
        measured: &|p| measured.contains(&p.dir),
    };
    let sub = submission(&effective, &planned, &done, &out, &sheepdog, &jobs)?;
    if sub.jobs.is_empty() {
        outln!(
            "all {} runs are finished and measured: nothing to submit (`sheepdog report {}` reports them)",
            planned.len(),
            out.display()
        );
        return Ok(());
    }
    let dir = slurm_dir(&out);
    if !args.dry_run {
        refuse_if_queued(&dir)?;
    }
    write_plan(&effective, &out)?;
    write_scripts(&sub, &dir)?;
    let submit = sub.submit_script(&dir);
    if args.dry_run {
        super::output::write_stdout(submit.as_bytes())?;
        eprintln!(
            "dry run: scripts written to {}, nothing submitted ({} of {} runs to do)",
            dir.display(),
            planned.len() - finished.len(),
            planned.len()
        );
        return Ok(());
    }
    let ids = submit_jobs(&sub, &dir)?;
    for (job, id) in sub.jobs.iter().zip(&ids) {
        let tasks = job
            .tasks
            .as_ref()
            .map_or(String::new(), |t| format!(", {} tasks", t.len()));
        let after = match &job.dependency {
            None => String::new(),
            Some(Dependency::AfterOkTasks(j, t)) => {
                format!(", after {} of job {}", plural(t.len(), "task"), ids[*j])
            }
            Some(Dependency::AfterOk(j)) => format!(", after job {}", ids[*j]),
            Some(Dependency::AfterCorr(j)) => {
                format!(", each task after its own of job {}", ids[*j])
            }
            Some(Dependency::AfterAny(js)) => format!(", after {} jobs end", js.len()),
        };
        outln!("submitted {} as job {id}{tasks}{after}", job.name);
    }
    eprintln!(
        "{} of {} runs to do; `sheepdog status {}` and `squeue -j {}` show how far they are",
        planned.len() - finished.len(),
        planned.len(),
        out.display(),
        ids.join(",")
    );
    Ok(())
}

fn plural(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

/// The scripts of `sub` in `dir`, and none of an earlier submission's that it lacks.
fn write_scripts(sub: &Submission, dir: &Path) -> Result<()> {
    let logs = dir.join("logs");
    std::fs::create_dir_all(&logs).with_context(|| format!("cannot create {}", logs.display()))?;
    let ours = |name: &str| {
        name == "submit.sh"
            || name == "behaviour.sh"
            || name == "report.sh"
            || name.starts_with("measure-")
            || name.starts_with("merge-")
            || name.starts_with("allocation-")
    };
    for entry in std::fs::read_dir(dir)?.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.ends_with(".sh")
            && ours(&name)
            && !sub.jobs.iter().any(|j| format!("{}.sh", j.name) == name)
        {
            std::fs::remove_file(entry.path())
                .with_context(|| format!("cannot remove {}", entry.path().display()))?;
        }
    }
    let scripts = sub
        .jobs
        .iter()
        .map(|j| (format!("{}.sh", j.name), j.script.clone()))
        .chain([("submit.sh".to_string(), sub.submit_script(dir))]);
    for (name, text) in scripts {
        let path = dir.join(name);
        write_atomic(&path, text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        make_executable(&path)?;
    }
    Ok(())
}

#[cfg(unix)]
fn make_executable(path: &Path) -> Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
        .with_context(|| format!("cannot make {} executable", path.display()))
}

#[cfg(not(unix))]
fn make_executable(_: &Path) -> Result<()> {
    Ok(())
}

/// Where a Slurm tool cannot run: what to do instead.
const NO_SLURM: &str = " (--dry-run writes the scripts without submitting)";

/// Two submissions of one study at once would run the same runs twice into the same files.
fn refuse_if_queued(dir: &Path) -> Result<()> {
    let ids: Vec<String> = recorded_jobs(dir)?.into_iter().map(|j| j.id).collect();
    if ids.is_empty() {
        return Ok(());
    }
    let queued = queued(&ids, NO_SLURM)?;
    let mut still: Vec<&str> = Vec::new();
    for q in &queued {
        if !still.contains(&q.job.as_str()) {
            still.push(&q.job);
        }
    }
    if !still.is_empty() {
        bail!(
            "jobs {} of this study's last submission are still queued or running: wait for them to end, or `scancel {}`, then submit again (nothing was submitted)",
            still.join(", "),
            still.join(" ")
        );
    }
    Ok(())
}

fn submit_jobs(sub: &Submission, dir: &Path) -> Result<Vec<String>> {
    let mut ids: Vec<String> = Vec::new();
    let mut record = String::new();
    for (k, job) in sub.jobs.iter().enumerate() {
        let args = sub.sbatch_args(k, &ids);
        let mut sbatch = Command::new("sbatch");
        let submitted = tool_output("sbatch", sbatch.args(&args).current_dir(dir), NO_SLURM)
            .with_context(|| {
                if ids.is_empty() {
                    format!("submitting {}.sh (nothing was submitted)", job.name)
                } else {
                    format!(
                        "submitting {}.sh; jobs {} were submitted before it: `scancel {}` withdraws them",
                        job.name,
                        ids.join(", "),
                        ids.join(" ")
                    )
                }
            })?;
        let id = submitted.trim().split(';').next().unwrap_or("").to_string();
        if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
            bail!(
                "sbatch printed `{}` for {}.sh, not a job ID",
                submitted.trim(),
                job.name
            );
        }
        record.push_str(&format!("{id} {}\n", job.name));
        let path = dir.join(JOBS_FILE);
        write_atomic(&path, record.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        ids.push(id);
    }
    Ok(ids)
}

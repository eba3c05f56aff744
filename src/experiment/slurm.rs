//! A study as Slurm jobs: the job scripts and the order and dependencies they are
//! submitted in. Nothing here runs or submits anything; `sheepdog slurm` writes the
//! scripts and submits them as `submit.sh` says.
//!
//! The jobs, for the runs of the plan that are not finished:
//! 1. `behaviour.sh`: one array of every behaviour run (SHOM, SHET, MHOM, MHET);
//! 2. `merge-<scene>.sh` per scene with allocation runs: their reference archives, merged
//!    from the finished runs of their source experiments, after exactly those tasks;
//! 3. `allocation-<scene>.sh`: the scene's allocation runs (ASHET, AMHET) as an array,
//!    after the scene's merge (Slurm's dependencies hold for a whole array, so one array
//!    per scene lets each start as soon as its own references are merged);
//! 4. `report.sh`: any corrected metrics the tasks left, the robustness phase the study
//!    asks for and the report, after every other job has ended however it ended, so a
//!    partial study still gets a report.
//!
//! Array task IDs follow one fixed rule, stated in each script: in a list of experiments
//! (the study's behaviour experiments, or a scene's allocation experiments, in the order
//! of the study file), task i is run `i % runs` of experiment `i / runs`. The same task ID
//! is the same run in every submission, so a resubmission lists only the unfinished IDs.

use super::batch::PlannedRun;
use super::experiment_file::{Study, StudyExperiment};
use super::run::dir::{RunDir, RunStatus};
use super::run::reference::REFERENCE;
use super::study_plan::{PLAN_DIR, PLAN_PERTURBATIONS, plan_path};
use crate::evo::algorithm::GenomeKind;
use anyhow::{Result, bail};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// What the user chose for every job.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JobOptions {
    pub partition: Option<String>,
    /// A Slurm time limit: `MM`, `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM` or `D-HH:MM:SS`.
    pub time: Option<String>,
    pub cpus_per_task: u32,
    /// At most this many tasks of an array at once (`--array=…%K`).
    pub max_parallel: Option<u32>,
    pub account: Option<String>,
    /// Skip the robustness phase the study asks for.
    pub no_robustness: bool,
}

/// Seconds before the time limit at which Slurm sends SIGTERM, so that a run can finish
/// its generation and checkpoint before it is killed.
pub const SIGNAL_LEAD_S: u32 = 120;

/// How a job waits for others, by their indices in `Submission::jobs`.
#[derive(Clone, Debug, PartialEq)]
pub enum Dependency {
    /// Until these tasks of an array job have all succeeded.
    AfterOkTasks(usize, Vec<u32>),
    /// Until this job has succeeded.
    AfterOk(usize),
    /// Until these jobs have ended, however.
    AfterAny(Vec<usize>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// The script's file stem, e.g. `merge-easy`; also the job's name after `sheepdog-`.
    pub name: String,
    pub script: String,
    /// The array's task IDs, for array jobs.
    pub tasks: Option<Vec<u32>>,
    pub dependency: Option<Dependency>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Submission {
    /// In the order they are submitted: every job after those it depends on.
    pub jobs: Vec<Job>,
}

/// Checks a Slurm time limit (`--time`).
pub fn time_problem(time: &str) -> Option<String> {
    let (days, clock) = match time.split_once('-') {
        Some((d, rest)) => (Some(d), rest),
        None => (None, time),
    };
    let parts: Vec<&str> = clock.split(':').collect();
    let digits = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_digit());
    let ok = days.is_none_or(digits)
        && parts.iter().all(|p| digits(p))
        && parts.len() <= 3
        && (days.is_none() || !parts.is_empty());
    (!ok).then(|| {
        format!("--time {time}: a Slurm time limit is HH:MM:SS (or MM, MM:SS, D-HH, D-HH:MM, D-HH:MM:SS)")
    })
}

/// Single-quotes `s` for the shell.
pub fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn path_arg(p: &Path) -> String {
    shell_quote(&p.to_string_lossy())
}

/// `0-3,5,7-9`, the array IDs in Slurm's compressed form.
pub fn array_ranges(ids: &[u32]) -> String {
    let mut out = Vec::new();
    let mut k = 0;
    while k < ids.len() {
        let start = ids[k];
        let mut end = start;
        while k + 1 < ids.len() && ids[k + 1] == end + 1 {
            k += 1;
            end = ids[k];
        }
        out.push(if start == end {
            start.to_string()
        } else {
            format!("{start}-{end}")
        });
        k += 1;
    }
    out.join(",")
}

/// A name made of letters, digits, - and _ (scene names go into file and job names).
fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// One list of experiments whose runs are the tasks of one array.
struct ArrayList<'a> {
    experiments: Vec<&'a str>,
    runs: u32,
}

impl ArrayList<'_> {
    fn task(&self, experiment: &str, run: u32) -> u32 {
        let i = self
            .experiments
            .iter()
            .position(|e| *e == experiment)
            .expect("the experiment is in the list");
        i as u32 * self.runs + run
    }
}

struct Writer<'a> {
    options: &'a JobOptions,
    out: &'a Path,
    sheepdog: &'a Path,
}

impl Writer<'_> {
    fn header(&self, name: &str, what: &str, tasks: Option<&[u32]>) -> String {
        let mut s = String::from("#!/bin/bash\n");
        let _ = writeln!(s, "# The study in {}: {what}.", self.out.display());
        let _ = writeln!(
            s,
            "# Written by `sheepdog slurm`; submit.sh beside it submits every job of the study"
        );
        let _ = writeln!(s, "# in order, each after those it depends on.");
        let _ = writeln!(s, "#SBATCH --job-name=sheepdog-{name}");
        if let Some(tasks) = tasks {
            let throttle = self
                .options
                .max_parallel
                .map_or(String::new(), |k| format!("%{k}"));
            let _ = writeln!(s, "#SBATCH --array={}{throttle}", array_ranges(tasks));
        }
        let _ = writeln!(s, "#SBATCH --cpus-per-task={}", self.options.cpus_per_task);
        if let Some(t) = &self.options.time {
            let _ = writeln!(s, "#SBATCH --time={t}");
        }
        if let Some(p) = &self.options.partition {
            let _ = writeln!(s, "#SBATCH --partition={p}");
        }
        if let Some(a) = &self.options.account {
            let _ = writeln!(s, "#SBATCH --account={a}");
        }
        // SIGTERM to the script itself (which execs sheepdog) ahead of the time limit:
        // the run stops after its current generation's checkpoint.
        let _ = writeln!(s, "#SBATCH --signal=B:TERM@{SIGNAL_LEAD_S}");
        // A task requeued after a node failure or preemption resumes its checkpoint.
        let _ = writeln!(s, "#SBATCH --requeue");
        let _ = writeln!(s, "#SBATCH --open-mode=append");
        let log = slurm_dir(self.out).join("logs").join(if tasks.is_some() {
            format!("{name}-%a.out")
        } else {
            format!("{name}.out")
        });
        let _ = writeln!(s, "#SBATCH --output={}", log.display());
        s.push_str("set -euo pipefail\n");
        s.push_str("export RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
        s
    }

    /// An array running one run per task of `list`.
    fn array_script(&self, name: &str, what: &str, list: &ArrayList, tasks: &[u32]) -> String {
        let mut s = self.header(name, what, Some(tasks));
        let _ = writeln!(
            s,
            "\n# Task i is run i % runs of experiment i / runs of this list (the study's order):"
        );
        let _ = writeln!(s, "experiments=({})", list.experiments.join(" "));
        let _ = writeln!(s, "runs={}", list.runs);
        for (i, e) in list.experiments.iter().enumerate() {
            let first = i as u32 * list.runs;
            let _ = writeln!(
                s,
                "#   tasks {first}-{}: {e} runs 0-{}",
                first + list.runs - 1,
                list.runs - 1
            );
        }
        s.push_str("experiment=${experiments[$((SLURM_ARRAY_TASK_ID / runs))]}\n");
        s.push_str("run=$((SLURM_ARRAY_TASK_ID % runs))\n");
        let _ = writeln!(
            s,
            "exec {} batch --study {} --out {} --only \"$experiment\" --run \"$run\" --no-robustness",
            path_arg(self.sheepdog),
            path_arg(&plan_path(self.out)),
            path_arg(self.out)
        );
        s
    }

    /// The reference archive of each allocation experiment of `runs`, merged from its
    /// source experiment's runs.
    fn merge_script(&self, scene: &str, runs: &[&PlannedRun]) -> String {
        let name = format!("merge-{}", file_safe(scene));
        let mut s = self.header(
            &name,
            &format!(
                "the reference archives of the allocation runs on {scene}, merged from finished runs"
            ),
            None,
        );
        s.push('\n');
        let mut merged: Vec<&str> = Vec::new();
        for p in runs {
            if merged.contains(&p.experiment.name.as_str()) {
                continue;
            }
            merged.push(&p.experiment.name);
            let target = self.out.join(&p.experiment.name).join(REFERENCE);
            let sources: Vec<String> = p.reference_runs.iter().map(|d| path_arg(d)).collect();
            let _ = writeln!(
                s,
                "{} reference --out {} {}",
                path_arg(self.sheepdog),
                path_arg(&target),
                sources.join(" ")
            );
        }
        s
    }

    /// Corrected metrics the tasks could not write, the robustness phase the study asks
    /// for (unless told not to), then the report.
    fn report_script(&self, study: &Study) -> String {
        let mut s = self.header(
            "report",
            "the study's robustness phase and its report, once every other job has ended",
            None,
        );
        s.push('\n');
        let (sheepdog, out) = (path_arg(self.sheepdog), path_arg(self.out));
        let robustness = study
            .robustness
            .as_ref()
            .filter(|_| !self.options.no_robustness);
        if study.corrected_trials == 0 && robustness.is_none() {
            let _ = writeln!(s, "exec {sheepdog} report {out}");
            return s;
        }
        s.push_str(
            "# Measured on the runs that finished; the report says what is missing.\nstatus=0\n",
        );
        if study.corrected_trials > 0 {
            s.push_str("# Each task measured its run's corrected metrics; this catches up on any it could not.\n");
            let _ = writeln!(
                s,
                "{sheepdog} corrected {out} --trials {} --quiet || status=$?",
                study.corrected_trials
            );
        }
        if let Some(phase) = robustness {
            let perturbations = match &phase.perturbations {
                Some(_) => format!(
                    " --perturbations {}",
                    path_arg(&self.out.join(PLAN_DIR).join(PLAN_PERTURBATIONS))
                ),
                None => String::new(),
            };
            let _ = writeln!(
                s,
                "{sheepdog} robustness {out} --trials {} --budget {} --seed {}{perturbations} || status=$?",
                phase.trials, phase.budget, phase.seed
            );
        }
        let _ = writeln!(s, "{sheepdog} report {out}");
        s.push_str("exit \"$status\"\n");
        s
    }
}

/// Which runs of the plan are done: the submission leaves those out.
pub type IsFinished<'a> = &'a dyn Fn(&PlannedRun) -> bool;

fn is_allocation(e: &StudyExperiment) -> bool {
    e.algorithm.genome_kind() == GenomeKind::Allocation
}

/// The jobs that finish the study: `planned` is every run of the selected experiments
/// (`batch::plan`), `study` the plan they come from, `finished` says which are done.
/// `out` and `sheepdog` (the binary the jobs run) should be absolute paths.
pub fn submission(
    study: &Study,
    planned: &[PlannedRun],
    finished: IsFinished,
    out: &Path,
    sheepdog: &Path,
    options: &JobOptions,
) -> Result<Submission> {
    if options.cpus_per_task == 0 {
        bail!("--cpus-per-task must be at least 1");
    }
    if options.max_parallel == Some(0) {
        bail!("--max-parallel must be at least 1");
    }
    if let Some(problem) = options.time.as_deref().and_then(time_problem) {
        bail!(problem);
    }
    let writer = Writer {
        options,
        out,
        sheepdog,
    };
    let behaviour = ArrayList {
        experiments: study
            .experiments
            .iter()
            .filter(|e| !is_allocation(e))
            .map(|e| e.name.as_str())
            .collect(),
        runs: study.runs,
    };
    let todo: Vec<&PlannedRun> = planned.iter().filter(|p| !finished(p)).collect();
    let mut jobs = Vec::new();
    let mut behaviour_tasks: Vec<u32> = todo
        .iter()
        .filter(|p| p.reference_runs.is_empty())
        .map(|p| behaviour.task(&p.experiment.name, p.run))
        .collect();
    behaviour_tasks.sort_unstable();
    if !behaviour_tasks.is_empty() {
        jobs.push(Job {
            name: "behaviour".to_string(),
            script: writer.array_script(
                "behaviour",
                "the behaviour runs (SHOM, SHET, MHOM, MHET)",
                &behaviour,
                &behaviour_tasks,
            ),
            tasks: Some(behaviour_tasks),
            dependency: None,
        });
    }
    // Scenes in the order the study first names them.
    let mut scenes: Vec<&str> = Vec::new();
    for e in study.experiments.iter().filter(|e| is_allocation(e)) {
        if !scenes.contains(&e.scene.name.as_str()) {
            scenes.push(&e.scene.name);
        }
    }
    for scene in scenes {
        let runs: Vec<&PlannedRun> = todo
            .iter()
            .copied()
            .filter(|p| !p.reference_runs.is_empty() && p.experiment.scene.name == scene)
            .collect();
        if runs.is_empty() {
            continue;
        }
        let waits_for = source_tasks(&runs, planned, finished, &behaviour)?;
        let merge = Job {
            name: format!("merge-{}", file_safe(scene)),
            script: writer.merge_script(scene, &runs),
            tasks: None,
            // Waiting for tasks implies the behaviour array is there, and is job 0.
            dependency: (!waits_for.is_empty()).then_some(Dependency::AfterOkTasks(0, waits_for)),
        };
        jobs.push(merge);
        let merge_job = jobs.len() - 1;
        let list = ArrayList {
            experiments: study
                .experiments
                .iter()
                .filter(|e| is_allocation(e) && e.scene.name == scene)
                .map(|e| e.name.as_str())
                .collect(),
            runs: study.runs,
        };
        let mut tasks: Vec<u32> = runs
            .iter()
            .map(|p| list.task(&p.experiment.name, p.run))
            .collect();
        tasks.sort_unstable();
        let name = format!("allocation-{}", file_safe(scene));
        jobs.push(Job {
            script: writer.array_script(
                &name,
                &format!("the allocation runs (ASHET, AMHET) on {scene}"),
                &list,
                &tasks,
            ),
            name,
            tasks: Some(tasks),
            dependency: Some(Dependency::AfterOk(merge_job)),
        });
    }
    if !jobs.is_empty() {
        let others: Vec<usize> = (0..jobs.len()).collect();
        jobs.push(Job {
            name: "report".to_string(),
            script: writer.report_script(study),
            tasks: None,
            dependency: Some(Dependency::AfterAny(others)),
        });
    }
    Ok(Submission { jobs })
}

/// The behaviour tasks whose runs the reference archives of allocation runs `runs` are
/// merged from and that are still to do: the merge waits for exactly those.
fn source_tasks(
    runs: &[&PlannedRun],
    planned: &[PlannedRun],
    finished: IsFinished,
    behaviour: &ArrayList,
) -> Result<Vec<u32>> {
    let mut tasks: Vec<u32> = Vec::new();
    for p in runs {
        for source in &p.reference_runs {
            match planned.iter().find(|q| &q.dir == source) {
                Some(q) if !finished(q) => tasks.push(behaviour.task(&q.experiment.name, q.run)),
                Some(_) => {}
                // A source experiment left out of the selection must be done already.
                None if is_finished_on_disk(source) => {}
                None => bail!(
                    "{} merges its reference archive from {}, which is not finished and not part of this submission: add its experiment to --only",
                    p.experiment.name,
                    source.display()
                ),
            }
        }
    }
    tasks.sort_unstable();
    tasks.dedup();
    Ok(tasks)
}

fn is_finished_on_disk(source: &Path) -> bool {
    RunDir::new(source)
        .status()
        .is_ok_and(|s| s == RunStatus::Finished)
}

impl Submission {
    /// The `sbatch` arguments of job `k`, given the IDs of the jobs before it.
    pub fn sbatch_args(&self, k: usize, ids: &[String]) -> Vec<String> {
        let job = &self.jobs[k];
        let mut args = vec!["--parsable".to_string()];
        match &job.dependency {
            None => {}
            Some(Dependency::AfterOkTasks(j, tasks)) => {
                let list: Vec<String> = tasks.iter().map(|t| format!("{}_{t}", ids[*j])).collect();
                args.push("--kill-on-invalid-dep=yes".to_string());
                args.push(format!("--dependency=afterok:{}", list.join(":")));
            }
            Some(Dependency::AfterOk(j)) => {
                args.push("--kill-on-invalid-dep=yes".to_string());
                args.push(format!("--dependency=afterok:{}", ids[*j]));
            }
            Some(Dependency::AfterAny(js)) => {
                let list: Vec<&str> = js.iter().map(|j| ids[*j].as_str()).collect();
                args.push(format!("--dependency=afterany:{}", list.join(":")));
            }
        }
        args.push(format!("{}.sh", job.name));
        args
    }

    /// `submit.sh`: the `sbatch` commands, in order, each job's ID in a shell variable.
    pub fn submit_script(&self, slurm_dir: &Path) -> String {
        let mut s = String::from(
            "#!/bin/bash\n# Submits the study's jobs in order, each after those it depends on: what\n# `sheepdog slurm` runs (and, with --dry-run, prints).\nset -euo pipefail\n",
        );
        let _ = writeln!(s, "cd {}", path_arg(slurm_dir));
        let vars: Vec<String> = self.jobs.iter().map(|j| j.name.replace('-', "_")).collect();
        let ids: Vec<String> = vars.iter().map(|v| format!("${{{v}}}")).collect();
        for (k, var) in vars.iter().enumerate() {
            let args = self.sbatch_args(k, &ids);
            let _ = writeln!(s, "{var}=$(sbatch {} | cut -d';' -f1)", args.join(" "));
        }
        let _ = writeln!(s, "echo \"submitted {}\"", ids.join(" "));
        s
    }
}

/// Where a study's Slurm files go.
pub fn slurm_dir(out: &Path) -> PathBuf {
    out.join("slurm")
}

/// The jobs of a study's latest submission, one `ID NAME` per line, in its Slurm directory.
pub const JOBS_FILE: &str = "jobs.txt";

/// The job IDs of the latest submission recorded in `slurm_dir`, none if there was none.
pub fn recorded_jobs(slurm_dir: &Path) -> Result<Vec<String>> {
    let path = slurm_dir.join(JOBS_FILE);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(Vec::new());
    };
    let mut ids = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let id = line.split_whitespace().next().unwrap_or("");
        if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
            bail!(
                "{}:{}: `{line}` is not `JOB-ID NAME` (sheepdog slurm writes this file: delete it if you know no job of the study is queued)",
                path.display(),
                k + 1
            );
        }
        ids.push(id.to_string());
    }
    Ok(ids)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_ids_are_compressed_into_ranges() {
        assert_eq!(array_ranges(&[0, 1, 2, 3]), "0-3");
        assert_eq!(array_ranges(&[0, 2, 3, 4, 7]), "0,2-4,7");
        assert_eq!(array_ranges(&[5]), "5");
    }

    #[test]
    fn time_limits_are_checked() {
        for ok in ["30", "30:00", "04:00:00", "1-00", "1-12:00", "2-00:00:00"] {
            assert_eq!(time_problem(ok), None, "{ok}");
        }
        for bad in ["", "4h", "1:2:3:4", "-1", "a-10", "10::"] {
            assert!(time_problem(bad).is_some(), "{bad}");
        }
    }

    #[test]
    fn quoting_survives_quotes() {
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
    }
}

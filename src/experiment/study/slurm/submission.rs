//! The submission of a study's Slurm jobs: which jobs finish the study, each after those it
//! depends on, as `sbatch` command lines and as `submit.sh`; and the record of the jobs a
//! submission queued.

use super::scripts::{ArrayList, JobOptions, Tasks, Writer, file_safe, path_arg, time_problem};
use crate::evo::genome::GenomeKind;
use crate::experiment::run::dir::{RunDir, RunStatus};
use crate::experiment::study::batch::PlannedRun;
use crate::experiment::study_file::{Study, StudyExperiment};
use anyhow::{Result, bail};
use std::fmt::Write;
use std::path::Path;

/// How a job waits for others, by their indices in `Submission::jobs`.
#[derive(Clone, Debug, PartialEq)]
pub enum Dependency {
    /// Until these tasks of an array job have all succeeded.
    AfterOkTasks(usize, Vec<u32>),
    /// Until this job has succeeded.
    AfterOk(usize),
    /// Each task until the task of the same ID of this array job has succeeded.
    AfterCorr(usize),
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

/// Which runs of the plan are done (evolved, or measured): the submission leaves those out.
pub type IsFinished<'a> = &'a dyn Fn(&PlannedRun) -> bool;

/// Which of the plan's runs are finished and which of those measured as the study asks.
pub struct Done<'a> {
    pub finished: IsFinished<'a>,
    pub measured: IsFinished<'a>,
}

fn is_allocation(e: &StudyExperiment) -> bool {
    e.algorithm.genome_kind() == GenomeKind::Allocation
}

/// The jobs that finish the study: `planned` is every run of the selected experiments
/// (`batch::plan`), `study` the plan they come from, `done` says which are evolved and
/// which measured. `out` and `sheepdog` (the binary the jobs run) should be absolute
/// paths.
///
/// Each array of runs has a measurement array of the same task IDs, each of whose tasks
/// waits for its own run's task (`aftercorr`), not for the whole array: a run is measured
/// as soon as it is finished, while the other runs evolve, and its measurement has its own
/// time limit. Runs evolved by an earlier submission and not yet measured are one more
/// measurement array, which waits for nothing.
pub fn submission(
    study: &Study,
    planned: &[PlannedRun],
    done: &Done,
    out: &Path,
    sheepdog: &Path,
    options: &JobOptions,
) -> Result<Submission> {
    let finished = done.finished;
    if options.cpus_per_task == 0 {
        bail!("--cpus-per-task must be at least 1");
    }
    if options.max_parallel == Some(0) {
        bail!("--max-parallel must be at least 1");
    }
    for (flag, time) in [
        ("--time", &options.time),
        ("--measure-time", &options.measure_time),
    ] {
        if let Some(problem) = time.as_deref().and_then(|t| time_problem(flag, t)) {
            bail!(problem);
        }
    }
    let measures =
        study.corrected_trials > 0 || (study.robustness.is_some() && !options.no_robustness);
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
        jobs.push(array_job(
            &writer,
            "behaviour",
            "the behaviour runs (SHOM, SHET, MHOM, MHET)",
            &behaviour,
            behaviour_tasks.clone(),
            Tasks::Evolve,
            None,
        ));
        if measures {
            jobs.push(array_job(
                &writer,
                "measure-behaviour",
                "the measurements of each behaviour run, once it is finished",
                &behaviour,
                behaviour_tasks,
                Tasks::Measure,
                Some(Dependency::AfterCorr(0)),
            ));
        }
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
        jobs.push(array_job(
            &writer,
            &name,
            &format!("the allocation runs (ASHET, AMHET) on {scene}"),
            &list,
            tasks.clone(),
            Tasks::Evolve,
            Some(Dependency::AfterOk(merge_job)),
        ));
        if measures {
            let allocation_job = jobs.len() - 1;
            jobs.push(array_job(
                &writer,
                &format!("measure-{name}"),
                &format!("the measurements of each allocation run on {scene}, once it is finished"),
                &list,
                tasks,
                Tasks::Measure,
                Some(Dependency::AfterCorr(allocation_job)),
            ));
        }
    }
    if measures {
        let all = ArrayList {
            experiments: study.experiments.iter().map(|e| e.name.as_str()).collect(),
            runs: study.runs,
        };
        let mut tasks: Vec<u32> = planned
            .iter()
            .filter(|p| finished(p) && !(done.measured)(p))
            .map(|p| all.task(&p.experiment.name, p.run))
            .collect();
        tasks.sort_unstable();
        if !tasks.is_empty() {
            jobs.push(array_job(
                &writer,
                "measure-finished",
                "the measurements of runs an earlier submission finished",
                &all,
                tasks,
                Tasks::Measure,
                None,
            ));
        }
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

/// The array job `name`: `what` it runs (for its script's heading), and its `tasks` of
/// `list`, which it evolves or measures (`does`).
fn array_job(
    writer: &Writer,
    name: &str,
    what: &str,
    list: &ArrayList,
    tasks: Vec<u32>,
    does: Tasks,
    dependency: Option<Dependency>,
) -> Job {
    Job {
        name: name.to_string(),
        script: writer.array_script(name, what, list, &tasks, does),
        tasks: Some(tasks),
        dependency,
    }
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
            Some(Dependency::AfterCorr(j)) => {
                args.push("--kill-on-invalid-dep=yes".to_string());
                args.push(format!("--dependency=aftercorr:{}", ids[*j]));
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

/// The jobs of a study's latest submission, one `ID NAME` per line, in its Slurm directory.
pub const JOBS_FILE: &str = "jobs.txt";

/// A job of a submission, as `jobs.txt` records it.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedJob {
    pub id: String,
    /// The script's stem, e.g. `behaviour`.
    pub name: String,
}

/// The jobs of the latest submission recorded in `slurm_dir`, none if there was none.
pub fn recorded_jobs(slurm_dir: &Path) -> Result<Vec<RecordedJob>> {
    let path = slurm_dir.join(JOBS_FILE);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(Vec::new());
    };
    let mut jobs = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let id = words.next().unwrap_or("");
        if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
            bail!(
                "{}:{}: `{line}` is not `JOB-ID NAME` (sheepdog slurm writes this file: delete it if you know no job of the study is queued)",
                path.display(),
                k + 1
            );
        }
        jobs.push(RecordedJob {
            id: id.to_string(),
            name: words.next().unwrap_or("").to_string(),
        });
    }
    Ok(jobs)
}

//! `sheepdog status`: per experiment of a study, runs evolved, started and missing, finished
//! runs measured (corrected metrics, robustness), and the study's jobs still in Slurm's
//! queue; as a table, or as JSON for scripts.

use crate::analysis::measure::measured::{Measured, Measurements};
use crate::experiment::study::plan::load_plan;
use crate::experiment::study::slurm::scripts::slurm_dir;
use crate::experiment::study::slurm::submission::{RecordedJob, recorded_jobs};
use crate::experiment::study::status::{RunState, study_status};
use anyhow::Result;
use serde::Serialize;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// A study's directory, as `sheepdog batch --out` or `sheepdog slurm --out` fills it.
    dir: PathBuf,
    /// Print the status as one JSON object, for scripts.
    #[arg(long)]
    json: bool,
}

/// The status as `--json` prints it.
#[derive(Serialize)]
struct Status {
    dir: PathBuf,
    /// Whether the study's plan was found: without one, runs never started are not known
    /// and the measurements the study asks for are not either.
    planned: bool,
    experiments: Vec<Experiment>,
    totals: Counts,
    /// The last submission's jobs, with their tasks still queued and running; None when
    /// the study was never submitted to Slurm.
    jobs: Option<Vec<Job>>,
    /// Why the queue could not be read, when it could not.
    queue_error: Option<String>,
}

#[derive(Serialize, Default, Clone, Copy)]
struct Counts {
    /// Runs planned (or, without a plan, found).
    total: usize,
    finished: usize,
    started: usize,
    missing: usize,
    damaged: usize,
    /// Finished runs with their corrected metrics; None when the study asks for none.
    corrected: Option<usize>,
    /// Finished runs with their robustness rows; None when the study asks for none.
    robustness: Option<usize>,
}

#[derive(Serialize)]
struct Experiment {
    name: String,
    #[serde(flatten)]
    counts: Counts,
    runs: Vec<Run>,
}

#[derive(Serialize)]
struct Run {
    run: u32,
    /// finished, started, missing or damaged.
    state: &'static str,
    /// For a started run: its last checkpointed generation, and how many it will have.
    generation: Option<u32>,
    generations: Option<u32>,
    /// For a finished run (yes, no, not_asked); None otherwise.
    corrected: Option<Measured>,
    robustness: Option<Measured>,
    /// For a damaged run: what reading it said.
    problem: Option<String>,
}

#[derive(Serialize)]
struct Job {
    id: String,
    name: String,
    pending: usize,
    running: usize,
}

fn add(total: &mut Option<usize>, n: Option<usize>) {
    if let Some(n) = n {
        *total = Some(total.unwrap_or(0) + n);
    }
}

fn gather(dir: &Path) -> Result<Status> {
    let status = study_status(dir)?;
    let measurements = match load_plan(dir)? {
        Some(plan) => Some(Measurements::of(&plan, false)?),
        None => None,
    };
    let mut experiments = Vec::new();
    let mut totals = Counts::default();
    for e in &status.experiments {
        let mut counts = Counts::default();
        let mut runs = Vec::new();
        for (k, state) in &e.runs {
            let dir = dir.join(&e.name).join(format!("run-{k}"));
            let mut run = Run {
                run: *k,
                state: "missing",
                generation: None,
                generations: None,
                corrected: None,
                robustness: None,
                problem: None,
            };
            match state {
                RunState::Finished => {
                    run.state = "finished";
                    counts.finished += 1;
                    if let Some(m) = &measurements {
                        match m.state(&dir) {
                            Ok(s) => {
                                run.corrected = Some(s.corrected);
                                run.robustness = Some(s.robustness);
                            }
                            Err(e) => {
                                run.state = "damaged";
                                run.problem = Some(format!("{e:#}"));
                                counts.finished -= 1;
                                counts.damaged += 1;
                            }
                        }
                    }
                }
                RunState::Started {
                    generation,
                    generations,
                } => {
                    run.state = "started";
                    run.generation = Some(*generation);
                    run.generations = Some(*generations);
                    counts.started += 1;
                }
                RunState::Missing => counts.missing += 1,
                RunState::Damaged(why) => {
                    run.state = "damaged";
                    run.problem = Some(why.clone());
                    counts.damaged += 1;
                }
            }
            runs.push(run);
        }
        counts.total = runs.len();
        let measured = |asked: bool, pick: fn(&Run) -> Option<Measured>| -> Option<usize> {
            asked.then(|| {
                runs.iter()
                    .filter(|r| pick(r) == Some(Measured::Yes))
                    .count()
            })
        };
        let asks = |m: fn(&Measurements) -> bool| measurements.as_ref().is_some_and(m);
        counts.corrected = measured(asks(Measurements::asks_corrected), |r| r.corrected);
        counts.robustness = measured(asks(Measurements::asks_robustness), |r| r.robustness);
        totals.total += counts.total;
        totals.finished += counts.finished;
        totals.started += counts.started;
        totals.missing += counts.missing;
        totals.damaged += counts.damaged;
        add(&mut totals.corrected, counts.corrected);
        add(&mut totals.robustness, counts.robustness);
        experiments.push(Experiment {
            name: e.name.clone(),
            counts,
            runs,
        });
    }
    let recorded = recorded_jobs(&slurm_dir(dir))?;
    let (jobs, queue_error) = if recorded.is_empty() {
        (None, None)
    } else {
        match queued_jobs(&recorded) {
            Ok(jobs) => (Some(jobs), None),
            Err(e) => (None, Some(format!("{e:#}"))),
        }
    };
    Ok(Status {
        dir: dir.to_path_buf(),
        planned: status.planned,
        experiments,
        totals,
        jobs,
        queue_error,
    })
}

fn queued_jobs(recorded: &[RecordedJob]) -> Result<Vec<Job>> {
    let ids: Vec<String> = recorded.iter().map(|j| j.id.clone()).collect();
    let queued = super::slurm_tools::queued(&ids, "")?;
    Ok(recorded
        .iter()
        .map(|j| {
            let count = |state: &str| {
                queued
                    .iter()
                    .filter(|q| q.job == j.id && q.state == state)
                    .count()
            };
            Job {
                id: j.id.clone(),
                name: j.name.clone(),
                pending: count("PENDING"),
                running: count("RUNNING"),
            }
        })
        .collect())
}

/// `n/of`, or `-` when not asked for.
fn fraction(n: Option<usize>, of: usize) -> String {
    n.map_or("-".to_string(), |n| format!("{n}/{of}"))
}

pub fn run(args: Args) -> Result<()> {
    let status = gather(&args.dir)?;
    if args.json {
        let text = serde_json::to_string_pretty(&status)?;
        outln!("{text}");
    } else {
        print_table(&status)?;
    }
    if status.totals.damaged > 0 {
        anyhow::bail!(
            "{} damaged runs in {}",
            status.totals.damaged,
            args.dir.display()
        );
    }
    Ok(())
}

fn print_table(status: &Status) -> Result<()> {
    let width = status
        .experiments
        .iter()
        .map(|e| e.name.len())
        .max()
        .unwrap_or(0)
        .max("experiment".len());
    outln!(
        "{:width$}  finished  started  missing  corrected  robustness",
        "experiment"
    );
    let mut damaged = Vec::new();
    let mut details = Vec::new();
    for e in &status.experiments {
        let c = &e.counts;
        outln!(
            "{:width$}  {:>8}  {:>7}  {:>7}  {:>9}  {:>10}",
            e.name,
            format!("{}/{}", c.finished, c.total),
            c.started,
            c.missing,
            fraction(c.corrected, c.finished),
            fraction(c.robustness, c.finished)
        );
        for r in &e.runs {
            match (r.state, &r.problem) {
                ("started", _) => details.push(format!(
                    "  {} run {}: generation {} of {}",
                    e.name,
                    r.run,
                    r.generation.unwrap_or(0),
                    r.generations.unwrap_or(0)
                )),
                ("damaged", Some(why)) => {
                    damaged.push(format!("  {} run {}: {why}", e.name, r.run))
                }
                _ => {}
            }
        }
        let missing: Vec<String> = e
            .runs
            .iter()
            .filter(|r| r.state == "missing")
            .map(|r| r.run.to_string())
            .collect();
        if !missing.is_empty() && missing.len() < e.runs.len() {
            details.push(format!("  {} missing runs: {}", e.name, missing.join(", ")));
        }
    }
    let t = &status.totals;
    let measured = |what: &str, n: Option<usize>| {
        n.map_or(String::new(), |n| format!("; {n} of {} {what}", t.finished))
    };
    outln!(
        "{} of {} runs finished, {} started, {} missing{}{}{}",
        t.finished,
        t.total,
        t.started,
        t.missing,
        if t.damaged == 0 {
            String::new()
        } else {
            format!(", {} damaged", t.damaged)
        },
        measured("with corrected metrics", t.corrected),
        measured("measured for robustness", t.robustness)
    );
    if !status.planned {
        outln!(
            "(no plan/study.ron here, so runs never started and the measurements the study asks for are not known: only the runs found are counted)"
        );
    }
    if !details.is_empty() {
        outln!("started and missing:");
        for d in &details {
            outln!("{d}");
        }
    }
    match (&status.jobs, &status.queue_error) {
        (Some(jobs), _) => {
            let ids: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
            let queued: Vec<String> = jobs
                .iter()
                .filter(|j| j.pending + j.running > 0)
                .map(|j| {
                    format!(
                        "  {} (job {}): {} pending, {} running",
                        j.name, j.id, j.pending, j.running
                    )
                })
                .collect();
            if queued.is_empty() {
                outln!(
                    "submitted to Slurm as jobs {}: none is queued or running now",
                    ids.join(", ")
                );
            } else {
                outln!(
                    "submitted to Slurm as jobs {}; still queued:",
                    ids.join(", ")
                );
                for q in &queued {
                    outln!("{q}");
                }
            }
        }
        (None, Some(why)) => outln!("submitted to Slurm, but the queue cannot be read: {why}"),
        (None, None) => {}
    }
    if !damaged.is_empty() {
        outln!("damaged (a command reading them refuses them, and says how to recover):");
        for d in &damaged {
            outln!("{d}");
        }
    }
    Ok(())
}

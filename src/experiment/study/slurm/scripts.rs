//! The scripts of a study's Slurm jobs: one array of runs per list of experiments and one
//! measuring them, the merge of an allocation scene's reference archives, and the report.
//! Each states the rule its task IDs follow, and every job stops its run ahead of its time
//! limit and resumes it when requeued.

use crate::experiment::run::reference::REFERENCE;
use crate::experiment::study::batch::PlannedRun;
use crate::experiment::study::plan::{PLAN_CHAMPION_GRID, PLAN_DIR, PLAN_PERTURBATIONS, plan_path};
use crate::experiment::study_file::Study;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// What the user chose for every job.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JobOptions {
    pub partition: Option<String>,
    /// A Slurm time limit: `MM`, `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM` or `D-HH:MM:SS`.
    pub time: Option<String>,
    /// The time limit of a measurement task, when it differs from `time`.
    pub measure_time: Option<String>,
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

/// Checks a Slurm time limit given as `flag`.
pub fn time_problem(flag: &str, time: &str) -> Option<String> {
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
        format!("{flag} {time}: a Slurm time limit is HH:MM:SS (or MM, MM:SS, D-HH, D-HH:MM, D-HH:MM:SS)")
    })
}

/// Single-quotes `s` for the shell.
pub fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

pub(super) fn path_arg(p: &Path) -> String {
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
pub(super) fn file_safe(name: &str) -> String {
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
pub(super) struct ArrayList<'a> {
    pub(super) experiments: Vec<&'a str>,
    pub(super) runs: u32,
}

impl ArrayList<'_> {
    pub(super) fn task(&self, experiment: &str, run: u32) -> u32 {
        let i = self
            .experiments
            .iter()
            .position(|e| *e == experiment)
            .expect("the experiment is in the list");
        i as u32 * self.runs + run
    }
}

/// What an array's tasks do with their runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Tasks {
    /// Evolve them, measuring nothing.
    Evolve,
    /// Measure them (finished) as the study asks: corrected metrics and robustness.
    Measure,
}

pub(super) struct Writer<'a> {
    pub(super) options: &'a JobOptions,
    pub(super) out: &'a Path,
    pub(super) sheepdog: &'a Path,
}

impl Writer<'_> {
    fn header(&self, name: &str, what: &str, tasks: Option<&[u32]>, time: Option<&str>) -> String {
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
        if let Some(t) = time.or(self.options.time.as_deref()) {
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

    /// An array evolving or measuring one run per task of `list`.
    pub(super) fn array_script(
        &self,
        name: &str,
        what: &str,
        list: &ArrayList,
        tasks: &[u32],
        does: Tasks,
    ) -> String {
        let time = match does {
            Tasks::Evolve => None,
            Tasks::Measure => self.options.measure_time.as_deref(),
        };
        let mut s = self.header(name, what, Some(tasks), time);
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
        let what = match (does, self.options.no_robustness) {
            (Tasks::Evolve, _) => "--no-robustness --no-corrected",
            (Tasks::Measure, false) => "--measure-only",
            (Tasks::Measure, true) => "--measure-only --no-robustness",
        };
        let _ = writeln!(
            s,
            "exec {} batch --study {} --out {} --only \"$experiment\" --run \"$run\" {what}",
            path_arg(self.sheepdog),
            path_arg(&plan_path(self.out)),
            path_arg(self.out)
        );
        s
    }

    /// The reference archive of each allocation experiment of `runs`, merged from its
    /// source experiment's runs.
    pub(super) fn merge_script(&self, scene: &str, runs: &[&PlannedRun]) -> String {
        let name = format!("merge-{}", file_safe(scene));
        let mut s = self.header(
            &name,
            &format!(
                "the reference archives of the allocation runs on {scene}, merged from finished runs"
            ),
            None,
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
    /// for (unless told not to): the tasks' rows merged, any run they could not measure
    /// measured, and the baselines; then the report.
    pub(super) fn report_script(&self, study: &Study) -> String {
        let mut s = self.header(
            "report",
            "the study's measurements merged, and its report, once every other job has ended",
            None,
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
            s.push_str("# Each measurement task measured its run's corrected metrics; this catches up on any it could not.\n");
            let _ = writeln!(
                s,
                "{sheepdog} corrected {out} --trials {} --quiet || status=$?",
                study.corrected_trials
            );
        }
        if let Some(phase) = robustness {
            s.push_str("# Each measurement task wrote its run's rows; this merges them into robustness.csv,\n# measures any run it could not, and the baselines.\n");
            let perturbations = match &phase.perturbations {
                Some(_) => format!(
                    " --perturbations {}",
                    path_arg(&self.out.join(PLAN_DIR).join(PLAN_PERTURBATIONS))
                ),
                None => String::new(),
            };
            let mut champion = format!(" --champion {}", phase.champion);
            if phase.champion_grid.is_some() {
                champion.push_str(&format!(
                    " --champion-grid {}",
                    path_arg(&self.out.join(PLAN_DIR).join(PLAN_CHAMPION_GRID))
                ));
            }
            let oracle = match (phase.oracle, phase.oracle_trials) {
                (false, _) => String::new(),
                (true, None) => " --oracle".to_string(),
                (true, Some(s)) => format!(" --oracle --oracle-trials {s}"),
            };
            let _ = writeln!(
                s,
                "{sheepdog} robustness {out} --trials {} --budget {} --seed {}{perturbations}{champion} --search {}{oracle} || status=$?",
                phase.trials, phase.budget, phase.seed, phase.search
            );
        }
        let _ = writeln!(s, "{sheepdog} report {out}");
        s.push_str("exit \"$status\"\n");
        s
    }
}

/// Where a study's Slurm files go.
pub fn slurm_dir(out: &Path) -> PathBuf {
    out.join("slurm")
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
            assert_eq!(time_problem("--time", ok), None, "{ok}");
        }
        for bad in ["", "4h", "1:2:3:4", "-1", "a-10", "10::"] {
            assert!(time_problem("--time", bad).is_some(), "{bad}");
        }
    }

    #[test]
    fn quoting_survives_quotes() {
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
    }
}

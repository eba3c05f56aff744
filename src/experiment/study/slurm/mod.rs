//! A study as Slurm jobs: `scripts`, the job scripts; `submission`, the order and the
//! dependencies they are submitted in. Nothing here runs or submits anything; `sheepdog
//! slurm` writes the scripts and submits them as `submit.sh` says.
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

pub mod scripts;
pub mod submission;

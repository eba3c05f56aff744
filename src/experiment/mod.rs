//! The files a study is made of, and running them. Every file is checked on reading and
//! refused with a message naming the file, the line and the field.
//!
//! - reading and writing any file: `ron_file` (RON, and `FileError`), `csv_file`, `atomic`
//!   (writes a kill cannot leave half done), `checks` (what every file's checks share);
//! - the files a study is written in: `scene_file`, `genome_file`, `experiment_file`,
//!   `study_file`, `perturbation_file`, `baseline_file`;
//! - `run/`: one run in its directory, each of its files, reading it and running it;
//! - `study/`: a study's batch of runs, its plan, its status and its Slurm jobs;
//! - `export`: archives and populations as CSV; `replay`: an archived elite to replay;
//!   `animation_file`: an animated trial and its sidecar.

pub mod animation_file;
pub mod atomic;
pub mod baseline_file;
pub mod champion_rule;
pub mod checks;
pub mod csv_file;
pub mod environment_file;
pub mod experiment_file;
pub mod export;
pub mod genome_file;
pub mod overrides;
pub mod perturbation_file;
pub mod recovery_search;
pub mod replay;
pub mod ron_file;
pub mod run;
pub mod scene_file;
pub mod study;
pub mod study_file;

pub use experiment_file::{Experiment, load_experiment};
pub use ron_file::FileError;
pub use run::dir::{RunDir, RunStatus};
pub use run::running::{RunOptions, RunOutcome};
pub use scene_file::load_scene;
pub use study_file::{Study, load_study};

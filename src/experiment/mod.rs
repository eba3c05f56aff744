//! The files a study is made of: scenes, genomes, experiments and studies, perturbations,
//! baselines, run directories with their checkpoints and results, and batches of runs.
//! Every file is checked on reading and refused with a message naming the file, the line
//! and the field.

pub mod atomic;
pub mod baseline_file;
pub mod batch;
pub mod csv_file;
pub mod experiment_file;
pub mod export;
pub mod genome_file;
pub mod metrics_file;
pub mod perturbation_file;
pub mod replay;
pub mod ron_file;
pub mod run_checks;
pub mod run_dir;
pub mod scene_file;
pub mod slurm;
pub mod study_plan;
pub mod study_status;

pub use experiment_file::{Experiment, Study, load_experiment, load_study};
pub use ron_file::FileError;
pub use run_dir::{RunDir, RunOptions, RunOutcome, RunStatus};
pub use scene_file::load_scene;

//! A study: every experiment's runs, run as a batch (`batch`: which runs, in which order,
//! and running them), the plan the batch runs kept in `OUT/plan/` (`plan`), where the
//! study stands (`status`), and the study as Slurm jobs (`slurm`).

pub mod batch;
pub mod plan;
pub mod slurm;
pub mod status;

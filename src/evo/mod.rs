//! Evolution over the simulation: evaluation of swarms in parallel, and how fast it runs.

pub mod evaluation;
pub mod throughput;

pub use evaluation::{Evaluation, evaluate, evaluate_all, trial_seed};

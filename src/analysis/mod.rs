//! The study's analysis (docs/MODEL.md §11): results read back from run directories, the
//! statistics, the thesis' tables as Markdown and its figures as PNG, the report,
//! corrected (re-evaluated) archive metrics, robustness under perturbations, and the
//! hand-designed baselines as yardsticks.

pub mod baselines;
pub mod corrected;
pub mod plots;
pub mod report;
pub mod results;
pub mod robustness;
pub mod stats;
pub mod tables;

pub use report::write_report;

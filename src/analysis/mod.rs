//! The study's analysis (docs/MODEL.md §11), in three parts that rest one on another. At
//! the bottom, `runs` (the run directories under a results directory, and a finished run
//! read for measuring) and `stats` (the statistics, pure). Above them, `measure`: what
//! re-evaluates finished runs (corrected metrics, robustness and recovery, the baselines)
//! into each run's own files. At the top, `report`: what reads those files and presents
//! them, as the thesis' tables, figures and REPORT.md.

pub mod measure;
pub mod report;
pub mod runs;
pub mod stats;

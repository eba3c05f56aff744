//! The study's analysis (docs/MODEL.md §11). At the bottom, `runs`: the run directories
//! under a results directory, and a finished run read for measuring. Above it, the
//! measurements: `corrected` (re-evaluated archive metrics), `robustness` (under
//! perturbations), `results` (every run's metrics, archive and corrected metrics, as the
//! report compares them); `baselines`, the hand-designed baselines as yardsticks; `measured`,
//! which of a study's runs are measured as its plan asks. Then the
//! report: `stats`, the thesis' `tables` as Markdown, its figures (`plots`) as PNG, the
//! champions' and recoveries' trials as animations (`animations`), and `report`, which
//! writes them.

pub mod animations;
pub mod baselines;
pub mod corrected;
pub mod measured;
pub mod plots;
pub mod report;
pub mod results;
pub mod robustness;
pub mod runs;
pub mod stats;
pub mod tables;

pub use report::write_report;

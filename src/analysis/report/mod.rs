//! `sheepdog report`: what presents the measured runs. `results` reads every run's
//! metrics, archive and corrected metrics as the report compares them; `tables` (the
//! thesis' tables as Markdown; `beyond_thesis` the tables beyond them) and `plots` (its figures as PNG) draw them; `robustness`,
//! `realised`, `training` and `corrected` are the report's sections on what
//! `analysis::measure` measured; `animations` the champions' and recoveries' trials; and
//! `document` writes REPORT.md from all of them.

pub mod animations;
pub mod beyond_thesis;
pub mod corrected;
pub mod document;
pub mod plots;
pub mod realised;
pub mod results;
pub mod robustness;
pub mod tables;
pub mod training;

pub use document::{write_report, write_report_with};

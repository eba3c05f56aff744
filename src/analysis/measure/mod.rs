//! What measures finished runs, each into the run's own files: `corrected` (the archive's
//! metrics re-evaluated on fresh trials), `robustness` (the champion under perturbations,
//! what a search of the run recovers, and the baselines beside them), and `measured`
//! (which runs of a study are measured as its plan asks). Nothing here presents: the
//! report reads what these write.

pub mod corrected;
pub mod measured;
pub mod robustness;

//! Recovery from what a run produced (docs/MODEL.md §15): under a perturbation and with a
//! budget of trials, a search chooses a replacement among the run's candidates (its
//! archive's elites, or its final population).
//!
//! - `space`: what a search knows of the candidates before it evaluates any;
//! - `gp`: the Gaussian process of the ITE searches;
//! - `ite`: Intelligent Trial and Error, in the archive's own space (`ite`, the default)
//!   or over the descriptors with the recorded fitness as its prior (`descriptor-ite`);
//! - `racing`: successive halving over the candidates first in the search's order.

pub mod gp;
pub mod ite;
pub mod racing;
pub mod space;

pub use crate::experiment::recovery_search::SearchKind;

/// A search's settings: which, and its budget of evaluations (each of the run's trials
/// per evaluation; racing spends as many trials).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchSettings {
    pub kind: SearchKind,
    pub budget: u32,
}

impl SearchSettings {
    /// The default search with `budget` evaluations.
    pub fn with_budget(budget: u32) -> Self {
        SearchSettings {
            kind: SearchKind::default(),
            budget,
        }
    }
}

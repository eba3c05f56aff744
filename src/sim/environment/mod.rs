//! Environments (docs/MODEL.md §19): a grid of dimensions, each one kind of change of §14
//! at a few levels, level 0 the unperturbed scene. An environment is one level of every
//! dimension; its changes are its levels' changes in dimension order, a perturbation like
//! any other. A trial of randomised training draws its environment from its own seed, an
//! evaluation of QED from its first; `TrialScenes` runs a run's trials in the scenes its
//! training gives them.

mod grid;
mod scenes;

pub use grid::{
    Dimension, EnvironmentGrid, MAX_ENVIRONMENTS, QED_MAX_DIMENSIONS, Training, TrainingKind,
};
pub use scenes::TrialScenes;

#[cfg(test)]
mod tests;

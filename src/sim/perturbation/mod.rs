//! Perturbations (docs/MODEL.md §14): named changes to a scene, each from a given step of a
//! trial, so that an evolved swarm can be scored where it was not evolved: dogs that fail,
//! noisy or shorter sensors, weaker actuators, a different flock, a moved or smaller pen.
//!
//! A perturbation is data. `Perturbation::scene_at` is the scene in effect at a step;
//! `PerturbedScene` is a perturbation made ready for one scene (a simulator per phase);
//! `PerturbationState` is what one trial of it draws: which dogs fail, the sensor noise,
//! the random turns, where extra sheep appear. Each change draws from its own stream,
//! derived from the trial's seed, so no change alters another's draws, nor the placement.

mod change;
mod draws;
mod trial;

#[cfg(test)]
mod tests;

pub use change::{Change, DogEffect, Perturbation, TimedChange, naming_problems};
pub use draws::{PerturbationState, change_seed, clamp_input, struck_dogs};
pub use trial::PerturbedScene;

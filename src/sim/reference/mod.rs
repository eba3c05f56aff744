//! The model written the plain way: a scalar twin of the fast simulation that reads like
//! `docs/MODEL.md`, section by section, and is what the fast code is tested against
//! (`tests/differential/`).
//!
//! Everything here is the obvious computation: f64 and the standard library's maths, every
//! ray tested against every wall and every agent, every pair of agents measured, no lanes,
//! no masks, no tables, no culling, no neighbour lists. It shares nothing with the fast
//! code but the scene (the model's numbers), the random number generator (the model's
//! randomness, §8) and the plain data types of results. To change the model, change it
//! here first, then make the fast code agree.
//!
//! Its files mirror the fast code's, concept by concept: `world` (state, placement,
//! motion), `radar` (§4), `dog` and `network` (§5), `sheep` (§6), `step` (the synchronous
//! step, §1), `descriptors` (§7), `trial` (a whole trial, plain or perturbed),
//! `perturbation` (§14), `environment` (§19: the environment a trial draws), `baseline`
//! (§16), and `geometry` (angles and the pen). This file
//! exports what the tests drive.

mod baseline;
mod descriptors;
mod dog;
mod environment;
mod geometry;
mod network;
mod perturbation;
mod radar;
mod sheep;
mod step;
#[cfg(test)]
mod test_support;
mod trial;
mod world;

pub use baseline::baseline_action;
pub use descriptors::{Sample, sample};
pub use dog::{DogStep, dog_inputs, dog_step};
pub use environment::{
    common_environment_index, common_trial_seed, environment_levels, levels_at_index,
    run_environment_trial,
};
pub use geometry::{pen_edge_distance, wrap};
pub use network::network;
pub use perturbation::{Disturbance, perturbed_scene, perturbed_step};
pub use radar::{Hit, RayHits, Reading, nearest, ray_angles_deg, rays};
pub use sheep::{SheepRule, SheepStep, avoid, sheep_step};
pub use step::{Step, step};
pub use trial::{run_perturbed_trial, run_trial};
pub use world::{Agent, World, bearing, moved, start};

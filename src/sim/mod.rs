//! The herding model of docs/MODEL.md §1–8 and §14, §16 as plain data and pure functions:
//! no engine, no I/O, no threads. The evaluator (`Simulator::run_trial`) and the Bevy app
//! both drive it.
//!
//! The files a researcher edits read as the model, from the bottom up: `scene` (its
//! numbers), `geometry` and `rng` (§8), `radar` (§4), `network` (§5), `world` (state,
//! placement, motion), `simulator` (a scene made ready: radars, bounds, the pen), `action`
//! (what a dog does, and what may alter it), `baseline` (the hand-designed shepherds,
//! §16), `team` (a swarm's controllers), `dog` (§5) and `sheep` (§6), `step` (§1, §7: sense,
//! decide, move, capture), `descriptors` (§7), `trial`, `perturbation` (§14, with its
//! perturbed step and trial) and `environment` (§19: grids of perturbations that
//! randomised training draws a trial's scene from). What makes them fast lives below them in `kernels`, each
//! kernel beside the plain twin its tests hold it to, importing nothing of the model.
//! `reference` is the whole model written the plain way, a file per concept, which the
//! fast code is tested against (`tests/differential/`): to change the model, change it
//! there first.

pub mod action;
pub mod baseline;
pub mod descriptors;
pub mod dog;
pub mod environment;
pub mod geometry;
pub mod kernels;
pub mod network;
pub mod perturbation;
pub mod radar;
pub mod reference;
pub mod rng;
pub mod scene;
pub mod sheep;
pub mod simulator;
pub mod step;
pub mod streams;
pub mod team;
pub mod trial;
pub mod world;

#[cfg(test)]
pub(crate) mod test_support;

pub use descriptors::Descriptors;
pub use network::{GENES, Weights};
pub use scene::Scene;
pub use simulator::Simulator;
pub use team::{Swarm, Team};
pub use trial::TrialOutcome;
pub use world::World;

/// The version of the simulation's results. Any change that makes a trial come out
/// differently, to the last bit, bumps it: `tests/golden_trials.rs` pins a few trials'
/// outcomes and refuses new ones under an old version. Run directories record it, and a
/// run is only resumed by a build of the version that started it (docs/MODEL.md §13).
/// Version 1 is every build before it was recorded; version 3 draws sensor noise as
/// Box–Muller pairs computed with the kernels' own ln, sin and cos (`kernels::gaussian`),
/// which leaves every unperturbed trial as it was; version 4 runs the dogs' networks in
/// f32, with a rational tanh (`network`).
pub const SIMULATION_VERSION: u32 = 4;

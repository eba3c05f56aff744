//! The herding model of docs/MODEL.md §1–8 as plain data and pure functions: no engine, no
//! I/O, no threads. The evaluator (`Simulator::run_trial`) and the Bevy app both drive it.
//!
//! The files a researcher edits read as the model: `scene` (its numbers), `world` (state,
//! placement, motion), `radar` (§4), `dog` and `network` (§5), `sheep` (§6), `baseline`
//! (the hand-designed shepherds, §16), `simulator`
//! (the step and capture, §1, §7), `descriptors` (§7), `rng` (§8). What makes them fast lives
//! apart in `kernels`, each kernel beside the plain twin its tests hold it to. `reference`
//! is the whole model written the plain way, which the fast code is tested against
//! (`tests/differential.rs`): to change the model, change it there first.

pub mod baseline;
pub mod descriptors;
pub mod dog;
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
pub mod trial;
pub mod world;

#[cfg(test)]
mod test_support;

pub use descriptors::Descriptors;
pub use network::{GENES, Weights};
pub use scene::Scene;
pub use simulator::{Simulator, Swarm, Team};
pub use trial::TrialOutcome;
pub use world::World;

/// The version of the simulation's results. Any change that makes a trial come out
/// differently, to the last bit, bumps it: `tests/golden_trials.rs` pins a few trials'
/// outcomes and refuses new ones under an old version. Run directories record it, and a
/// run is only resumed by a build of the version that started it (docs/MODEL.md §13).
/// Version 1 is every build before it was recorded.
pub const SIMULATION_VERSION: u32 = 2;

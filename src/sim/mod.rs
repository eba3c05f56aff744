//! The herding model of docs/MODEL.md §1–8 as plain data and pure functions: no engine, no I/O,
//! no threads. The evaluator (`Simulator::run_trial`) and the Bevy app both drive it.

pub mod branchless;
pub mod descriptors;
pub mod dog;
pub mod geometry;
pub mod lanes;
pub mod neighbours;
pub mod network;
pub mod radar;
pub mod reference;
pub mod rng;
pub mod scene;
pub mod sheep;
pub mod simulator;
mod tanh_table;
pub mod trial;
pub mod world;

#[cfg(test)]
mod test_support;

pub use descriptors::Descriptors;
pub use network::{GENES, Weights};
pub use scene::Scene;
pub use simulator::{Simulator, Team};
pub use trial::TrialOutcome;
pub use world::World;

/// The version of the simulation's results. Any change that makes a trial come out
/// differently, to the last bit, bumps it: `tests/golden_trials.rs` pins a few trials'
/// outcomes and refuses new ones under an old version. Run directories record it, and a
/// run is only resumed by a build of the version that started it (docs/MODEL.md §13).
/// Version 1 is every build before it was recorded.
pub const SIMULATION_VERSION: u32 = 2;

//! The herding model of MODEL.md §1–8 as plain data and pure functions: no engine, no I/O,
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

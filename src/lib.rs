//! `sheepdog`: evolved robot dogs herd boids sheep into a pen. See README.md.
//!
//! Dependencies point one way: `analysis` → `experiment` → `evo` → `sim`.

pub mod analysis;
pub mod evo;
pub mod experiment;
pub mod sim;

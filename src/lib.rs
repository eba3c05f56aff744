//! `sheepdog`: evolved robot dogs herd boids sheep into a pen. See README.md.
//!
//! Dependencies point one way: `experiment` → `evo` → `sim`.

pub mod evo;
pub mod experiment;
pub mod sim;

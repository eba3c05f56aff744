//! `sheepdog`: evolved robot dogs herd boids sheep into a pen. See README.md.
//!
//! Dependencies point one way: `app` (feature `gui`) and `analysis` → `experiment` →
//! `evo` → `sim`. Nothing below `app` knows that Bevy exists.

pub mod analysis;
#[cfg(feature = "gui")]
pub mod app;
pub mod evo;
pub mod experiment;
pub mod sim;

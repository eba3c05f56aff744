//! `sheepdog`: evolved robot dogs herd boids sheep into a pen. See README.md.
//!
//! Dependencies point one way: `commands` (the command line, which `src/main.rs` runs) →
//! `app` (feature `gui`) and `analysis` → `experiment` →
//! `evo` → `animation` (trials drawn on the CPU) → `sim`. Nothing below `app` knows that
//! Bevy exists.

pub mod analysis;
pub mod animation;
#[cfg(feature = "gui")]
pub mod app;
pub mod commands;
pub mod evo;
pub mod experiment;
pub mod sim;

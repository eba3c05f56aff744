//! The fast simulation against the reference model (`sim::reference`, docs/MODEL.md):
//! one step from many hand-picked and random world states, every quantity compared
//! within a tolerance derived from how each code rounds; and whole trials, whose mean outcomes must agree
//! statistically.
//!
//! The reference shares no code with the fast path but the scene, the random number
//! generator and the plain data types of results, so agreement here says that the fast
//! code computes the model, not merely that it agrees with a sibling.
//!
//! - `states`: the scenes and the world states, hand-picked and random, in both codes;
//! - `tolerance`: how far each quantity of the two codes may differ, and why;
//! - `one_step`: one step from every state, every quantity compared;
//! - `exact`: what both codes compute alike to the last bit (placement, ties);
//! - `trials`: whole trials, compared statistically;
//! - `perturbed`: the perturbed step and trials against the reference's own twin;
//! - `randomised`: the environment draw of randomised training and its trials.

#[path = "../common/mod.rs"]
mod common;

mod exact;
mod one_step;
mod perturbed;
mod randomised;
mod states;
mod tolerance;
mod trials;

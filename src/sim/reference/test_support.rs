//! Agents and worlds built by hand for the reference's unit tests.

use super::geometry::wrap;
use super::world::{Agent, World};
use crate::sim::geometry::Vec2;

/// An agent at (x, y) heading `heading_deg` degrees.
pub fn agent(x: f64, y: f64, heading_deg: f64) -> Agent {
    Agent {
        position: Vec2::new(x, y),
        heading: wrap(heading_deg.to_radians()),
    }
}

/// A world of the given dogs and sheep, none captured yet.
pub fn world(dogs: &[Agent], sheep: &[Agent]) -> World {
    World {
        dogs: dogs.to_vec(),
        sheep: sheep.to_vec(),
        sheep_ids: (0..sheep.len() as u32).collect(),
        captured: 0,
    }
}

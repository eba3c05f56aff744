//! The state of a trial between steps (docs/MODEL.md §1), its placement (§3) and how an
//! agent turns and moves, the plain way.

use super::geometry::{pen_centre, signed_angle, unit, wrap};
use crate::sim::Scene;
use crate::sim::geometry::Vec2;
use crate::sim::rng::Rng;
use std::f64::consts::TAU;

/// One agent: where its centre is and where it heads (radians in (−π, π], 0 = +x,
/// positive clockwise on screen).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Agent {
    pub position: Vec2,
    pub heading: f64,
}

impl Agent {
    /// The unit vector of the heading.
    pub fn direction(&self) -> Vec2 {
        unit(self.heading)
    }
}

/// The state of a trial between steps (§1).
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub dogs: Vec<Agent>,
    /// The sheep not yet captured, in the order they were placed.
    pub sheep: Vec<Agent>,
    /// Each remaining sheep's index at the start of the trial.
    pub sheep_ids: Vec<u32>,
    pub captured: u32,
}

/// §3: every agent, dogs first, then sheep, draws x then y uniformly in the placement box
/// until its centre is farther than `min_pen_distance` from the pen centre, then its
/// heading uniformly in [0, 2π).
pub fn start(scene: &Scene, seed: u64) -> World {
    let mut rng = Rng::new(seed);
    let dogs = (0..scene.dogs.count)
        .map(|_| place(scene, &mut rng))
        .collect();
    let sheep = (0..scene.sheep.count)
        .map(|_| place(scene, &mut rng))
        .collect();
    World {
        dogs,
        sheep,
        sheep_ids: (0..scene.sheep.count).collect(),
        captured: 0,
    }
}

/// One agent placed by the rule of §3, from `rng`.
pub(super) fn place(scene: &Scene, rng: &mut Rng) -> Agent {
    let margin = scene.placement.margin;
    let pen = pen_centre(scene);
    loop {
        let x = rng.uniform(margin, scene.arena.width - margin);
        let y = rng.uniform(margin, scene.arena.height - margin);
        let position = Vec2::new(x, y);
        if (position - pen).length() > scene.placement.min_pen_distance {
            let heading = wrap(rng.uniform(0.0, TAU));
            return Agent { position, heading };
        }
    }
}

/// Turned by `turn`, then moved `distance` along the new heading, the disc kept inside
/// the walls.
pub fn moved(scene: &Scene, agent: &Agent, turn: f64, distance: f64) -> Agent {
    let heading = wrap(agent.heading + turn);
    let p = agent.position + unit(heading) * distance;
    let r = scene.body_radius;
    Agent {
        position: Vec2::new(
            p.x.clamp(r, scene.arena.width - r),
            p.y.clamp(r, scene.arena.height - r),
        ),
        heading,
    }
}

/// The positions of the agents, in their order.
pub(super) fn positions(agents: &[Agent]) -> Vec<Vec2> {
    agents.iter().map(|a| a.position).collect()
}

/// The positions of all agents but the `skip`-th.
pub(super) fn positions_but(agents: &[Agent], skip: usize) -> Vec<Vec2> {
    (agents.iter().enumerate())
        .filter(|&(k, _)| k != skip)
        .map(|(_, a)| a.position)
        .collect()
}

/// The angle of `target` seen from `me`, relative to its heading, in (−π, π], positive
/// to the right; 0 for a target at `me`'s centre.
pub fn bearing(me: &Agent, target: Vec2) -> f64 {
    let to = target - me.position;
    if to == Vec2::ZERO {
        return 0.0;
    }
    signed_angle(me.direction(), to)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::reference::test_support::agent;
    use crate::sim::test_support::easy_scene;
    use std::f64::consts::PI;

    #[test]
    fn a_dog_turns_then_moves_and_stays_inside_the_walls() {
        let scene = easy_scene();
        let a = moved(&scene, &agent(100.0, 100.0, 0.0), PI / 2.0, -2.0);
        assert!((a.position - Vec2::new(100.0, 98.0)).length() < 1e-12);
        let a = moved(&scene, &agent(3.0, 300.0, 180.0), 0.0, 2.0);
        assert_eq!(a.position, Vec2::new(2.5, 300.0));
    }
}

//! A sheep's step (docs/MODEL.md §6), the plain way: the first of its rules that applies
//! sets its turn, in priority order dog, pen, wall, sheep, flocking.

use super::geometry::{pen_centre, pen_edge_distance, signed_angle};
use super::radar::{Hit, RayHits, Reading, rays, reading};
use super::world::{Agent, World, bearing, positions, positions_but};
use crate::sim::Scene;
use crate::sim::geometry::Vec2;
use std::f64::consts::PI;

/// Which of the sheep's rules set its turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SheepRule {
    AvoidDog,
    AvoidPen,
    AvoidWall,
    AvoidSheep,
    Flock,
}

/// What a sheep sensed and decided in one step.
#[derive(Clone, Debug, PartialEq)]
pub struct SheepStep {
    pub rays: Vec<RayHits>,
    pub reading: Reading,
    pub rule: SheepRule,
    /// A fraction of the max turn, clockwise when positive.
    pub turn: f64,
}

/// Turning away from an object at distance `d` and angle `a` noticed within `radius`:
/// right (+) when it is on the left or dead ahead, left when it is on the right.
pub fn avoid(d: f64, a: f64, radius: f64) -> f64 {
    let side = if a <= 0.0 { 1.0 } else { -1.0 };
    side * (1.0 - a.abs() / PI) * (1.0 - d / radius)
}

/// Sheep `j`'s step: the first rule that applies, in priority order.
pub fn sheep_step(scene: &Scene, world: &World, j: usize) -> SheepStep {
    let rules = &scene.sheep;
    let me = &world.sheep[j];
    let rays = rays(
        scene,
        &rules.radar,
        me,
        &positions(&world.dogs),
        &positions_but(&world.sheep, j),
    );
    let reading = reading(&rays);
    let within = |hit: Option<Hit>, radius: f64| hit.filter(|h| h.distance <= radius);
    let decided = |rule, turn| SheepStep {
        rays: rays.clone(),
        reading,
        rule,
        turn,
    };
    let dogs = &rules.dog_avoidance;
    if let Some(h) = within(reading.dog, dogs.radius) {
        return decided(
            SheepRule::AvoidDog,
            dogs.strength * avoid(h.distance, h.angle, dogs.radius),
        );
    }
    let pen = &rules.pen_avoidance;
    let edge = pen_edge_distance(scene, me.position);
    if edge <= pen.radius {
        let a = bearing(me, pen_centre(scene));
        return decided(
            SheepRule::AvoidPen,
            pen.strength * avoid(edge, a, pen.radius),
        );
    }
    let walls = &rules.wall_avoidance;
    if let Some(h) = within(reading.wall, walls.radius) {
        return decided(
            SheepRule::AvoidWall,
            walls.strength * avoid(h.distance, h.angle, walls.radius),
        );
    }
    let others = &rules.sheep_avoidance;
    if let Some(h) = within(reading.sheep, others.radius) {
        return decided(
            SheepRule::AvoidSheep,
            others.strength * avoid(h.distance, h.angle, others.radius),
        );
    }
    let mates: Vec<Agent> = (world.sheep.iter().enumerate())
        .filter(|&(k, _)| k != j)
        .map(|(_, s)| *s)
        .collect();
    decided(SheepRule::Flock, flocking(scene, me, &mates))
}

/// Cohesion towards the centroid of the other sheep within the flocking radius (by centre
/// distance) and alignment with their mean heading, as a fraction of the max turn.
fn flocking(scene: &Scene, me: &Agent, mates: &[Agent]) -> f64 {
    let f = &scene.sheep.flocking;
    let near: Vec<&Agent> = mates
        .iter()
        .filter(|m| (m.position - me.position).length() <= f.radius)
        .collect();
    if near.is_empty() {
        return 0.0;
    }
    let n = near.len() as f64;
    let mean = |v: &dyn Fn(&Agent) -> Vec2| {
        let sum = near.iter().fold(Vec2::ZERO, |s, m| s + v(m));
        sum * (1.0 / n)
    };
    let centroid = mean(&|m| m.position);
    let mean_heading = mean(&|m| m.direction());
    let to_centroid = centroid - me.position;
    let towards = if to_centroid.length() > 0.0 {
        to_centroid * (1.0 / to_centroid.length())
    } else {
        Vec2::ZERO
    };
    let h = me.direction();
    let desired = h + towards * f.coherence + (mean_heading - h) * f.alignment;
    let turn = signed_angle(h, desired) / scene.sheep.max_turn_deg.to_radians();
    turn.clamp(-f.max_turn, f.max_turn)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::reference::test_support::{agent, world};
    use crate::sim::test_support::easy_scene;

    #[test]
    fn a_sheep_next_to_a_wall_turns_away() {
        let scene = easy_scene();
        // 10 px below the top wall heading east: the wall is on its −90° ray.
        let w = world(&[agent(500.0, 500.0, 0.0)], &[agent(100.0, 10.0, 0.0)]);
        let s = sheep_step(&scene, &w, 0);
        assert_eq!(s.rule, SheepRule::AvoidWall);
        let hit = s.reading.wall.unwrap();
        assert!((hit.distance - 10.0).abs() < 1e-12 && hit.angle == -PI / 2.0);
        assert!((s.turn - 0.5 * (1.0 - 10.0 / 15.0)).abs() < 1e-12);
        assert!(s.turn > 0.0, "a wall on the left turns it right");
    }
}

//! The sheep's fixed boids controller (docs/MODEL.md §6): the first rule that applies sets the
//! rotation, in priority order dog, pen, wall, sheep, flocking.

use super::geometry::{Vec2, bearing};
use super::simulator::Simulator;
use super::world::{Pose, World};
use std::f64::consts::PI;

/// Turn away from an object at distance `d` and relative angle `a` (radians), noticed
/// within `radius`: right (+) when it is on the left or dead ahead, left when on the right;
/// stronger the closer and the more ahead it is. A fraction of the max turn in [−1, 1].
pub fn avoid(d: f64, a: f64, radius: f64) -> f64 {
    let side = if a <= 0.0 { 1.0 } else { -1.0 };
    side * (1.0 - a.abs() / PI) * (1.0 - d / radius)
}

impl Simulator {
    /// A sheep turns by `turn` (a fraction of its max turn), then walks at its speed.
    pub fn moved_sheep(&self, pose: Pose, turn: f64) -> Pose {
        pose.turned_and_moved(
            turn * self.sheep_max_turn,
            self.scene.sheep.speed,
            &self.bounds,
        )
    }

    /// The rotation sheep `j` chooses this step, as a fraction of its max turn.
    #[inline(always)]
    pub fn sheep_turn(&self, world: &World, j: usize) -> f64 {
        let rules = &self.scene.sheep;
        let flock = &world.sheep;
        let view = flock.viewpoint(j);
        let r = self.scene.body_radius;
        let radar = &self.sheep_radar;
        let near = &world.neighbours;

        let dogs = &rules.dog_avoidance;
        if let Some(hit) = radar
            .nearest_disc(view, &near.dogs_near_sheep[j], r, dogs.radius)
            .hit()
        {
            return dogs.strength * avoid(hit.distance, hit.angle, dogs.radius);
        }
        let pen = &rules.pen_avoidance;
        let to_pen = self.pen_centre - view.origin;
        let edge = (to_pen.length() - self.scene.pen.radius).max(0.0);
        if edge <= pen.radius {
            return pen.strength * avoid(edge, bearing(view.direction, to_pen), pen.radius);
        }
        let walls = &rules.wall_avoidance;
        let (w, h) = (self.scene.arena.width, self.scene.arena.height);
        if let Some(hit) = radar.nearest_wall(view, w, h, walls.radius).hit() {
            return walls.strength * avoid(hit.distance, hit.angle, walls.radius);
        }
        let others = &rules.sheep_avoidance;
        if let Some(hit) = radar
            .nearest_disc(view, &near.sheep_near_sheep[j], r, others.radius)
            .hit()
        {
            return others.strength * avoid(hit.distance, hit.angle, others.radius);
        }
        self.flocking_turn(world, j)
    }

    /// Cohesion towards and alignment with the other sheep within the flocking radius.
    #[inline(always)]
    fn flocking_turn(&self, world: &World, j: usize) -> f64 {
        let f = &self.scene.sheep.flocking;
        let radius2 = f.radius * f.radius;
        let (mut to_centre, mut heading, mut n) = (Vec2::ZERO, Vec2::ZERO, 0usize);
        for mate in &world.neighbours.sheep_near_sheep[j] {
            if mate.distance_squared <= radius2 {
                to_centre += mate.offset;
                heading += world.sheep.direction[mate.index as usize];
                n += 1;
            }
        }
        if n == 0 {
            return 0.0;
        }
        let inv = 1.0 / n as f64;
        // The mean of the offsets is the offset of the neighbours' centroid.
        let to_centre = to_centre * inv;
        let length = to_centre.length();
        let towards = if length > 0.0 {
            to_centre * (1.0 / length)
        } else {
            Vec2::ZERO
        };
        let h = world.sheep.direction[j];
        let desired = h + towards * f.coherence + (heading * inv - h) * f.alignment;
        (bearing(h, desired) / self.sheep_max_turn).clamp(-f.max_turn, f.max_turn)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_support::{easy_scene, world_with};

    fn deg(a: f64) -> f64 {
        a.to_radians()
    }

    #[test]
    fn avoid_turns_away_from_the_side_the_object_is_on() {
        assert!(
            avoid(10.0, deg(-30.0), 50.0) > 0.0,
            "object on the left: turn right"
        );
        assert!(
            avoid(10.0, deg(30.0), 50.0) < 0.0,
            "object on the right: turn left"
        );
        assert_eq!(
            avoid(0.0, 0.0, 50.0),
            1.0,
            "touching, dead ahead: full right turn"
        );
        assert_eq!(
            avoid(50.0, 0.0, 50.0),
            0.0,
            "at the edge of notice: no turn"
        );
        assert!((avoid(25.0, deg(90.0), 50.0) + 0.25).abs() < 1e-12);
    }

    #[test]
    fn a_dog_ahead_and_left_turns_a_sheep_right() {
        let sim = Simulator::new(&easy_scene());
        // Sheep at (100, 500) heading east; dog 30 px ahead, 30° to its left.
        let dog = Vec2::new(100.0, 500.0) + Vec2::from_angle(deg(-30.0)) * 30.0;
        let world = world_with(&sim, &[(dog, 0.0)], &[(Vec2::new(100.0, 500.0), 0.0)]);
        let turn = sim.sheep_turn(&world, 0);
        let expected = avoid(27.5, deg(-30.0), 50.0);
        assert!((turn - expected).abs() < 1e-9, "{turn} vs {expected}");
        assert!(turn > 0.0);
    }

    #[test]
    fn a_sheep_next_to_a_wall_turns_away() {
        let sim = Simulator::new(&easy_scene());
        // Heading north, 10 px below the top wall, the wall dead ahead: full-strength right.
        let world = world_with(
            &sim,
            &[(Vec2::new(500.0, 500.0), 0.0)],
            &[(Vec2::new(100.0, 10.0), deg(-90.0))],
        );
        let turn = sim.sheep_turn(&world, 0);
        assert!((turn - avoid(10.0, 0.0, 15.0)).abs() < 1e-9, "{turn}");
        // Heading east along the wall, the wall on the left (−90° ray): turn right, away.
        let world = world_with(
            &sim,
            &[(Vec2::new(500.0, 500.0), 0.0)],
            &[(Vec2::new(100.0, 10.0), 0.0)],
        );
        let turn = sim.sheep_turn(&world, 0);
        assert!(
            (turn - avoid(10.0, deg(-90.0), 15.0)).abs() < 1e-9,
            "{turn}"
        );
        assert!(turn > 0.0);
    }

    #[test]
    fn the_pen_edge_repels_at_a_quarter_strength() {
        let sim = Simulator::new(&easy_scene());
        // 30 px from the pen edge, heading straight at the centre.
        let world = world_with(
            &sim,
            &[(Vec2::new(550.0, 550.0), 0.0)],
            &[(Vec2::new(170.0, 300.0), 0.0)],
        );
        let turn = sim.sheep_turn(&world, 0);
        assert!(
            (turn - 0.25 * avoid(30.0, 0.0, 50.0)).abs() < 1e-9,
            "{turn}"
        );
    }

    #[test]
    fn a_dog_within_reach_beats_the_pen() {
        let sim = Simulator::new(&easy_scene());
        // Near the pen edge, with a dog 20 px away on the right.
        let sheep = Vec2::new(170.0, 300.0);
        let dog = sheep + Vec2::from_angle(deg(90.0)) * 20.0;
        let world = world_with(&sim, &[(dog, 0.0)], &[(sheep, 0.0)]);
        let turn = sim.sheep_turn(&world, 0);
        assert!((turn - avoid(17.5, deg(90.0), 50.0)).abs() < 1e-9, "{turn}");
    }

    #[test]
    fn the_pen_beats_flocking_and_the_wall_beats_other_sheep() {
        let sim = Simulator::new(&easy_scene());
        let sheep = Vec2::new(170.0, 300.0);
        let mate = Vec2::new(170.0, 330.0);
        let world = world_with(
            &sim,
            &[(Vec2::new(550.0, 550.0), 0.0)],
            &[(sheep, 0.0), (mate, 0.0)],
        );
        assert!((sim.sheep_turn(&world, 0) - 0.25 * avoid(30.0, 0.0, 50.0)).abs() < 1e-9);

        // Another sheep 4 px ahead, but the wall 10 px ahead wins.
        let me = Vec2::new(100.0, 10.0);
        let close = Vec2::new(104.0, 10.0);
        let world = world_with(
            &sim,
            &[(Vec2::new(550.0, 550.0), 0.0)],
            &[(me, deg(-90.0)), (close, 0.0)],
        );
        assert!((sim.sheep_turn(&world, 0) - avoid(10.0, 0.0, 15.0)).abs() < 1e-9);
    }

    #[test]
    fn a_sheep_too_close_to_another_steps_aside() {
        let sim = Simulator::new(&easy_scene());
        // Open ground; a mate 6 px away 15° to the right: its disc edge is 3.5 px away.
        let me = Vec2::new(100.0, 500.0);
        let mate = me + Vec2::from_angle(deg(15.0)) * 6.0;
        let world = world_with(
            &sim,
            &[(Vec2::new(550.0, 100.0), 0.0)],
            &[(me, 0.0), (mate, 0.0)],
        );
        let turn = sim.sheep_turn(&world, 0);
        assert!((turn - avoid(3.5, deg(15.0), 5.0)).abs() < 1e-9, "{turn}");
        assert!(turn < 0.0, "mate on the right: turn left");
    }

    #[test]
    fn flocking_turns_towards_neighbours_on_either_side() {
        let sim = Simulator::new(&easy_scene());
        let me = Vec2::new(100.0, 500.0);
        let far_dog = [(Vec2::new(550.0, 100.0), 0.0)];
        // All heading east; a mate 30 px to the right (below) pulls the sheep right.
        let right = world_with(
            &sim,
            &far_dog,
            &[(me, 0.0), (me + Vec2::new(0.0, 30.0), 0.0)],
        );
        let left = world_with(
            &sim,
            &far_dog,
            &[(me, 0.0), (me + Vec2::new(0.0, -30.0), 0.0)],
        );
        let (tr, tl) = (sim.sheep_turn(&right, 0), sim.sheep_turn(&left, 0));
        // desired = (1, ±0.1): atan(0.1) = 5.71°, which is 0.19 of 30°, clamped to 0.1.
        assert_eq!(tr, 0.1);
        assert_eq!(tl, -0.1);
    }

    #[test]
    fn flocking_aligns_with_neighbours_headings_gently() {
        let sim = Simulator::new(&easy_scene());
        let me = Vec2::new(100.0, 500.0);
        let far_dog = [(Vec2::new(550.0, 100.0), 0.0)];
        // A mate 30 px straight ahead heading south: cohesion adds nothing sideways,
        // alignment pulls towards (0, 1).
        let world = world_with(
            &sim,
            &far_dog,
            &[(me, 0.0), (me + Vec2::new(30.0, 0.0), deg(90.0))],
        );
        let desired = Vec2::new(1.0, 0.0)
            + Vec2::new(0.1, 0.0)
            + (Vec2::new(0.0, 1.0) - Vec2::new(1.0, 0.0)) * 0.05;
        let expected = desired.y.atan2(desired.x) / deg(30.0);
        assert!((sim.sheep_turn(&world, 0) - expected).abs() < 1e-12);
        assert!(expected > 0.0 && expected < 0.1);
    }

    #[test]
    fn a_lone_sheep_in_the_open_walks_straight() {
        let sim = Simulator::new(&easy_scene());
        let world = world_with(
            &sim,
            &[(Vec2::new(550.0, 100.0), 0.0)],
            &[(Vec2::new(100.0, 500.0), 0.3)],
        );
        assert_eq!(sim.sheep_turn(&world, 0), 0.0);
    }
}

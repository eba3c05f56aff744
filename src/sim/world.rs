//! The state of one trial: where every dog and remaining sheep is and where it heads.

use super::geometry::{Vec2, wrap_angle};
use super::kernels::moves::turn_and_move_near;
use super::kernels::neighbours::Neighbours;
use super::radar::Viewpoint;
use super::rng::Rng;
use super::scene::Scene;
use std::f64::consts::{PI, TAU};

/// One agent's place and heading.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    pub position: Vec2,
    /// Radians in (−π, π], 0 = +x, positive clockwise on screen.
    pub heading: f64,
    /// Unit vector of `heading`.
    pub direction: Vec2,
}

impl Pose {
    /// Turned by `turn` radians, then moved `distance` along the new heading (backwards when
    /// negative), the disc kept inside the walls. The one motion rule of the model, for the
    /// evaluator and the workbench alike.
    pub fn turned_and_moved(self, turn: f64, distance: f64, bounds: &Bounds) -> Pose {
        let heading = wrap_angle(self.heading + turn);
        let direction = Vec2::from_angle(heading);
        Pose {
            position: bounds.clamp(self.position + direction * distance),
            heading,
            direction,
        }
    }
}

/// A team of agents, one entry per agent in each column.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Agents {
    pub position: Vec<Vec2>,
    /// Radians in (−π, π], 0 = +x, positive clockwise on screen.
    pub heading: Vec<f64>,
    /// Unit vector of `heading`, kept beside it because every sensor needs it.
    pub direction: Vec<Vec2>,
}

impl Agents {
    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    pub fn viewpoint(&self, i: usize) -> Viewpoint {
        Viewpoint {
            origin: self.position[i],
            heading: self.heading[i],
            direction: self.direction[i],
        }
    }

    pub fn push(&mut self, position: Vec2, heading: f64) {
        let heading = wrap_angle(heading);
        self.position.push(position);
        self.heading.push(heading);
        self.direction.push(Vec2::from_angle(heading));
    }

    pub fn pose(&self, i: usize) -> Pose {
        Pose {
            position: self.position[i],
            heading: self.heading[i],
            direction: self.direction[i],
        }
    }

    pub fn set_pose(&mut self, i: usize, pose: Pose) {
        self.position[i] = pose.position;
        self.heading[i] = pose.heading;
        self.direction[i] = pose.direction;
    }

    /// Appends an agent exactly as given (its direction is not recomputed).
    pub fn push_pose(&mut self, pose: Pose) {
        self.position.push(pose.position);
        self.heading.push(pose.heading);
        self.direction.push(pose.direction);
    }

    /// Turns agent `i` by `turn` radians, then moves it `distance` along its new heading.
    pub fn turn_and_move(&mut self, i: usize, turn: f64, distance: f64, bounds: &Bounds) {
        let pose = self.pose(i).turned_and_moved(turn, distance, bounds);
        self.set_pose(i, pose);
    }

    /// Every agent i turned and moved by `motion(i)` = (turn, distance): exactly
    /// `turn_and_move` of each, four agents at a time (`kernels::moves`).
    #[inline(always)]
    pub fn turn_and_move_all(&mut self, motion: impl Fn(usize) -> (f64, f64), bounds: &Bounds) {
        let n = self.len();
        // Turns of more than a turn and a half (no scene has them) take the one-agent
        // path, whose wrapping handles any angle.
        let near = (0..n).all(|i| {
            let turned = self.heading[i] + motion(i).0;
            turned > -3.0 * PI && turned <= 3.0 * PI
        });
        if !near {
            for i in 0..n {
                let (turn, distance) = motion(i);
                self.turn_and_move(i, turn, distance, bounds);
            }
            return;
        }
        turn_and_move_near(
            &mut self.position[..n],
            &mut self.heading[..n],
            &mut self.direction[..n],
            motion,
            bounds.min,
            bounds.max,
        );
    }
}

/// Where an agent's centre may be: its disc stays inside the walls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec2,
    pub max: Vec2,
}

impl Bounds {
    pub fn clamp(&self, p: Vec2) -> Vec2 {
        Vec2::new(
            p.x.clamp(self.min.x, self.max.x),
            p.y.clamp(self.min.y, self.max.y),
        )
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct World {
    pub dogs: Agents,
    /// The sheep not yet captured; captured sheep no longer exist.
    pub sheep: Agents,
    /// For each remaining sheep, its index at the start of the trial.
    pub sheep_ids: Vec<u32>,
    pub captured: u32,
    /// Steps taken so far.
    pub step: u32,
    /// Who is near whom in the current positions (kept up to date by the `Simulator`).
    pub neighbours: Neighbours,
}

impl World {
    /// The start of a trial (docs/MODEL.md §3), before its neighbours are measured
    /// (`Simulator::new_world` does both): every agent uniform in the placement box, redrawn
    /// until it is far enough from the pen, heading uniform; dogs first, then sheep, each
    /// drawing x, y (repeated until accepted) then its heading.
    pub fn new(scene: &Scene, seed: u64) -> Self {
        let mut rng = Rng::new(seed);
        let mut place = |agents: &mut Agents| {
            let (p, heading) = Self::placed(scene, &mut rng);
            agents.push(p, heading);
        };
        let mut dogs = Agents::default();
        for _ in 0..scene.dogs.count {
            place(&mut dogs);
        }
        let mut sheep = Agents::default();
        for _ in 0..scene.sheep.count {
            place(&mut sheep);
        }
        World {
            dogs,
            sheep,
            sheep_ids: (0..scene.sheep.count).collect(),
            captured: 0,
            step: 0,
            neighbours: Neighbours::default(),
        }
    }

    /// One agent placed by the start rule (docs/MODEL.md §3): x, y uniform in the placement
    /// box, drawn again until farther than `min_pen_distance` from the pen centre, then
    /// the heading uniform in [0, 2π).
    pub fn placed(scene: &Scene, rng: &mut Rng) -> (Vec2, f64) {
        let m = scene.placement.margin;
        let pen = Vec2::new(scene.pen.x, scene.pen.y);
        let min2 = scene.placement.min_pen_distance.powi(2);
        loop {
            let p = Vec2::new(
                rng.uniform(m, scene.arena.width - m),
                rng.uniform(m, scene.arena.height - m),
            );
            if (p - pen).length_squared() > min2 {
                return (p, rng.uniform(0.0, TAU));
            }
        }
    }

    /// Removes the sheep for which `captured` is true, keeping the others in order.
    pub fn remove_sheep(&mut self, mut captured: impl FnMut(Vec2) -> bool) {
        let s = &mut self.sheep;
        let mut kept = 0;
        for i in 0..s.len() {
            if captured(s.position[i]) {
                self.captured += 1;
            } else {
                s.position[kept] = s.position[i];
                s.heading[kept] = s.heading[i];
                s.direction[kept] = s.direction[i];
                self.sheep_ids[kept] = self.sheep_ids[i];
                kept += 1;
            }
        }
        s.position.truncate(kept);
        s.heading.truncate(kept);
        s.direction.truncate(kept);
        self.sheep_ids.truncate(kept);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::rng::Rng;

    #[test]
    fn moving_all_at_once_is_moving_each_alone() {
        let bounds = Bounds {
            min: Vec2::new(2.5, 2.5),
            max: Vec2::new(597.5, 597.5),
        };
        let mut rng = Rng::new(21);
        for (count, max_turn) in [(7, 0.5), (20, PI), (5, 3.0 * PI)] {
            let mut all = Agents::default();
            for _ in 0..count {
                // Some against the walls, so that the clamp acts.
                let p = Vec2::new(rng.uniform(-5.0, 605.0), rng.uniform(-5.0, 605.0));
                all.push(p, rng.uniform(-PI, PI));
            }
            let motions: Vec<(f64, f64)> = (0..count)
                .map(|_| (rng.uniform(-max_turn, max_turn), rng.uniform(-2.0, 2.0)))
                .collect();
            let mut each = all.clone();
            all.turn_and_move_all(|i| motions[i], &bounds);
            for (i, &(turn, distance)) in motions.iter().enumerate() {
                each.turn_and_move(i, turn, distance, &bounds);
            }
            // Debug prints every f64 exactly (and −0 apart from 0): the same bits.
            assert_eq!(
                format!("{all:?}"),
                format!("{each:?}"),
                "{count} agents, turns up to {max_turn}"
            );
        }
    }
}

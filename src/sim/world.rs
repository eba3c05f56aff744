//! The state of one trial: where every dog and remaining sheep is and where it heads.

use super::geometry::{Vec2, wrap_angle};
use super::kernels::neighbours::Neighbours;
use super::radar::Viewpoint;
use super::rng::Rng;
use super::scene::Scene;
use std::f64::consts::TAU;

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

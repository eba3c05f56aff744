//! Strömbom et al.'s shepherd (J. R. Soc. Interface 11: 20140719, 2014), for many dogs
//! (docs/MODEL.md §16). An oracle: it knows where every remaining sheep is, which no
//! evolved dog does. When the flock is compact (every sheep within f(N) = r_a·N^(2/3) of
//! the flock's centre) the dogs drive it from behind towards the pen; when it is
//! dispersed, the sheep farthest from the centre are collected, one dog each, from just
//! behind them. Dogs share the work by a fixed rule: the farthest strays first, each taken
//! by the nearest dog not yet given one; every other dog takes a place on an arc behind the
//! flock, in the order the dogs stand around it. A dog heads for its point at up to its
//! max speed and turn, and stands still while a sheep is closer than the stand-off.

use crate::sim::action::DogAction;
use crate::sim::geometry::{Vec2, bearing};
use crate::sim::kernels::math::sin_cos;
use crate::sim::scene::{FieldProblem, Problems};
use crate::sim::simulator::Simulator;
use crate::sim::world::World;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Strombom {
    /// r_a, the paper's unit of distance, scaled to this arena (px).
    pub agent_distance: f64,
    /// The flock is compact when every sheep is within r_a·N^switch_exponent of its
    /// centre (the paper: 2/3; N the sheep remaining).
    pub switch_exponent: f64,
    /// Driving points lie r_a·N^drive_exponent behind the flock's centre (the paper: 1/2).
    pub drive_exponent: f64,
    /// The collecting point lies collect_behind × r_a beyond a stray, seen from the
    /// flock's centre (the paper: 1).
    pub collect_behind: f64,
    /// A dog does not move while a sheep is closer than stand_off × r_a (the paper: 3).
    pub stand_off: f64,
    /// The driving dogs stand evenly spread over this arc behind the flock (degrees,
    /// centred on the line from the pen's centre through the flock's).
    pub drive_arc_deg: f64,
}

impl Strombom {
    /// Where every dog heads this step (empty when no sheep remain): collecting points for
    /// the dogs given a stray, driving points for the others, each clamped into the arena.
    pub fn targets(&self, sim: &Simulator, world: &World) -> Vec<Vec2> {
        let sheep = &world.sheep.position;
        let dogs = &world.dogs.position;
        let n = sheep.len();
        if n == 0 {
            return Vec::new();
        }
        let r_a = self.agent_distance;
        let centre = sheep.iter().fold(Vec2::ZERO, |s, &p| s + p) * (1.0 / n as f64);
        let spread = r_a * (n as f64).powf(self.switch_exponent);
        // Strays, farthest first (equal distances in the sheep's order).
        let mut strays: Vec<(usize, f64)> = sheep
            .iter()
            .map(|&p| (p - centre).length())
            .enumerate()
            .filter(|&(_, d)| d > spread)
            .collect();
        strays.sort_by(|a, b| b.1.total_cmp(&a.1));
        let mut targets = vec![Vec2::ZERO; dogs.len()];
        let mut free: Vec<usize> = (0..dogs.len()).collect();
        for (j, d) in strays {
            if free.is_empty() {
                break;
            }
            let s = sheep[j];
            // The nearest free dog; of equals, the lowest index (`free` is in index order).
            let (k, _) = free
                .iter()
                .enumerate()
                .fold((0, f64::INFINITY), |best, (k, &i)| {
                    let d2 = (dogs[i] - s).length_squared();
                    if d2 < best.1 { (k, d2) } else { best }
                });
            let dog = free.remove(k);
            targets[dog] = s + (s - centre) * (self.collect_behind * r_a / d);
        }
        let away = centre - sim.pen_centre;
        let behind = if away.length() > 0.0 {
            away * (1.0 / away.length())
        } else {
            Vec2::new(1.0, 0.0)
        };
        let reach = r_a * (n as f64).powf(self.drive_exponent);
        // Driving places in the order the dogs stand around the flock, seen from behind it.
        let mut drivers: Vec<(usize, f64)> = free
            .iter()
            .map(|&i| (i, bearing(behind, dogs[i] - centre)))
            .collect();
        drivers.sort_by(|a, b| a.1.total_cmp(&b.1));
        let m = drivers.len();
        let arc = self.drive_arc_deg.to_radians();
        for (slot, &(dog, _)) in drivers.iter().enumerate() {
            let angle = if m > 1 {
                arc * (slot as f64 / (m - 1) as f64 - 0.5)
            } else {
                0.0
            };
            let (sin, cos) = sin_cos(angle);
            targets[dog] = centre + behind.rotated(cos, sin) * reach;
        }
        targets.iter().map(|&t| sim.bounds.clamp(t)).collect()
    }

    /// What dog `i` does to reach its target: turn towards it by at most the max turn,
    /// and move at the max speed or the distance left, whichever is less; no move while a
    /// sheep is closer than the stand-off; no move and no turn when no sheep remain.
    pub fn action(&self, sim: &Simulator, world: &World, i: usize, targets: &[Vec2]) -> DogAction {
        let Some(&target) = targets.get(i) else {
            return DogAction::default();
        };
        let p = world.dogs.position[i];
        let to = target - p;
        let max_turn = sim.dog_max_turn;
        let turn = bearing(world.dogs.direction[i], to).clamp(-max_turn, max_turn);
        let stand_off = self.stand_off * self.agent_distance;
        let crowded = world
            .sheep
            .position
            .iter()
            .any(|&s| (s - p).length_squared() < stand_off * stand_off);
        let speed = if crowded {
            0.0
        } else {
            sim.scene.dogs.max_speed.min(to.length())
        };
        DogAction { speed, turn }
    }

    pub fn problems(&self) -> Vec<FieldProblem> {
        let mut p = Problems::default();
        p.positive("agent_distance", self.agent_distance);
        p.non_negative("switch_exponent", self.switch_exponent);
        p.non_negative("drive_exponent", self.drive_exponent);
        p.non_negative("collect_behind", self.collect_behind);
        p.non_negative("stand_off", self.stand_off);
        p.within("drive_arc_deg", self.drive_arc_deg, 0.0, 360.0);
        p.list
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::step::StepBuffers;
    use crate::sim::team::{Controllers, Team};
    use crate::sim::test_support::{easy_scene, world_with};
    use std::f64::consts::PI;

    fn strombom() -> Strombom {
        Strombom {
            agent_distance: 5.0,
            switch_exponent: 2.0 / 3.0,
            drive_exponent: 0.5,
            collect_behind: 1.0,
            stand_off: 3.0,
            drive_arc_deg: 90.0,
        }
    }

    fn close(a: Vec2, b: Vec2) -> bool {
        (a - b).length() < 1e-9
    }

    /// Eight sheep in a tight square around (300, 500), 100 px below the pen's centre's
    /// (300, 300) edge, and a ninth as given.
    fn flock_and(ninth: Vec2) -> Vec<(Vec2, f64)> {
        let mut sheep: Vec<(Vec2, f64)> = (0..8)
            .map(|k| {
                let (x, y) = ((k % 4) as f64 * 4.0 - 6.0, (k / 4) as f64 * 4.0 - 2.0);
                (Vec2::new(300.0 + x, 500.0 + y), 0.0)
            })
            .collect();
        sheep.push((ninth, 0.0));
        sheep
    }

    #[test]
    fn a_dispersed_flock_sends_the_nearest_dog_to_collect_the_farthest_sheep() {
        let sim = Simulator::new(&easy_scene());
        // A stray at (420, 500): 120 px from the square's centre, while the nine sheep's
        // compact radius is r_a·9^(2/3) = 21.6 px. Dog 3 is nearest the stray.
        let stray = Vec2::new(420.0, 500.0);
        let sheep = flock_and(stray);
        let mut dogs: Vec<(Vec2, f64)> = (0..20)
            .map(|i| (Vec2::new(30.0 + 10.0 * i as f64, 100.0), 0.0))
            .collect();
        dogs[3].0 = Vec2::new(450.0, 560.0);
        let world = world_with(&sim, &dogs, &sheep);
        let s = strombom();
        let targets = s.targets(&sim, &world);
        // The flock's centre: (300 × 8 + 420) / 9 across, 500 down.
        let centre = Vec2::new((2400.0 + 420.0) / 9.0, 500.0);
        let out = (stray - centre) * (1.0 / (stray - centre).length());
        assert!(close(targets[3], stray + out * 5.0), "{:?}", targets[3]);
        // The others drive: r_a·√9 = 15 px from the centre, on the 90° arc behind it,
        // centred on the line from the pen's centre through the flock's.
        let behind = centre - sim.pen_centre;
        for (i, t) in targets.iter().enumerate().filter(|&(i, _)| i != 3) {
            let off = *t - centre;
            assert!((off.length() - 15.0).abs() < 1e-9, "dog {i}: {t:?}");
            let side = bearing(behind, off);
            assert!(side.abs() <= PI / 4.0 + 1e-12, "dog {i}: {side}");
        }
        // Collecting the stray turns dog 3 towards it, by at most the max turn, and moves
        // it at full speed (no sheep within 3·r_a = 15 px of it).
        let a = s.action(&sim, &world, 3, &targets);
        assert_eq!(a.speed, sim.scene.dogs.max_speed);
        let wanted = bearing(world.dogs.direction[3], targets[3] - world.dogs.position[3]);
        assert_eq!(a.turn, wanted.clamp(-sim.dog_max_turn, sim.dog_max_turn));
        // Alone, as in the paper, a dog collects the stray: set beyond it, it heads for
        // the collecting point, stops 3·r_a short, and the stray, fleeing it, walks back
        // to the flock.
        let mut scene = easy_scene();
        scene.dogs.count = 1;
        let sim = Simulator::new(&scene);
        let mut world = world_with(&sim, &[(Vec2::new(470.0, 500.0), PI)], &sheep);
        let baseline = super::super::Baseline::Strombom(s.clone());
        let controllers = Controllers::new(Team::Baseline(&baseline));
        let mut buffers = StepBuffers::default();
        let gap = |w: &World| {
            let rest = w.sheep.position[..8].iter().fold(Vec2::ZERO, |a, &p| a + p);
            (w.sheep.position[8] - rest * (1.0 / 8.0)).length()
        };
        let before = gap(&world);
        for _ in 0..150 {
            sim.step(&mut world, &controllers, &mut buffers);
        }
        assert!(
            gap(&world) < 0.5 * before,
            "the stray is {:.1} px from the other sheep's centre, from {before:.1}",
            gap(&world)
        );
    }

    #[test]
    fn a_compact_flock_is_driven_from_behind_and_dogs_keep_their_distance() {
        let sim = Simulator::new(&easy_scene());
        // All nine sheep within 21.6 px of their centre, which lies straight below the
        // pen's: the dogs drive. Two dogs, for a two-place arc.
        let sheep = flock_and(Vec2::new(300.0, 502.0));
        let dogs = [
            (Vec2::new(250.0, 580.0), 0.0),
            (Vec2::new(350.0, 580.0), 0.0),
        ];
        let world = world_with(&sim, &dogs, &sheep);
        let s = strombom();
        let targets = s.targets(&sim, &world);
        let centre = sheep.iter().fold(Vec2::ZERO, |a, &(p, _)| a + p) * (1.0 / 9.0);
        let reach = 15.0;
        for (i, t) in targets.iter().enumerate() {
            let off = *t - centre;
            assert!((off.length() - reach).abs() < 1e-9, "dog {i}: {t:?}");
        }
        // Behind the flock is south (+y). Turning clockwise on screen from south points
        // west, so the west dog, at the clockwise side, takes the arc's clockwise end,
        // +45°: the centre + 15·(−sin 45°, cos 45°); the east dog the other end.
        let h = std::f64::consts::FRAC_1_SQRT_2 * reach;
        assert!(
            close(targets[0], centre + Vec2::new(-h, h)),
            "{:?}",
            targets[0]
        );
        assert!(
            close(targets[1], centre + Vec2::new(h, h)),
            "{:?}",
            targets[1]
        );
        // A dog within 3·r_a of a sheep does not move, but still turns to its point.
        let mut near = dogs;
        near[0] = (Vec2::new(300.0, 512.0), 0.0);
        let world = world_with(&sim, &near, &sheep);
        let targets = s.targets(&sim, &world);
        let a = s.action(&sim, &world, 0, &targets);
        assert_eq!(a.speed, 0.0);
        assert!(a.turn.abs() > 0.0);
        // No sheep left: no move, no turn.
        let empty = world_with(&sim, &dogs, &[]);
        assert!(s.targets(&sim, &empty).is_empty());
        assert_eq!(s.action(&sim, &empty, 0, &[]), DogAction::default());
    }
}

//! The herder (docs/MODEL.md §16): a rule on the nine inputs an evolved network gets, and
//! nothing else. Every dog drives forward; when it sees a sheep it steers by the sheep's
//! angle against the pen's, which brings it round behind the sheep and so pushes the sheep
//! towards the pen; when it sees none it turns slowly, searching.

use crate::sim::action::DogAction;
use crate::sim::network::INPUTS;
use crate::sim::scene::{FieldProblem, Problems};
use crate::sim::simulator::Simulator;
use serde::{Deserialize, Serialize};

/// Inputs the rule reads (docs/MODEL.md §5).
const SHEEP_DISTANCE: usize = 5;
const SHEEP_ANGLE: usize = 6;
const PEN_ANGLE: usize = 8;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Herder {
    /// Speed as a fraction of the dogs' max speed, in [−1, 1].
    pub speed: f64,
    /// How sharply a dog that sees a sheep steers: the turn, before clamping to [−1, 1] of
    /// the max turn, is gain × (sheep_weight × sheep angle − pen_weight × pen angle).
    pub gain: f64,
    pub sheep_weight: f64,
    pub pen_weight: f64,
    /// The turn of a dog that sees no sheep, as a fraction of the max turn, in [−1, 1].
    pub search_turn: f64,
}

impl Herder {
    /// What a dog with these inputs does: speed × max speed, and a turn of
    /// clamp(gain × (sheep_weight × x₆ − pen_weight × x₈), −1, 1) × max turn when it sees a
    /// sheep (x₅ > 0), else search_turn × max turn.
    pub fn action(&self, sim: &Simulator, x: &[f64; INPUTS]) -> DogAction {
        let turn = if x[SHEEP_DISTANCE] > 0.0 {
            (self.gain * (self.sheep_weight * x[SHEEP_ANGLE] - self.pen_weight * x[PEN_ANGLE]))
                .clamp(-1.0, 1.0)
        } else {
            self.search_turn
        };
        DogAction {
            speed: self.speed * sim.scene.dogs.max_speed,
            turn: turn * sim.dog_max_turn,
        }
    }

    pub fn problems(&self) -> Vec<FieldProblem> {
        let mut p = Problems::default();
        p.within("speed", self.speed, -1.0, 1.0);
        p.non_negative("gain", self.gain);
        p.finite("sheep_weight", self.sheep_weight);
        p.finite("pen_weight", self.pen_weight);
        p.within("search_turn", self.search_turn, -1.0, 1.0);
        p.list
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::geometry::Vec2;
    use crate::sim::step::StepBuffers;
    use crate::sim::team::{Controllers, Team};
    use crate::sim::test_support::{easy_scene, world_with};
    use std::f64::consts::PI;

    pub(crate) fn herder() -> Herder {
        Herder {
            speed: 1.0,
            gain: 6.0,
            sheep_weight: 2.0,
            pen_weight: 1.0,
            search_turn: 0.1,
        }
    }

    #[test]
    fn a_dog_behind_a_lone_sheep_drives_it_into_the_pen() {
        // The pen's centre is at (300, 300), its edge at y = 400 below it. A sheep at
        // (300, 500) heading north; a dog 40 px below it, heading north too, straight at
        // the sheep and the pen, at half speed (1 px a step, the sheep's speed). The other
        // dogs are parked in a far corner, where no sheep is.
        let sim = crate::sim::Simulator::new(&easy_scene());
        let mut dogs = vec![(Vec2::new(590.0, 10.0), 0.0); sim.scene.dogs.count as usize];
        dogs[0] = (Vec2::new(300.0, 540.0), -PI / 2.0);
        let mut world = world_with(&sim, &dogs, &[(Vec2::new(300.0, 500.0), -PI / 2.0)]);
        let rule = Herder {
            speed: 0.5,
            ..herder()
        };
        // Sheep and pen dead ahead: straight on.
        let first = sim.dog_inputs(&world, 0);
        assert!(first[SHEEP_DISTANCE] > 0.0 && first[SHEEP_ANGLE] == 0.0);
        assert!(first[PEN_ANGLE].abs() < 1e-15);
        let a = rule.action(&sim, &first);
        assert_eq!(a.speed, 1.0);
        assert!(a.turn.abs() < 1e-15, "{}", a.turn);
        let baseline = crate::sim::baseline::Baseline::Herder(rule);
        let controllers = Controllers::new(Team::Baseline(&baseline));
        let mut buffers = StepBuffers::default();
        let mut steps = 0;
        while world.captured == 0 && steps < 400 {
            sim.step(&mut world, &controllers, &mut buffers);
            steps += 1;
        }
        // The sheep sees the dog dead behind within its 50 px, so its dog rule holds (over
        // the pen rule, which would turn it away) and turns it by 0: it walks straight
        // north, 1 px a step, and is captured when its centre reaches y = 400.
        assert_eq!(world.captured, 1, "the sheep was driven into the pen");
        assert!((100..=101).contains(&steps), "captured after {steps} steps");
        let dog = world.dogs.position[0];
        assert!(
            (dog.x - 300.0).abs() < 1e-9 && (dog.y - 440.0).abs() < 1.5,
            "{dog:?}"
        );
    }

    #[test]
    fn it_steers_round_behind_a_sheep_and_searches_when_it_sees_none() {
        let sim = crate::sim::Simulator::new(&easy_scene());
        let h = herder();
        // Sheep dead ahead, the pen a quarter turn to the right (x₈ = 0.5): turn left, by
        // 6 × (0 − 0.5) = −3, clamped to −1: the full max turn anticlockwise.
        let mut x = [1.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.0, 0.5, 0.5];
        assert_eq!(h.action(&sim, &x).turn, -sim.dog_max_turn);
        // Sheep slightly right (x₆ = 0.05), pen ahead: 6 × 0.1 = 0.6 of the max turn.
        x[6] = 0.05;
        x[8] = 0.0;
        assert!((h.action(&sim, &x).turn - 0.6 * sim.dog_max_turn).abs() < 1e-12);
        // No sheep seen: the slow search turn, whatever the angles say.
        x[5] = 0.0;
        assert!((h.action(&sim, &x).turn - 0.1 * sim.dog_max_turn).abs() < 1e-15);
    }

    #[test]
    fn bad_parameters_are_named() {
        let mut h = herder();
        h.speed = 1.5;
        h.gain = f64::NAN;
        let fields: Vec<String> = h.problems().into_iter().map(|p| p.field).collect();
        assert_eq!(fields, ["speed", "gain"]);
    }
}

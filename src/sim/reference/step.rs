//! One synchronous step of the world (docs/MODEL.md §1), the plain way: every agent
//! decides on the world as it is, then all move, then the sheep in the pen are captured.

use super::dog::{DogStep, dog_step};
use super::geometry::pen_centre;
use super::sheep::{SheepStep, sheep_step};
use super::world::{World, moved};
use crate::sim::{Scene, Team};

/// Everything one step decided, and the world after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub dogs: Vec<DogStep>,
    pub sheep: Vec<SheepStep>,
    /// The world after the moves and the captures.
    pub after: World,
    /// The start indices of the sheep captured in this step.
    pub captured: Vec<u32>,
}

/// One synchronous step: every agent senses the world as it is and decides; then every
/// agent turns and moves (a dog at its chosen speed, a sheep at the scene's), its centre
/// kept inside the walls; then the sheep within the pen are captured.
pub fn step(scene: &Scene, world: &World, team: Team) -> Step {
    let dogs: Vec<DogStep> = (0..world.dogs.len())
        .map(|i| dog_step(scene, world, i, team))
        .collect();
    step_from(scene, world, dogs)
}

/// The rest of a step once the dogs have decided: the sheep decide, all move, the sheep
/// within the pen are captured.
pub(super) fn step_from(scene: &Scene, world: &World, dogs: Vec<DogStep>) -> Step {
    let sheep: Vec<SheepStep> = (0..world.sheep.len())
        .map(|j| sheep_step(scene, world, j))
        .collect();
    let sheep_turn = scene.sheep.max_turn_deg.to_radians();
    let mut after = World {
        dogs: world
            .dogs
            .iter()
            .zip(&dogs)
            .map(|(d, s)| moved(scene, d, s.turn, s.speed))
            .collect(),
        sheep: Vec::new(),
        sheep_ids: Vec::new(),
        captured: world.captured,
    };
    let mut captured = Vec::new();
    for ((s, decision), &id) in world.sheep.iter().zip(&sheep).zip(&world.sheep_ids) {
        let s = moved(scene, s, decision.turn * sheep_turn, scene.sheep.speed);
        if (s.position - pen_centre(scene)).length() <= scene.pen.radius {
            captured.push(id);
            after.captured += 1;
        } else {
            after.sheep.push(s);
            after.sheep_ids.push(id);
        }
    }
    Step {
        dogs,
        sheep,
        after,
        captured,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::network::GENES;
    use crate::sim::reference::test_support::{agent, world};
    use crate::sim::test_support::easy_scene;

    #[test]
    fn a_sheep_stepping_into_the_pen_is_captured_and_removed() {
        let scene = easy_scene();
        let w = world(
            &[agent(590.0, 590.0, 0.0)],
            &[agent(199.5, 300.0, 0.0), agent(100.0, 500.0, 0.0)],
        );
        let s = step(&scene, &w, Team::Homogeneous(&[0.0; GENES]));
        assert_eq!(s.captured, vec![0]);
        assert_eq!(s.after.sheep_ids, vec![1]);
        assert_eq!(s.after.captured, 1);
    }
}

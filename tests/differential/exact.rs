//! What both codes compute alike to the last bit: the start of every trial, and the rule
//! that breaks an exact tie between rays.

use crate::common::setup::shipped_scene;
use crate::states::{agent, scenes, state};
use sheepdog::sim::network::GENES;
use sheepdog::sim::reference;
use sheepdog::sim::{Simulator, Team};

#[test]
fn the_reference_places_agents_exactly_as_the_fast_code() {
    // Placement is the same draws in the same order (docs/MODEL.md §3, §8): the start of
    // every trial is the same to the last bit.
    for scene in scenes() {
        let sim = Simulator::new(&scene);
        for seed in 0..50 {
            let (fast, slow) = (sim.new_world(seed), reference::start(&scene, seed));
            for (i, a) in slow.dogs.iter().enumerate() {
                assert_eq!(fast.dogs.pose(i).position, a.position);
                assert_eq!(fast.dogs.pose(i).heading, a.heading);
            }
            for (j, a) in slow.sheep.iter().enumerate() {
                assert_eq!(fast.sheep.pose(j).position, a.position);
                assert_eq!(fast.sheep.pose(j).heading, a.heading);
            }
        }
    }
}

#[test]
fn exact_ties_go_to_the_smaller_angle_then_the_left_in_both() {
    // Heading along an axis, objects mirrored either side: both codes compute the two
    // rays' distances exactly alike, so the tie rule alone decides (docs/MODEL.md §4).
    let sim = Simulator::new(&shipped_scene("easy"));
    let team = Team::Homogeneous(&[0.0; GENES]);
    for d in [20.0, 40.0, 60.0] {
        for (x, y) in [(0.5, -1.0), (0.0, -1.0), (2.0, -1.0), (1.0, -1.0)] {
            let sheep = [
                agent(300.0 + d * x, 250.0 + d * y, 0.0),
                agent(300.0 + d * x, 250.0 - d * y, 0.0),
            ];
            let st = state(
                &sim,
                &[agent(300.0, 250.0, 0.0)],
                &sheep,
                format!("tie at {d}"),
            );
            let fast = sim.dog_reading(&st.fast, 0).sheep.hit();
            let slow = reference::step(&sim.scene, &st.slow, team).dogs[0]
                .reading
                .sheep;
            let (Some(fast), Some(slow)) = (fast, slow) else {
                assert_eq!(fast.is_some(), slow.is_some(), "{d} {x} {y}");
                continue;
            };
            assert_eq!(fast.distance, slow.distance, "{d} {x} {y}");
            assert_eq!(fast.angle, slow.angle, "{d} {x} {y}");
            assert!(fast.angle <= 0.0, "the left ray wins a tie: {fast:?}");
        }
    }
}

#[test]
fn a_dog_aligned_with_a_sheep_reads_it_identically_in_both() {
    let sim = Simulator::new(&shipped_scene("easy"));
    let st = state(
        &sim,
        &[agent(100.0, 300.0, 0.0)],
        &[agent(150.0, 300.0, 0.0)],
        "aligned".into(),
    );
    let fast = sim.dog_reading(&st.fast, 0).sheep.hit().unwrap();
    let slow = reference::dog_step(&sim.scene, &st.slow, 0, Team::Homogeneous(&[0.0; GENES]))
        .reading
        .sheep
        .unwrap();
    assert_eq!((fast.distance, fast.angle), (47.5, 0.0));
    assert_eq!((slow.distance, slow.angle), (47.5, 0.0));
}

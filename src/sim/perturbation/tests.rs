//! The perturbations' behaviour, change by change, through the trial that runs them.

use super::*;
use crate::sim::action::{DogAction, DogAlteration};
use crate::sim::geometry::Vec2;
use crate::sim::network::INPUTS;
use crate::sim::network::{GENES, Network, Weights, random_weights};
use crate::sim::rng::Rng;
use crate::sim::simulator::Simulator;
use crate::sim::step::StepBuffers;
use crate::sim::team::{Controllers, Team};
use crate::sim::test_support::{easy_scene, has_avx2_build, world_with};
use crate::sim::world::World;

fn only(change: Change, from_step: u32) -> Perturbation {
    Perturbation {
        name: "test".into(),
        about: String::new(),
        changes: vec![TimedChange { from_step, change }],
    }
}

fn champion_like() -> Weights {
    random_weights(&mut Rng::new(5))
}

#[test]
fn no_change_and_noise_of_sigma_zero_change_nothing_bit_for_bit() {
    let scene = easy_scene();
    let sim = Simulator::new(&scene);
    let w = champion_like();
    for p in [
        Perturbation::none(),
        only(Change::SensorNoise { sigma: 0.0 }, 0),
        only(Change::DogMaxSpeed { scale: 1.0 }, 300),
    ] {
        let perturbed = PerturbedScene::new(&scene, &p);
        for seed in [1, 2, 3] {
            assert_eq!(
                perturbed.run_trial(Team::Homogeneous(&w), seed),
                sim.run_trial(Team::Homogeneous(&w), seed),
                "{p:?}, seed {seed}"
            );
        }
    }
}

#[test]
fn a_stopped_dog_moves_until_its_step_and_not_after() {
    let scene = easy_scene();
    let p = only(Change::DogsStop { dogs: 3 }, 50);
    let perturbed = PerturbedScene::new(&scene, &p);
    // Every dog drives forward at full speed (bias → speed output).
    let mut w = [0.0; GENES];
    w[0] = 3.0;
    w[90] = 3.0;
    let controllers = Controllers::new(Team::Homogeneous(&w));
    let (mut world, mut state) = perturbed.start(9);
    let struck: Vec<usize> = (0..world.dogs.len())
        .filter(|&i| state.effects_on(50, i) == vec![DogEffect::Stop])
        .collect();
    assert_eq!(struck.len(), 3);
    assert!(state.effects_on(49, struck[0]).is_empty());
    let mut buffers = StepBuffers::default();
    for t in 0..120 {
        let before = world.dogs.position.clone();
        let sim = perturbed.before_step(&mut world, &mut state);
        sim.altered_step(&mut world, &controllers, &mut buffers, &mut state);
        for (i, was) in before.iter().enumerate() {
            let moved = world.dogs.position[i] != *was;
            if struck.contains(&i) && t >= 50 {
                assert!(!moved, "stopped dog {i} moved in step {t}");
            } else if t < 5 {
                assert!(moved, "dog {i} did not move in step {t}");
            }
        }
    }
}

#[test]
fn struck_dogs_are_distinct_fixed_by_the_seed_and_vary_with_it() {
    let pick = |seed| struck_dogs(&mut Rng::new(seed), 20, 5);
    assert_eq!(pick(1), pick(1));
    assert_eq!(pick(1).iter().filter(|&&s| s).count(), 5);
    let mut hits = [0; 20];
    for seed in 0..2000 {
        for (i, s) in pick(seed).into_iter().enumerate() {
            hits[i] += s as u32;
        }
    }
    // Each dog is struck with probability 1/4: 500 of 2000 expected.
    assert!(hits.iter().all(|&h| (420..580).contains(&h)), "{hits:?}");
    assert_eq!(struck_dogs(&mut Rng::new(3), 4, 4), vec![true; 4]);
}

#[test]
fn a_blind_dog_reads_only_its_bias() {
    let scene = easy_scene();
    let p = only(Change::DogsBlind { dogs: 20 }, 0);
    let mut state = PerturbationState::new(&p, 4, &scene);
    let mut x = [0.5; INPUTS];
    state.inputs(0, 7, &mut x);
    assert_eq!(x, [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
}

#[test]
fn noise_is_added_to_inputs_one_to_eight_and_clamped_to_their_ranges() {
    let scene = easy_scene();
    let p = only(Change::SensorNoise { sigma: 10.0 }, 0);
    let mut state = PerturbationState::new(&p, 4, &scene);
    let mut seen_pen_below_zero = false;
    for _ in 0..200 {
        let mut x = [1.0, 0.5, 0.0, 0.5, 0.0, 0.5, 0.0, 0.5, 0.0];
        state.inputs(0, 0, &mut x);
        assert_eq!(x[0], 1.0, "the bias is not a sensor");
        for k in [1, 3, 5] {
            assert!((0.0..=1.0).contains(&x[k]), "input {k}: {}", x[k]);
        }
        for k in [2, 4, 6, 8] {
            assert!((-1.0..=1.0).contains(&x[k]), "input {k}: {}", x[k]);
        }
        assert!(x[7] <= 1.0);
        seen_pen_below_zero |= x[7] < 0.0;
    }
    assert!(seen_pen_below_zero, "the pen distance has no lower clamp");
    // A small σ moves the inputs a little.
    let p = only(Change::SensorNoise { sigma: 0.01 }, 0);
    let mut state = PerturbationState::new(&p, 4, &scene);
    let mut x = [1.0, 0.5, 0.0, 0.5, 0.0, 0.5, 0.0, 0.5, 0.0];
    state.inputs(0, 0, &mut x);
    assert!(x[1] != 0.5 && (x[1] - 0.5).abs() < 0.06, "{}", x[1]);
}

#[test]
fn the_noisy_step_gives_the_same_bits_with_and_without_avx2() {
    // `altered_step` takes the AVX2 build where the processor has it, `altered_step_body`
    // is the baseline build: the normal draws, computed in lanes, must agree.
    if !has_avx2_build() {
        return;
    }
    let scene = easy_scene();
    let perturbed = PerturbedScene::new(&scene, &only(Change::SensorNoise { sigma: 0.3 }, 0));
    let team: Vec<Weights> = (0..scene.dogs.count)
        .map(|k| random_weights(&mut Rng::new(40 + k as u64)))
        .collect();
    let controllers = Controllers::new(Team::Heterogeneous(&team));
    let (mut fast, mut fast_draws) = perturbed.start(3);
    let (mut plain, mut plain_draws) = perturbed.start(3);
    let (mut a, mut b) = (StepBuffers::default(), StepBuffers::default());
    for step in 0..300 {
        let sim = perturbed.before_step(&mut fast, &mut fast_draws);
        sim.altered_step(&mut fast, &controllers, &mut a, &mut fast_draws);
        let sim = perturbed.before_step(&mut plain, &mut plain_draws);
        sim.altered_step_body(&mut plain, &controllers, &mut b, &mut plain_draws);
        // Debug prints every f64 exactly: the same text is the same bits.
        assert_eq!(format!("{fast:?}"), format!("{plain:?}"), "step {step}");
        assert_eq!(fast_draws, plain_draws, "step {step}: the same draws");
    }
}

#[test]
fn every_dogs_inputs_altered_in_lanes_are_each_dogs_altered_in_turn() {
    use crate::sim::kernels::lanes::{F4, LANES};
    use crate::sim::network::InputLanes;
    // Two changes striking some dogs twice, in an order that matters (blind then noise
    // is not noise then blind), and a scene whose dogs do not fill the last group.
    let p = Perturbation {
        name: "all".into(),
        about: String::new(),
        changes: [
            Change::DogsBlind { dogs: 4 },
            Change::SensorNoise { sigma: 0.3 },
            Change::DogsStop { dogs: 3 },
            Change::DogsBlind { dogs: 2 },
        ]
        .into_iter()
        .enumerate()
        .map(|(k, change)| TimedChange {
            // The last change only from step 5.
            from_step: if k == 3 { 5 } else { 0 },
            change,
        })
        .collect(),
    };
    for dogs in [20usize, 10, 7] {
        let mut scene = easy_scene();
        scene.dogs.count = dogs as u32;
        let mut rng = Rng::new(77);
        let mut in_lanes = PerturbationState::new(&p, 21, &scene);
        let mut one_by_one = in_lanes.clone();
        for step in 0..20 {
            let inputs: Vec<[f64; INPUTS]> = (0..dogs)
                .map(|_| std::array::from_fn(|k| [1.0, rng.uniform(-1.2, 1.2)][(k > 0) as usize]))
                .collect();
            let mut groups: Vec<InputLanes> = (0..dogs.div_ceil(LANES))
                .map(|g| {
                    std::array::from_fn(|k| {
                        F4::from_fn(|l| inputs[(g * LANES + l).min(dogs - 1)][k])
                    })
                })
                .collect();
            in_lanes.all_inputs(step, &mut groups, dogs);
            for (dog, &before) in inputs.iter().enumerate() {
                let mut one = before;
                one_by_one.inputs(step, dog, &mut one);
                let lanes: [f64; INPUTS] =
                    std::array::from_fn(|k| groups[dog / LANES][k].0[dog % LANES]);
                // Debug prints every f64 exactly: the same text is the same bits.
                assert_eq!(
                    format!("{lanes:?}"),
                    format!("{one:?}"),
                    "{dogs} dogs, step {step}, dog {dog}"
                );
            }
            // Lanes past the last dog are left as they were.
            for l in dogs % LANES..LANES * (dogs % LANES != 0) as usize {
                let last = groups.last().unwrap();
                assert!(
                    (0..INPUTS).all(|k| last[k].0[l] == inputs[dogs - 1][k]),
                    "{dogs} dogs, lane {l}"
                );
            }
        }
        assert_eq!(
            in_lanes, one_by_one,
            "{dogs} dogs: the same draws were made"
        );
    }
}

#[test]
fn a_dog_moving_at_random_goes_full_speed_and_turns_within_its_limit() {
    let scene = easy_scene();
    let sim = Simulator::new(&scene);
    let p = only(Change::DogsMoveAtRandom { dogs: 20 }, 0);
    let mut state = PerturbationState::new(&p, 4, &scene);
    let mut turns = Vec::new();
    for step in 0..100 {
        let mut a = DogAction {
            speed: -1.0,
            turn: 0.1,
        };
        state.action(step, 3, &sim, &mut a);
        assert_eq!(a.speed, 2.0);
        assert!(a.turn.abs() <= 30f64.to_radians());
        turns.push(a.turn);
    }
    let mean = turns.iter().sum::<f64>() / 100.0;
    assert!(mean.abs() < 0.1, "turns are centred on 0: {mean}");
    assert!(turns.windows(2).all(|t| t[0] != t[1]));
}

#[test]
fn scene_changes_hold_from_their_step_and_compose_in_order() {
    let scene = easy_scene();
    let p = Perturbation {
        name: "t".into(),
        about: String::new(),
        changes: vec![
            TimedChange {
                from_step: 0,
                change: Change::SheepSpeed { scale: 1.5 },
            },
            TimedChange {
                from_step: 100,
                change: Change::SheepSpeed { scale: 2.0 },
            },
            TimedChange {
                from_step: 100,
                change: Change::PenMoved { x: 150.0, y: 450.0 },
            },
        ],
    };
    assert_eq!(p.scene_at(&scene, 99).sheep.speed, 1.5);
    assert_eq!(p.scene_at(&scene, 100).sheep.speed, 3.0);
    assert_eq!(p.scene_at(&scene, 99).pen.x, 300.0);
    assert_eq!(p.scene_at(&scene, 100).pen.x, 150.0);
    let perturbed = PerturbedScene::new(&scene, &p);
    assert_eq!(
        perturbed.simulator_at(99).pen_centre,
        Vec2::new(300.0, 300.0)
    );
    assert_eq!(
        perturbed.simulator_at(100).pen_centre,
        Vec2::new(150.0, 450.0)
    );
    assert!(perturbed.phase_begins(100) && !perturbed.phase_begins(99));
}

#[test]
fn scaled_radar_speed_turn_avoidance_and_pen_act_as_stated() {
    let scene = easy_scene();
    let at = |change| {
        PerturbedScene::new(&scene, &only(change, 0))
            .simulator_at(0)
            .clone()
    };
    // A sheep 60 px ahead: 57.5 px to its disc, within the 100 px radar, not the 50 px.
    let nominal = Simulator::new(&scene);
    let short = at(Change::DogRadarRange { scale: 0.5 });
    let dog_and_sheep = [(Vec2::new(100.0, 300.0), 0.0)];
    let sheep = [(Vec2::new(160.0, 300.0), 0.0)];
    let seen = |sim: &Simulator| {
        let w = world_with(sim, &dog_and_sheep, &sheep);
        sim.dog_reading(&w, 0).sheep.hit().map(|h| h.distance)
    };
    assert_eq!(seen(&nominal), Some(57.5));
    assert_eq!(seen(&short), None);
    // Full speed ahead and a full turn, at half the limits.
    let slow = at(Change::DogMaxSpeed { scale: 0.5 });
    let stiff = at(Change::DogMaxTurn { scale: 0.5 });
    let mut w = [0.0; GENES];
    w[0] = 20.0;
    w[90] = 20.0;
    w[100] = 20.0;
    let net = Network::new(&w);
    let world = world_with(&slow, &dog_and_sheep, &[]);
    let a = slow.dog_action(&world, 0, &net);
    assert!((a.speed - 1.0).abs() < 1e-12 && (a.turn - 30f64.to_radians()).abs() < 1e-12);
    let a = stiff.dog_action(&world, 0, &net);
    assert!((a.speed - 2.0).abs() < 1e-12 && (a.turn - 15f64.to_radians()).abs() < 1e-12);
    // Sheep twice as afraid of dogs, and a pen of half the radius.
    let shy = at(Change::DogAvoidance { scale: 2.0 });
    assert_eq!(shy.scene.sheep.dog_avoidance.strength, 2.0);
    let small = at(Change::PenRadius { scale: 0.5 });
    assert!(nominal.is_captured(Vec2::new(360.0, 300.0)));
    assert!(!small.is_captured(Vec2::new(360.0, 300.0)));
    assert!(small.is_captured(Vec2::new(350.0, 300.0)));
}

#[test]
fn a_sheep_at_the_new_pen_is_captured_when_the_pen_moves_and_not_before() {
    let scene = easy_scene();
    let p = only(Change::PenMoved { x: 120.0, y: 120.0 }, 3);
    let perturbed = PerturbedScene::new(&scene, &p);
    let mut state = PerturbationState::new(&p, 1, &scene);
    let sim0 = perturbed.simulator_at(0);
    let mut world = world_with(
        sim0,
        &[(Vec2::new(590.0, 590.0), 0.0); 20],
        &[(Vec2::new(120.0, 120.0), 0.0)],
    );
    let idle = Controllers::new(Team::Homogeneous(&[0.0; GENES]));
    let mut buffers = StepBuffers::default();
    for t in 0..4 {
        let sim = perturbed.before_step(&mut world, &mut state);
        sim.altered_step(&mut world, &idle, &mut buffers, &mut state);
        assert_eq!(world.captured, (t == 3) as u32, "after step {t}");
    }
}

#[test]
fn extra_sheep_arrive_at_their_step_with_new_ids_and_count_in_the_score() {
    let scene = easy_scene();
    let p = only(Change::ExtraSheep { sheep: 4 }, 10);
    let perturbed = PerturbedScene::new(&scene, &p);
    assert_eq!(perturbed.total_sheep(), 14);
    let (mut world, mut state) = perturbed.start(2);
    assert_eq!(world, perturbed.simulator_at(0).new_world(2));
    let controllers = Controllers::new(Team::Homogeneous(&[0.0; GENES]));
    let mut buffers = StepBuffers::default();
    for t in 0..11 {
        let sim = perturbed.before_step(&mut world, &mut state);
        assert_eq!(
            world.sheep.len() + world.captured as usize,
            10 + 4 * (t >= 10) as usize
        );
        sim.altered_step(&mut world, &controllers, &mut buffers, &mut state);
    }
    assert_eq!(
        &world.sheep_ids[world.sheep_ids.len() - 4..],
        &[10, 11, 12, 13]
    );
    // From the start, extras come after the placed sheep and leave them as they were.
    let p0 = PerturbedScene::new(&scene, &only(Change::ExtraSheep { sheep: 4 }, 0));
    let (mut w0, mut s0) = p0.start(2);
    p0.before_step(&mut w0, &mut s0);
    assert_eq!(w0.sheep.len(), 14);
    assert_eq!(
        w0.sheep.position[..10],
        World::new(&scene, 2).sheep.position[..]
    );
}

#[test]
fn the_one_dog_path_alters_exactly_as_the_four_dog_path() {
    let scene = easy_scene();
    let sim = Simulator::new(&scene);
    let team: Vec<Weights> = (0..20).map(|k| random_weights(&mut Rng::new(k))).collect();
    let controllers = Controllers::new(Team::Heterogeneous(&team));
    for change in [
        Change::SensorNoise { sigma: 0.2 },
        Change::DogsBlind { dogs: 7 },
        Change::DogsMoveAtRandom { dogs: 5 },
        Change::DogsStop { dogs: 2 },
    ] {
        let p = only(change, 0);
        let mut fast_state = PerturbationState::new(&p, 8, &scene);
        let mut plain_state = fast_state.clone();
        let mut world = sim.new_world(8);
        let mut buffers = StepBuffers::default();
        for _ in 0..30 {
            let plain: Vec<DogAction> = (0..20)
                .map(|i| {
                    let reading = sim.dog_reading(&world, i);
                    let net = Network::new(&team[i]);
                    sim.altered_dog_action_from(&world, i, &reading, &net, &mut plain_state)
                })
                .collect();
            let mut fast = Vec::new();
            sim.dog_actions(
                &world,
                &controllers,
                &mut fast,
                &mut Vec::new(),
                &mut fast_state,
            );
            assert_eq!(format!("{fast:?}"), format!("{plain:?}"), "{p:?}");
            sim.step(&mut world, &controllers, &mut buffers);
        }
        assert_eq!(fast_state, plain_state);
    }
}

#[test]
fn impossible_changes_are_named_with_their_fields() {
    let scene = easy_scene();
    let p = Perturbation {
        name: "bad".into(),
        about: String::new(),
        changes: vec![
            TimedChange {
                from_step: 0,
                change: Change::DogsStop { dogs: 21 },
            },
            TimedChange {
                from_step: 800,
                change: Change::SensorNoise { sigma: -1.0 },
            },
            TimedChange {
                from_step: 0,
                change: Change::PenMoved { x: 20.0, y: 300.0 },
            },
            TimedChange {
                from_step: 0,
                change: Change::DogMaxTurn { scale: f64::NAN },
            },
        ],
    };
    let fields: Vec<String> = p.problems(&scene).into_iter().map(|p| p.field).collect();
    assert_eq!(
        fields,
        [
            "changes[0].change.dogs",
            "changes[1].from_step",
            "changes[1].change.sigma",
            "changes[2].change",
            "changes[3].change.scale",
        ]
    );
}

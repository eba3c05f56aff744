//! The workbench's simulation plugin against the evaluator: for a scene, a swarm (of
//! networks, or a hand-designed baseline) and a trial seed, the headless ECS app and `Simulator::step` agree at every step on every
//! position, the captures and the descriptors.
#![cfg(feature = "gui")]

mod common;

use bevy::prelude::*;
use common::setup::weights_from;
use sheepdog::app::headless::perturbed_trial_app;
use sheepdog::app::simulation::{
    Pace, Playback, SimulationPlugin, Trial, insert_trial, read_agents,
};
use sheepdog::experiment::baseline_file::load_baseline;
use sheepdog::sim::descriptors::DescriptorMeans;
use sheepdog::sim::network::Weights;
use sheepdog::sim::perturbation::{Change, Perturbation, PerturbedScene, TimedChange};
use sheepdog::sim::step::StepBuffers;
use sheepdog::sim::team::Controllers;
use sheepdog::sim::{Simulator, Swarm};

fn compare(scene: &str, swarm: Vec<Weights>, seed: u64) {
    compare_perturbed(scene, Swarm::Networks(swarm), seed, &Perturbation::none());
}

fn baseline(name: &str) -> Swarm {
    Swarm::Baseline(load_baseline(None, name).unwrap())
}

fn compare_perturbed(scene: &str, swarm: Swarm, seed: u64, perturbation: &Perturbation) {
    let nominal = common::setup::shipped_scene(scene);
    let sim = Simulator::new(&nominal);
    let mut app = perturbed_trial_app(&sim, &swarm, seed, perturbation);

    let team = swarm.team();
    let controllers = Controllers::new(team);
    let perturbed = PerturbedScene::new(&nominal, perturbation);
    let (mut world, mut state) = perturbed.start(seed);
    let mut buffers = StepBuffers::default();
    let mut means = DescriptorMeans::default();
    let mut captures = 0;
    for step in 1..=sim.scene.steps_per_trial {
        app.update();
        let phase = perturbed.before_step(&mut world, &mut state);
        phase.altered_step(&mut world, &controllers, &mut buffers, &mut state);
        means.add(phase.sample(&world));
        let (ecs_dogs, ecs_sheep) = read_agents(app.world_mut());
        let expected_dogs: Vec<_> = (0..world.dogs.len()).map(|i| world.dogs.pose(i)).collect();
        assert_eq!(
            ecs_dogs, expected_dogs,
            "{scene}: dogs differ at step {step}"
        );
        let expected_sheep: Vec<_> = (0..world.sheep.len())
            .map(|j| (world.sheep_ids[j], world.sheep.pose(j)))
            .collect();
        assert_eq!(
            ecs_sheep, expected_sheep,
            "{scene}: sheep differ at step {step}"
        );
        let trial = app.world().resource::<Trial>();
        assert_eq!(
            trial.captured, world.captured,
            "{scene}: captures differ at step {step}"
        );
        assert_eq!(trial.step, step);
        captures = world.captured;
    }
    let trial = app.world().resource::<Trial>();
    assert_eq!(trial.descriptors(), means.normalised(&sim).clipped());
    assert!(trial.finished());
    // And both agree with the evaluator's own trial.
    let outcome = perturbed.run_trial(team, seed);
    assert_eq!(outcome.captured, captures);
    assert_eq!(outcome.descriptors, means.normalised(&sim));
    assert_eq!(outcome.score, trial.score());
    // A finished trial takes no more steps.
    app.update();
    assert_eq!(
        app.world().resource::<Trial>().step,
        sim.scene.steps_per_trial
    );
}

#[test]
fn a_perturbed_trial_matches_the_evaluator_step_for_step() {
    // Every kind of change at once, some from the start and some during the trial.
    let changes = [
        (0, Change::SensorNoise { sigma: 0.1 }),
        (0, Change::ExtraSheep { sheep: 2 }),
        (40, Change::DogsStop { dogs: 3 }),
        (60, Change::DogsMoveAtRandom { dogs: 2 }),
        (80, Change::DogsBlind { dogs: 2 }),
        (100, Change::ExtraSheep { sheep: 3 }),
        (150, Change::DogRadarRange { scale: 0.6 }),
        (200, Change::PenMoved { x: 250.0, y: 330.0 }),
        (250, Change::SheepSpeed { scale: 1.3 }),
    ];
    let p = Perturbation {
        name: "everything".into(),
        about: String::new(),
        changes: changes
            .into_iter()
            .map(|(from_step, change)| TimedChange { from_step, change })
            .collect(),
    };
    let networks = Swarm::Networks((0..15).map(|k| weights_from(40 + k)).collect());
    compare_perturbed("medium", networks, 13, &p);
    // The baselines under it too: the herder reads the altered inputs; both are stopped,
    // moved at random and slowed like networks.
    compare_perturbed("medium", baseline("herder"), 14, &p);
    compare_perturbed("medium", baseline("strombom"), 15, &p);
}

#[test]
fn the_baselines_match_the_evaluator_step_for_step() {
    for (scene, seed) in [("easy", 21), ("difficult", 22)] {
        for name in ["herder", "strombom"] {
            compare_perturbed(scene, baseline(name), seed, &Perturbation::none());
        }
    }
}

#[test]
fn homogeneous_swarm_matches_the_evaluator_step_for_step() {
    compare("easy", vec![weights_from(1)], 11);
}

#[test]
fn heterogeneous_swarm_matches_the_evaluator_step_for_step() {
    compare("difficult", (0..10).map(weights_from).collect(), 12);
}

#[test]
fn pausing_and_single_steps_advance_exactly_as_asked() {
    let sim = Simulator::new(&common::setup::shipped_scene("medium"));
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(SimulationPlugin);
    app.insert_resource(Playback {
        playing: false,
        ..Playback::per_frame(8)
    });
    insert_trial(
        app.world_mut(),
        Trial::new(
            sim,
            &Swarm::Networks(vec![weights_from(3)]),
            vec![0; 15],
            5,
            "t".into(),
        ),
    );
    app.update();
    assert_eq!(app.world().resource::<Trial>().step, 0, "paused");
    app.world_mut().resource_mut::<Playback>().pending = 1;
    app.update();
    assert_eq!(app.world().resource::<Trial>().step, 1, "one step");
    app.world_mut().resource_mut::<Playback>().playing = true;
    app.update();
    assert_eq!(
        app.world().resource::<Trial>().step,
        9,
        "eight steps per frame"
    );
}

/// At a pace in steps per second, a trial takes as long whatever the frame rate: the
/// fractions of a step that frames owe add up, and no frame takes more than its cap.
#[test]
fn a_pace_in_steps_per_second_does_not_depend_on_the_frame_rate() {
    for fps in [9.0, 60.0, 144.0] {
        let mut playback = Playback::default();
        let steps: u32 = (0..(fps as usize) * 4)
            .map(|_| playback.due(1.0 / fps))
            .sum();
        let want = 4.0 * Playback::DEFAULT_STEPS_PER_SECOND;
        assert!(
            (steps as f64 - want).abs() <= 1.0,
            "{fps} frames per second: {steps} steps in 4 s, not {want}"
        );
    }
    let mut playback = Playback::default();
    assert_eq!(playback.due(60.0), 400, "a frame of a minute is capped");
    playback.change_speed(1e9);
    assert_eq!(playback.pace, Pace::StepsPerSecond(*Playback::SPEEDS.end()));
    playback.change_speed(1e-9);
    assert_eq!(
        playback.pace,
        Pace::StepsPerSecond(*Playback::SPEEDS.start())
    );
}

/// What the record button writes and what compare mode draws beside the arena: the trial
/// shown, recorded by the evaluator's loop, is the ECS trial at every step; the compared
/// trial starts from the same sheep, on the same seed, under the same perturbation.
#[test]
fn the_recorded_and_the_compared_trials_are_the_shown_trial() {
    use sheepdog::app::compare::{CompareWith, Comparison};
    use sheepdog::app::showing::{ShowMode, Showing};
    let scene = common::setup::shipped_scene("easy");
    let sim = Simulator::new(&scene);
    let swarm = Swarm::Networks(vec![weights_from(8)]);
    let stop = Perturbation {
        name: "stop-2".into(),
        about: String::new(),
        changes: vec![TimedChange {
            from_step: 100,
            change: Change::DogsStop { dogs: 2 },
        }],
    };
    let mut app = perturbed_trial_app(&sim, &swarm, 31, &stop);
    let recording = app.world().resource::<Trial>().recording();
    assert_eq!(recording.perturbation.as_deref(), Some("stop-2"));
    let showing = Showing::new(scene.clone(), ShowMode::FollowBest);
    let mut comparison = Comparison::default();
    comparison.with = CompareWith::Baseline(1);
    comparison.update(app.world().resource::<Trial>(), &showing);
    let compared = comparison.recording.clone().expect("a second arena");
    assert_eq!(compared.seed, 31);
    assert_eq!(compared.perturbation.as_deref(), Some("stop-2"));
    let (_, start_sheep) = read_agents(app.world_mut());
    assert_eq!(
        compared.moments[0].sheep, start_sheep,
        "the same sheep start"
    );
    assert_eq!(recording.moments[0].sheep, start_sheep);
    for step in 1..=sim.scene.steps_per_trial {
        app.update();
        let (dogs, sheep) = read_agents(app.world_mut());
        let m = &recording.moments[step as usize];
        assert_eq!((&m.dogs, &m.sheep), (&dogs, &sheep), "step {step}");
        let trial = app.world().resource::<Trial>();
        assert_eq!(m.captured, trial.captured);
        let struck: Vec<bool> = (0..dogs.len())
            .map(|i| !trial.effects_on(i).is_empty())
            .collect();
        let marked: Vec<bool> = m.effects.iter().map(|e| !e.is_empty()).collect();
        assert_eq!(struck, marked, "the same dogs struck at step {step}");
    }
    // Another trial shown (the workbench counts the trials it starts), another compared
    // trial; the same trial shown again is not recorded again.
    let before = comparison.recording.clone();
    comparison.update(app.world().resource::<Trial>(), &showing);
    assert_eq!(comparison.recording, before);
    let mut showing = showing;
    showing.replays += 1;
    let mut other = perturbed_trial_app(&sim, &swarm, 32, &stop);
    comparison.update(other.world_mut().resource::<Trial>(), &showing);
    assert_ne!(comparison.recording, before);
    assert_eq!(comparison.recording.as_ref().unwrap().seed, 32);
}

/// A bar of the robustness panel replays its case: the champion on the measurement's test
/// trials, under the bar's perturbation as measured, beside the recovered choice; their
/// mean scores on those trials are the row's numbers, to the bit.
#[test]
fn a_robustness_bar_replays_the_case_it_measured() {
    use common::setup::{experiment, run_experiment};
    use common::spawn::{assert_ok, output, sheepdog};
    use sheepdog::app::compare::{CompareWith, Comparison};
    use sheepdog::app::robustness::{Bar, Robustness};
    use sheepdog::app::showing::{ShowMode, Showing};
    use sheepdog::evo::Algorithm;
    use sheepdog::experiment::RunOptions;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run-0");
    let e = experiment(Algorithm::MHOM, "easy", 12, 3, 4);
    run_experiment(&dir, &e, None, RunOptions::default());
    assert_ok(&output(
        sheepdog()
            .args(["robustness", "--trials", "4", "--budget", "4"])
            .arg(&dir),
    ));
    let robustness = Robustness::open(&dir);
    let view = robustness.view.as_ref().expect("the measurement reads");
    let rows = view.perturbed_rows();
    let mean = |swarm: &Swarm, p: &Perturbation| {
        let scene = PerturbedScene::new(&e.scene, p);
        let scores: Vec<f64> = view
            .seeds
            .iter()
            .map(|&s| scene.run_trial(swarm.team(), s).score)
            .collect();
        scores.iter().sum::<f64>() / scores.len() as f64
    };
    for (k, row) in rows.iter().enumerate().filter(|(k, _)| k % 5 == 0) {
        let mut showing = Showing::new(e.scene.clone(), ShowMode::FollowBest);
        let mut comparison = Comparison::default();
        view.choose(Bar::Recovered(k), &mut showing, &mut comparison)
            .unwrap();
        let ShowMode::Case(case) = &showing.mode else {
            panic!("a case is shown")
        };
        assert_eq!(case.seeds, view.seeds);
        let p = &showing.perturbations[showing.perturbation.expect("perturbed")];
        assert_eq!(p.name, row.perturbation);
        assert_eq!(mean(&case.swarm, p), row.perturbed, "{}", row.perturbation);
        let CompareWith::Swarm(recovered) = &comparison.with else {
            panic!("the recovered choice beside it")
        };
        assert!(recovered.label.contains(&row.recovered_choice));
        assert_eq!(
            mean(&recovered.swarm, p),
            row.recovered,
            "{}",
            row.perturbation
        );

        view.choose(Bar::Nominal, &mut showing, &mut comparison)
            .unwrap();
        assert_eq!(showing.perturbation, None);
        assert_eq!(comparison.with, CompareWith::Nothing);
        view.choose(Bar::Perturbed(k), &mut showing, &mut comparison)
            .unwrap();
        assert!(showing.perturbation.is_some());
        assert_eq!(comparison.with, CompareWith::Nothing);
    }
}

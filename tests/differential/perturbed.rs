//! Perturbations (docs/MODEL.md §14): the fast code's perturbed step and trials against
//! the reference's own twin of each change.

use crate::common::files::in_crate;
use crate::common::setup::{champion, shipped_scene};
use crate::states::random_state;
use crate::tolerance::network_tolerance;
use crate::trials::compare_paired;
use rayon::prelude::*;
use sheepdog::experiment::perturbation_file::load_perturbations;
use sheepdog::sim::network::{INPUTS, Weights, random_weights};
use sheepdog::sim::perturbation::{Perturbation, PerturbationState, PerturbedScene};
use sheepdog::sim::reference;
use sheepdog::sim::rng::Rng;
use sheepdog::sim::step::StepBuffers;
use sheepdog::sim::team::Controllers;
use sheepdog::sim::{Scene, Team};

fn shipped_perturbations(scenes: &[&Scene]) -> Vec<Perturbation> {
    load_perturbations(Some(&in_crate("scenes/perturbations.ron")), scenes).unwrap()
}

/// One step of both codes under each shipped perturbation, taken at the step where all of
/// its changes hold, from random states, with the same draws: every dog's and sheep's
/// position and heading after the step, and the captures, agree (a dog's to within what
/// its f32 network's rounding explains).
#[test]
fn one_perturbed_step_agrees_with_the_reference_from_many_states() {
    const STATES: usize = 60;
    let team_weights: Vec<Weights> = (0..20)
        .map(|k| random_weights(&mut Rng::new(500 + k)))
        .collect();
    let (mut compared, mut ties) = (0usize, 0usize);
    for name in ["easy", "difficult"] {
        let nominal = shipped_scene(name);
        let team = Team::Heterogeneous(&team_weights[..nominal.dogs.count as usize]);
        let controllers = Controllers::new(team);
        for p in shipped_perturbations(&[&nominal]) {
            let t = p.changes.iter().map(|c| c.from_step).max().unwrap_or(0);
            let perturbed = PerturbedScene::new(&nominal, &p);
            let scene_t = reference::perturbed_scene(&nominal, &p, t);
            let mut rng = Rng::new(t as u64 + 3);
            for k in 0..STATES {
                let seed = 1000 + k as u64;
                let sim = perturbed.simulator_at(t);
                let mut st = random_state(sim, &mut rng, k);
                st.fast.step = t;
                let mut state = PerturbationState::new(&p, seed, &nominal);
                let mut disturbance = reference::Disturbance::new(&nominal, &p, seed);
                // Draws made before step t (random turns, noise) are not made here: both
                // codes draw from step t on, from the start of each stream.
                let sim = perturbed.before_step(&mut st.fast, &mut state);
                disturbance.arrive(&mut st.slow, &scene_t, t);
                let mut buffers = StepBuffers::default();
                sim.altered_step(&mut st.fast, &controllers, &mut buffers, &mut state);
                let step = reference::perturbed_step(&scene_t, &st.slow, team, &mut disturbance, t);
                let after = &step.after;
                let fast = &st.fast;
                assert_eq!(fast.dogs.len(), after.dogs.len());
                let mut differs = 0;
                for (i, d) in after.dogs.iter().enumerate() {
                    // The f32 network's rounding (`network_tolerance`, for inputs off by no
                    // more than 1e-9) in the dog's turn and speed, and 1e-9 of the rest.
                    let w = team.weights(i).expect("a team of networks");
                    let [speed, turn] = network_tolerance(w, &step.dogs[i].inputs, &[1e-9; INPUTS]);
                    let turn = turn * scene_t.dogs.max_turn_deg.to_radians() + 1e-9;
                    let off_by = speed * scene_t.dogs.max_speed + step.dogs[i].speed.abs() * turn;
                    let off = (fast.dogs.position[i] - d.position).length();
                    let turned = (fast.dogs.heading[i] - d.heading).abs();
                    differs += (off > off_by + 1e-9 || turned > turn) as usize;
                }
                if fast.sheep_ids == after.sheep_ids {
                    for (j, s) in after.sheep.iter().enumerate() {
                        let off = (fast.sheep.position[j] - s.position).length();
                        differs += (off > 1e-9) as usize;
                    }
                } else {
                    differs += 1;
                }
                compared += 1;
                if differs > 0 {
                    // A tie within rounding between two rays sends one agent another way:
                    // allowed as in the unperturbed test, counted, and bounded below.
                    ties += 1;
                    assert!(
                        differs <= 2,
                        "{name} / {} / {}: {differs} agents differ after the step",
                        p.name,
                        st.label
                    );
                }
                assert_eq!(
                    fast.captured, after.captured,
                    "{name} / {} / {}",
                    p.name, st.label
                );
            }
        }
    }
    println!(
        "perturbed one-step: {compared} states, {ties} with an agent sent another way by a tie"
    );
    assert!(
        ties * 100 <= compared,
        "{ties} of {compared} states disagree: more than rounding ties explain"
    );
}

/// Whole trials under each shipped perturbation: the mean captured fraction and each
/// descriptor mean of the fast code and the reference, paired by seed, agree within 4
/// standard errors (4 rather than 3: 24 perturbations × 4 quantities are compared).
#[test]
fn whole_perturbed_trials_agree_with_the_reference_statistically() {
    const TRIALS: u64 = 30;
    let scene = shipped_scene("easy");
    let w = champion();
    let team = Team::Homogeneous(&w);
    let mut failures = Vec::new();
    for p in shipped_perturbations(&[&scene]) {
        let perturbed = PerturbedScene::new(&scene, &p);
        let pairs: Vec<_> = (0..TRIALS)
            .into_par_iter()
            .map(|seed| {
                (
                    perturbed.run_trial(team, seed),
                    reference::run_perturbed_trial(&scene, team, seed, &p),
                )
            })
            .collect();
        compare_paired(&format!("{:<16}", p.name), &pairs, 4.0, &mut failures);
    }
    assert!(failures.is_empty(), "disagreements: {failures:#?}");
}

//! A whole trial from its seed, the plain way: unperturbed, and under a perturbation
//! (docs/MODEL.md §7, §14).

use super::descriptors::{SampleMeans, sample};
use super::perturbation::{Disturbance, perturbed_scene, perturbed_step};
use super::world::start;
use crate::sim::perturbation::{Change, Perturbation};
use crate::sim::{Scene, Team, TrialOutcome};

/// A whole trial from its seed: the steps of the scene, each sampled after it; the
/// descriptors are the means of the samples (0 where there were none) over the scene's
/// practical maxima, not yet clipped. The unperturbed trial of §14.
pub fn run_trial(scene: &Scene, team: Team, seed: u64) -> TrialOutcome {
    run_perturbed_trial(scene, team, seed, &Perturbation::none())
}

/// A whole trial under `p`: placed in the scene of step 0, each step taken in the scene
/// of its step after that step's extra sheep arrive, sampled after it. The score counts
/// every sheep, extras included; the descriptors use the scene's practical maxima.
pub fn run_perturbed_trial(
    nominal: &Scene,
    team: Team,
    seed: u64,
    p: &Perturbation,
) -> TrialOutcome {
    let mut world = start(&perturbed_scene(nominal, p, 0), seed);
    let mut d = Disturbance::new(nominal, p, seed);
    let mut means = SampleMeans::default();
    for t in 0..nominal.steps_per_trial {
        let scene = perturbed_scene(nominal, p, t);
        d.arrive(&mut world, &scene, t);
        world = perturbed_step(&scene, &world, team, &mut d, t).after;
        means.add(sample(&scene, &world));
    }
    let extras: u32 = p
        .changes
        .iter()
        .map(|c| match c.change {
            Change::ExtraSheep { sheep } => sheep,
            _ => 0,
        })
        .sum();
    TrialOutcome {
        seed,
        captured: world.captured,
        score: world.captured as f64 / (nominal.sheep.count + extras) as f64,
        descriptors: means.descriptors(nominal),
    }
}

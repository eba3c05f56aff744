//! A whole trial from its seed, the plain way (docs/MODEL.md §7).

use super::perturbation::run_perturbed_trial;
use crate::sim::perturbation::Perturbation;
use crate::sim::{Scene, Team, TrialOutcome};

/// A whole trial from its seed: the steps of the scene, each sampled after it; the
/// descriptors are the means of the samples (0 where there were none) over the scene's
/// practical maxima, not yet clipped. The unperturbed trial of §14.
pub fn run_trial(scene: &Scene, team: Team, seed: u64) -> TrialOutcome {
    run_perturbed_trial(scene, team, seed, &Perturbation::none())
}

//! Whole trials of both codes, paired by seed: their mean outcomes agree statistically.

use crate::common::setup::{champion, herder, shipped_scene};
use rayon::prelude::*;
use sheepdog::experiment::baseline_file::load_baselines;
use sheepdog::sim::network::random_weights;
use sheepdog::sim::reference;
use sheepdog::sim::rng::Rng;
use sheepdog::sim::{Simulator, Team, TrialOutcome};

/// Mean and standard error of the differences of paired samples.
fn paired(diffs: &[f64]) -> (f64, f64) {
    let n = diffs.len() as f64;
    let mean = diffs.iter().sum::<f64>() / n;
    let var = diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// What is compared of a trial's outcome.
type Quantity = fn(&TrialOutcome) -> f64;

/// Whole trials of the fast code and the reference (fast, reference), paired by seed: for
/// the captured fraction and each descriptor, the mean difference must lie within
/// `sigmas` standard errors of 0. Prints each, labelled; adds each that does not to
/// `failures`.
pub fn compare_paired(
    label: &str,
    pairs: &[(TrialOutcome, TrialOutcome)],
    sigmas: f64,
    failures: &mut Vec<String>,
) {
    let quantities: [(&str, Quantity); 4] = [
        ("captured", |t| t.score),
        ("D", |t| t.descriptors.dog_dog),
        ("S", |t| t.descriptors.dog_sheep),
        ("P", |t| t.descriptors.dog_pen),
    ];
    for (what, f) in quantities {
        let diffs: Vec<f64> = pairs.iter().map(|(a, b)| f(a) - f(b)).collect();
        let mean = pairs.iter().map(|(a, _)| f(a)).sum::<f64>() / pairs.len() as f64;
        let (diff, se) = paired(&diffs);
        println!("{label} {what:<8} fast mean {mean:.4}  fast − reference {diff:+.5} ± {se:.5}");
        if diff.abs() > sigmas * se + 1e-12 {
            failures.push(format!("{label} {what}: {diff:+} > {sigmas} × {se}"));
        }
    }
}

#[test]
fn whole_trials_agree_with_the_reference_statistically() {
    const TRIALS: u64 = 200;
    let random = random_weights(&mut Rng::new(77));
    let (herder, champion) = (herder(), champion());
    let baselines = load_baselines(None).unwrap();
    // The baselines' rules are simple next to a network's, so fewer trials suffice.
    let teams = [
        ("random", Team::Homogeneous(&random), TRIALS),
        ("herder", Team::Homogeneous(&herder), TRIALS),
        ("champion", Team::Homogeneous(&champion), TRIALS),
        ("baseline herder", Team::Baseline(&baselines[0]), TRIALS / 2),
        (
            "baseline strombom",
            Team::Baseline(&baselines[1]),
            TRIALS / 2,
        ),
    ];
    let mut failures = Vec::new();
    for name in ["easy", "medium", "difficult"] {
        let scene = shipped_scene(name);
        let sim = Simulator::new(&scene);
        for &(genome, team, trials) in &teams {
            let pairs: Vec<_> = (0..trials)
                .into_par_iter()
                .map(|seed| {
                    (
                        sim.run_trial(team, seed),
                        reference::run_trial(&scene, team, seed),
                    )
                })
                .collect();
            compare_paired(
                &format!("{name:<9} {genome:<17}"),
                &pairs,
                3.0,
                &mut failures,
            );
        }
    }
    assert!(failures.is_empty(), "disagreements: {failures:#?}");
}

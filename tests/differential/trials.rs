//! Whole trials of both codes, paired by seed: their mean outcomes agree statistically.

use crate::common::setup::{champion, herder, shipped_scene};
use rayon::prelude::*;
use sheepdog::experiment::baseline_file::load_baselines;
use sheepdog::sim::network::random_weights;
use sheepdog::sim::reference;
use sheepdog::sim::rng::Rng;
use sheepdog::sim::{Simulator, Team};

/// Mean and standard error of the differences of paired samples.
pub fn paired(diffs: &[f64]) -> (f64, f64) {
    let n = diffs.len() as f64;
    let mean = diffs.iter().sum::<f64>() / n;
    let var = diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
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
            let metric = |f: fn(&sheepdog::sim::TrialOutcome) -> f64| {
                let diffs: Vec<f64> = pairs.iter().map(|(a, b)| f(a) - f(b)).collect();
                let mean_fast = pairs.iter().map(|(a, _)| f(a)).sum::<f64>() / trials as f64;
                (mean_fast, paired(&diffs))
            };
            for (what, (mean, (diff, se))) in [
                ("captured", metric(|t| t.score)),
                ("D", metric(|t| t.descriptors.dog_dog)),
                ("S", metric(|t| t.descriptors.dog_sheep)),
                ("P", metric(|t| t.descriptors.dog_pen)),
            ] {
                println!(
                    "{name:<9} {genome:<17} {what:<8} fast mean {mean:.4}  fast − reference {diff:+.5} ± {se:.5}"
                );
                if diff.abs() > 3.0 * se + 1e-12 {
                    failures.push(format!("{name} {genome} {what}: {diff:+} > 3 × {se}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "disagreements: {failures:#?}");
}

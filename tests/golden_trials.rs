//! Golden pins: a few trials of each scene, unperturbed and under perturbations that draw
//! (noise, random turns, extra sheep) or fault dogs, whose outcomes, to the last bit, are
//! checked in (`tests/data/golden-trials.ron`), so that a change of the simulation's results is
//! always deliberate. Such a change bumps `sim::SIMULATION_VERSION` (run directories record
//! it, and `--resume` refuses another version's run) and re-pins the trials:
//!
//! ```text
//! SHEEPDOG_BLESS=1 cargo test --test golden_trials
//! ```
//!
//! which refuses to write new outcomes under the version that pinned the old ones.

mod common;

use common::files::in_crate;
use common::setup::{champion, herder, shipped_scene};
use serde::{Deserialize, Serialize};
use sheepdog::experiment::perturbation_file::find_perturbation;
use sheepdog::sim::network::{Weights, random_weights};
use sheepdog::sim::perturbation::PerturbedScene;
use sheepdog::sim::rng::Rng;
use sheepdog::sim::{SIMULATION_VERSION, Simulator, Team, TrialOutcome};

const PINS: &str = "tests/data/golden-trials.ron";

#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct Pins {
    simulation_version: u32,
    trials: Vec<Pin>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Pin {
    scene: String,
    team: String,
    /// The shipped perturbation the trial ran under (none: the scene as it is).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    perturbation: Option<String>,
    seed: u64,
    captured: u32,
    dog_dog: f64,
    dog_sheep: f64,
    dog_pen: f64,
}

impl Pin {
    /// Equal to the last bit (RON writes each f64 in the fewest digits that read back as
    /// the same number).
    fn same(&self, other: &Pin) -> bool {
        let bits = |p: &Pin| {
            (
                p.captured,
                p.dog_dog.to_bits(),
                p.dog_sheep.to_bits(),
                p.dog_pen.to_bits(),
            )
        };
        self.is_trial_of(other) && bits(self) == bits(other)
    }

    /// The same trial (scene, team, perturbation and seed), whatever its outcome.
    fn is_trial_of(&self, other: &Pin) -> bool {
        let trial = |p: &Pin| {
            (
                p.scene.clone(),
                p.team.clone(),
                p.perturbation.clone(),
                p.seed,
            )
        };
        trial(self) == trial(other)
    }
}

/// The pinned trials, as this build computes them: per scene, the evolved champion on two
/// seeds, the hand-built herder on one, and a heterogeneous team of random controllers
/// on one; then, on the easy and the difficult scene, the champion under four shipped
/// perturbations.
fn computed() -> Vec<Pin> {
    let (champion, herder) = (champion(), herder());
    let mut pins = Vec::new();
    for name in ["easy", "medium", "difficult"] {
        let scene = shipped_scene(name);
        let sim = Simulator::new(&scene);
        let mut rng = Rng::new(5);
        let mixed: Vec<Weights> = (0..scene.dogs.count)
            .map(|_| random_weights(&mut rng))
            .collect();
        let teams = [
            ("champion", Team::Homogeneous(&champion), 1),
            ("champion", Team::Homogeneous(&champion), 2),
            ("herder", Team::Homogeneous(&herder), 3),
            ("random heterogeneous", Team::Heterogeneous(&mixed), 4),
        ];
        for (team, t, seed) in teams {
            pins.push(pin(name, team, None, seed, sim.run_trial(t, seed)));
        }
    }
    for name in ["easy", "difficult"] {
        let scene = shipped_scene(name);
        for perturbation in ["noise-0.3", "random-2", "stop-5", "more-sheep-5"] {
            let p = find_perturbation(None, perturbation, &scene).expect("a shipped perturbation");
            let outcome =
                PerturbedScene::new(&scene, &p).run_trial(Team::Homogeneous(&champion), 1);
            pins.push(pin(name, "champion", Some(perturbation), 1, outcome));
        }
    }
    pins
}

fn pin(
    scene: &str,
    team: &str,
    perturbation: Option<&str>,
    seed: u64,
    outcome: TrialOutcome,
) -> Pin {
    Pin {
        scene: scene.into(),
        team: team.into(),
        perturbation: perturbation.map(Into::into),
        seed,
        captured: outcome.captured,
        dog_dog: outcome.descriptors.dog_dog,
        dog_sheep: outcome.descriptors.dog_sheep,
        dog_pen: outcome.descriptors.dog_pen,
    }
}

fn pinned() -> Pins {
    let text = std::fs::read_to_string(in_crate(PINS)).expect("the golden pins are checked in");
    ron::from_str(&text).expect("the golden pins parse")
}

#[test]
fn pinned_trials_come_out_to_the_last_bit() {
    let now = computed();
    if std::env::var_os("SHEEPDOG_BLESS").is_some() {
        bless(&now);
        return;
    }
    let pins = pinned();
    assert_eq!(
        pins.simulation_version, SIMULATION_VERSION,
        "{PINS} pins simulation version {}, this build is version {SIMULATION_VERSION}: re-pin them (SHEEPDOG_BLESS=1 cargo test --test golden_trials)",
        pins.simulation_version
    );
    assert_eq!(pins.trials.len(), now.len(), "{PINS} pins other trials");
    let changed: Vec<String> = pins
        .trials
        .iter()
        .zip(&now)
        .filter(|(pin, now)| !pin.same(now))
        .map(|(pin, now)| format!("pinned {pin:?}\n   now {now:?}"))
        .collect();
    assert!(
        changed.is_empty(),
        "the simulation's results changed:\n{}\nIf that is intended, bump sim::SIMULATION_VERSION and re-pin the trials (SHEEPDOG_BLESS=1 cargo test --test golden_trials); otherwise the change broke the model",
        changed.join("\n")
    );
}

/// Writes this build's outcomes as the pins, unless a trial pinned under this version
/// comes out differently (trials may be added to the pins or left out of them).
fn bless(now: &[Pin]) {
    if let Ok(text) = std::fs::read_to_string(in_crate(PINS))
        && let Ok(old) = ron::from_str::<Pins>(&text)
    {
        let same = old
            .trials
            .iter()
            .all(|a| now.iter().all(|b| !a.is_trial_of(b) || a.same(b)));
        assert!(
            same || old.simulation_version != SIMULATION_VERSION,
            "the outcomes changed but the simulation version is still {SIMULATION_VERSION}: bump sim::SIMULATION_VERSION first"
        );
    }
    let pins = Pins {
        simulation_version: SIMULATION_VERSION,
        trials: now.to_vec(),
    };
    let text = ron::ser::to_string_pretty(&pins, ron::ser::PrettyConfig::default()).unwrap();
    let header = "// Golden pins (tests/golden_trials.rs): these trials' outcomes to the last bit.\n// Re-pinned only with a new simulation version.\n";
    std::fs::write(in_crate(PINS), format!("{header}{text}\n")).unwrap();
}

//! Perturbations (docs/MODEL.md §14): named changes to a scene, each from a given step of a
//! trial, so that an evolved swarm can be scored where it was not evolved: dogs that fail,
//! noisy or shorter sensors, weaker actuators, a different flock, a moved or smaller pen.
//!
//! A perturbation is data. `Perturbation::scene_at` is the scene in effect at a step;
//! `PerturbedScene` is a perturbation made ready for one scene (a simulator per phase);
//! `PerturbationState` is what one trial of it draws: which dogs fail, the sensor noise,
//! the random turns, where extra sheep appear. Each change draws from its own stream,
//! derived from the trial's seed, so no change alters another's draws, nor the placement.

use super::dog::{DogAction, DogAlteration};
use super::geometry::Vec2;
use super::network::INPUTS;
use super::rng::{Rng, derive_seed};
use super::scene::{FieldProblem, Scene};
use super::simulator::Simulator;
use super::world::World;
use serde::{Deserialize, Serialize};

/// A named change to a scene, made of timed changes (none: the scene as it is).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Perturbation {
    pub name: String,
    /// What it stands for, in words.
    #[serde(default)]
    pub about: String,
    pub changes: Vec<TimedChange>,
}

/// A change and the step from which it holds: 0 from the start of the trial; s > 0 the
/// environment changes during the trial, before step s (0-based) is taken.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimedChange {
    pub from_step: u32,
    pub change: Change,
}

/// One change (docs/MODEL.md §14 states each exactly).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Change {
    /// `dogs` dogs, drawn per trial, stand still: speed 0, no turn. Others still see them.
    DogsStop { dogs: u32 },
    /// `dogs` dogs, drawn per trial, ignore their networks: full speed ahead, a turn
    /// uniform in [−max turn, max turn] every step.
    DogsMoveAtRandom { dogs: u32 },
    /// `dogs` dogs, drawn per trial, go blind: every network input but the bias reads 0.
    DogsBlind { dogs: u32 },
    /// Every dog's inputs 1–8 get N(0, σ²) noise every step, clamped to their ranges.
    SensorNoise { sigma: f64 },
    /// The dogs' radar range × `scale` (what they can see, and what a distance input
    /// means: the fraction of the range).
    DogRadarRange { scale: f64 },
    /// The dogs' max speed × `scale`.
    DogMaxSpeed { scale: f64 },
    /// The dogs' max turn × `scale`.
    DogMaxTurn { scale: f64 },
    /// The sheep's speed × `scale`.
    SheepSpeed { scale: f64 },
    /// `sheep` more sheep, placed by the start rule when the change begins.
    ExtraSheep { sheep: u32 },
    /// The strength of the sheep's avoidance of dogs × `scale`.
    DogAvoidance { scale: f64 },
    /// The pen's centre moved to (x, y).
    PenMoved { x: f64, y: f64 },
    /// The pen's radius × `scale`.
    PenRadius { scale: f64 },
}

/// What a change does to one dog it strikes, or to every dog.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DogEffect {
    Stop,
    MoveAtRandom,
    Blind,
    Noise { sigma: f64 },
}

impl Change {
    /// The effect on dogs, and how many it strikes (None: every dog).
    pub fn dog_effect(&self) -> Option<(DogEffect, Option<u32>)> {
        match *self {
            Change::DogsStop { dogs } => Some((DogEffect::Stop, Some(dogs))),
            Change::DogsMoveAtRandom { dogs } => Some((DogEffect::MoveAtRandom, Some(dogs))),
            Change::DogsBlind { dogs } => Some((DogEffect::Blind, Some(dogs))),
            Change::SensorNoise { sigma } => Some((DogEffect::Noise { sigma }, None)),
            Change::DogRadarRange { .. }
            | Change::DogMaxSpeed { .. }
            | Change::DogMaxTurn { .. }
            | Change::SheepSpeed { .. }
            | Change::ExtraSheep { .. }
            | Change::DogAvoidance { .. }
            | Change::PenMoved { .. }
            | Change::PenRadius { .. } => None,
        }
    }

    /// Applies a change of the scene's numbers; false for changes that are not one.
    fn apply_to(&self, scene: &mut Scene) -> bool {
        match *self {
            Change::DogRadarRange { scale } => scene.dogs.radar.range *= scale,
            Change::DogMaxSpeed { scale } => scene.dogs.max_speed *= scale,
            Change::DogMaxTurn { scale } => scene.dogs.max_turn_deg *= scale,
            Change::SheepSpeed { scale } => scene.sheep.speed *= scale,
            Change::DogAvoidance { scale } => scene.sheep.dog_avoidance.strength *= scale,
            Change::PenMoved { x, y } => {
                scene.pen.x = x;
                scene.pen.y = y;
            }
            Change::PenRadius { scale } => scene.pen.radius *= scale,
            Change::DogsStop { .. }
            | Change::DogsMoveAtRandom { .. }
            | Change::DogsBlind { .. }
            | Change::SensorNoise { .. }
            | Change::ExtraSheep { .. } => return false,
        }
        true
    }

    /// Whether it changes the scene's numbers (and so begins a phase of its own).
    pub fn is_scene_change(&self) -> bool {
        self.dog_effect().is_none() && !matches!(self, Change::ExtraSheep { .. })
    }
}

/// Tags the perturbation streams among those derived from a trial's seed.
const PERTURBATION_STREAM: u64 = 0x0070_6572_7475_7262; // "perturb"

/// The seed of change `k`'s stream in the trial of seed `trial_seed`.
pub fn change_seed(trial_seed: u64, k: usize) -> u64 {
    derive_seed(trial_seed, &[PERTURBATION_STREAM, k as u64])
}

/// The `count` dogs of `dogs` a change strikes: the first `count` of a partial
/// Fisher–Yates shuffle of 0..dogs, drawn from the change's stream (docs/MODEL.md §14).
pub fn struck_dogs(rng: &mut Rng, dogs: usize, count: usize) -> Vec<bool> {
    let mut order: Vec<usize> = (0..dogs).collect();
    for j in 0..count.min(dogs) {
        let k = j + rng.below((dogs - j) as u64) as usize;
        order.swap(j, k);
    }
    let mut struck = vec![false; dogs];
    for &d in &order[..count.min(dogs)] {
        struck[d] = true;
    }
    struck
}

/// Clamps a noisy input to its range: distances (inputs 1, 3, 5) to [0, 1], angles
/// (2, 4, 6, 8) to [−1, 1], the pen distance (7) to at most 1.
pub fn clamp_input(k: usize, v: f64) -> f64 {
    match k {
        1 | 3 | 5 => v.clamp(0.0, 1.0),
        7 => v.min(1.0),
        _ => v.clamp(-1.0, 1.0),
    }
}

impl Perturbation {
    /// No change at all.
    pub fn none() -> Self {
        Perturbation {
            name: "nominal".into(),
            about: "the scene as it was evolved in".into(),
            changes: Vec::new(),
        }
    }

    /// The scene in effect when step `step` is taken: every scene change from that step
    /// or earlier applied, in the order they are listed.
    pub fn scene_at(&self, nominal: &Scene, step: u32) -> Scene {
        let mut scene = nominal.clone();
        for c in &self.changes {
            if c.from_step <= step {
                c.change.apply_to(&mut scene);
            }
        }
        scene
    }

    /// The sheep of a trial: the scene's and every extra.
    pub fn total_sheep(&self, nominal: &Scene) -> u32 {
        nominal.sheep.count + self.extra_sheep()
    }

    fn extra_sheep(&self) -> u32 {
        self.changes
            .iter()
            .map(|c| match c.change {
                Change::ExtraSheep { sheep } => sheep,
                _ => 0,
            })
            .sum()
    }

    /// Every way in which this perturbation cannot apply to `scene`, with the dotted path
    /// of the field (`changes[2].change.dogs`); empty when it can.
    pub fn problems(&self, scene: &Scene) -> Vec<FieldProblem> {
        let mut list: Vec<FieldProblem> = Vec::new();
        let add = |list: &mut Vec<FieldProblem>, field: String, message: String| {
            list.push(FieldProblem { field, message })
        };
        let dogs = scene.dogs.count;
        let mut changed = scene.clone();
        for (k, c) in self.changes.iter().enumerate() {
            let at = |f: &str| format!("changes[{k}].change.{f}");
            let own_problems_before = list.len();
            if c.from_step >= scene.steps_per_trial {
                add(
                    &mut list,
                    format!("changes[{k}].from_step"),
                    format!(
                        "step {} is past the trial's last step ({}): the change would never happen",
                        c.from_step,
                        scene.steps_per_trial - 1
                    ),
                );
            }
            match c.change {
                Change::DogsStop { dogs: n }
                | Change::DogsMoveAtRandom { dogs: n }
                | Change::DogsBlind { dogs: n } => {
                    if n == 0 || n > dogs {
                        add(
                            &mut list,
                            at("dogs"),
                            format!("{n} dogs: must be from 1 to the scene's {dogs} dogs"),
                        );
                    }
                }
                Change::SensorNoise { sigma } => {
                    if !(sigma.is_finite() && sigma >= 0.0) {
                        add(
                            &mut list,
                            at("sigma"),
                            format!("{sigma} must be a finite σ ≥ 0"),
                        );
                    }
                }
                Change::ExtraSheep { sheep } => {
                    if sheep == 0 {
                        add(&mut list, at("sheep"), "must be at least 1".into());
                    }
                }
                Change::PenMoved { x, y } => {
                    for (f, v) in [("x", x), ("y", y)] {
                        if !v.is_finite() {
                            add(&mut list, at(f), format!("{v} is not a finite number"));
                        }
                    }
                }
                Change::DogRadarRange { scale }
                | Change::DogMaxSpeed { scale }
                | Change::DogMaxTurn { scale }
                | Change::SheepSpeed { scale }
                | Change::DogAvoidance { scale }
                | Change::PenRadius { scale } => {
                    if !(scale.is_finite() && scale > 0.0) {
                        add(
                            &mut list,
                            at("scale"),
                            format!("{scale} must be a finite factor > 0"),
                        );
                    }
                }
            }
            // The scene with this and every earlier change must still be one that can be
            // simulated (a pen that fits, a turn of at most 180°…); each impossibility is
            // named at the change that brings it, and a value already refused is not
            // blamed twice.
            let own_values_ok = list.len() == own_problems_before;
            let before = changed.problems();
            if c.change.apply_to(&mut changed) && own_values_ok {
                for p in changed
                    .problems()
                    .into_iter()
                    .filter(|p| !before.contains(p))
                {
                    add(
                        &mut list,
                        format!("changes[{k}].change"),
                        format!(
                            "with this change the scene's `{}` is impossible: {}",
                            p.field, p.message
                        ),
                    );
                }
            }
        }
        list
    }
}

/// A perturbation made ready for one scene: the simulator of every phase (the steps
/// between two scene changes), built once and used for every trial.
#[derive(Clone, Debug)]
pub struct PerturbedScene {
    pub perturbation: Perturbation,
    /// (first step, simulator), in step order; the first phase starts at step 0.
    phases: Vec<(u32, Simulator)>,
}

impl PerturbedScene {
    /// `perturbation.problems(scene)` must be empty (perturbation files are checked on
    /// loading).
    pub fn new(scene: &Scene, perturbation: &Perturbation) -> Self {
        let mut starts: Vec<u32> = perturbation
            .changes
            .iter()
            .filter(|c| c.change.is_scene_change())
            .map(|c| c.from_step)
            .filter(|&s| s > 0)
            .collect();
        starts.insert(0, 0);
        starts.sort_unstable();
        starts.dedup();
        let phases = starts
            .into_iter()
            .map(|s| (s, Simulator::new(&perturbation.scene_at(scene, s))))
            .collect();
        PerturbedScene {
            perturbation: perturbation.clone(),
            phases,
        }
    }

    /// The unperturbed scene's simulator is the first phase of `Perturbation::none()`.
    pub fn nominal(scene: &Scene) -> Self {
        Self::new(scene, &Perturbation::none())
    }

    /// The simulator of the scene in effect when step `step` is taken.
    pub fn simulator_at(&self, step: u32) -> &Simulator {
        let k = self.phases.partition_point(|(s, _)| *s <= step);
        &self.phases[k - 1].1
    }

    /// Whether a scene change begins at `step` (> 0), so that the world's neighbours must
    /// be measured again with the new scene's reach.
    pub fn phase_begins(&self, step: u32) -> bool {
        step > 0 && self.phases.iter().any(|(s, _)| *s == step)
    }

    /// Every sheep of a trial, extras included: what the score divides by.
    pub fn total_sheep(&self) -> u32 {
        self.perturbation.total_sheep(&self.simulator_at(0).scene)
    }

    /// A trial's start: the world placed in the scene in effect at step 0 (docs/MODEL.md
    /// §3), and the perturbation's draws for this trial. Sheep that are extra from the
    /// start arrive in `before_step`, like any others.
    pub fn start(&self, seed: u64) -> (World, PerturbationState) {
        let sim = self.simulator_at(0);
        let world = sim.new_world(seed);
        let state = PerturbationState::new(&self.perturbation, seed, &sim.scene);
        (world, state)
    }

    /// What happens before the step `world.step` is taken: extra sheep arrive, and a new
    /// scene takes effect (the neighbours are measured again with its reach). Returns the
    /// simulator for the step.
    pub fn before_step(&self, world: &mut World, state: &mut PerturbationState) -> &Simulator {
        let sim = self.simulator_at(world.step);
        let arrived = state.add_arriving_sheep(world, &sim.scene);
        if arrived || self.phase_begins(world.step) {
            sim.update_neighbours(world);
        }
        sim
    }
}

/// One change's draws in one trial.
#[derive(Clone, Debug, PartialEq)]
struct ChangeDraws {
    from_step: u32,
    kind: ChangeDrawKind,
    rng: Rng,
}

#[derive(Clone, Debug, PartialEq)]
enum ChangeDrawKind {
    /// An effect on the dogs marked true (all for noise).
    Dogs {
        effect: DogEffect,
        struck: Vec<bool>,
    },
    /// Sheep to place when the change begins.
    Sheep { count: u32 },
    /// A change of the scene's numbers: nothing to draw.
    Scene,
}

/// What one trial of a perturbation draws, change by change, each from its own stream
/// (`change_seed`): the dogs a fault strikes (first, when the trial starts), then, from
/// the change's step, every draw it needs in dog order.
#[derive(Clone, Debug, PartialEq)]
pub struct PerturbationState {
    changes: Vec<ChangeDraws>,
    next_sheep_id: u32,
}

impl PerturbationState {
    /// The draws of the trial of seed `seed` in `scene` (the nominal one: its dog and
    /// sheep counts are what a perturbation starts from).
    pub fn new(perturbation: &Perturbation, seed: u64, scene: &Scene) -> Self {
        let dogs = scene.dogs.count as usize;
        let changes = perturbation
            .changes
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let mut rng = Rng::new(change_seed(seed, k));
                let kind = match (c.change.dog_effect(), &c.change) {
                    (Some((effect, Some(n))), _) => ChangeDrawKind::Dogs {
                        effect,
                        struck: struck_dogs(&mut rng, dogs, n as usize),
                    },
                    (Some((effect, None)), _) => ChangeDrawKind::Dogs {
                        effect,
                        struck: vec![true; dogs],
                    },
                    (None, Change::ExtraSheep { sheep }) => ChangeDrawKind::Sheep { count: *sheep },
                    (None, _) => ChangeDrawKind::Scene,
                };
                ChangeDraws {
                    from_step: c.from_step,
                    kind,
                    rng,
                }
            })
            .collect();
        PerturbationState {
            changes,
            next_sheep_id: scene.sheep.count,
        }
    }

    /// The changes that strike dog `dog` at step `step`, in the order listed: each
    /// one's effect and its stream.
    fn striking(&mut self, step: u32, dog: usize) -> impl Iterator<Item = (DogEffect, &mut Rng)> {
        self.changes.iter_mut().filter_map(move |c| match &c.kind {
            ChangeDrawKind::Dogs { effect, struck } if c.from_step <= step && struck[dog] => {
                Some((*effect, &mut c.rng))
            }
            _ => None,
        })
    }

    /// The effects striking dog `dog` at step `step`, in the order of the changes.
    pub fn effects_on(&self, step: u32, dog: usize) -> Vec<DogEffect> {
        self.changes
            .iter()
            .filter(|c| c.from_step <= step)
            .filter_map(|c| match &c.kind {
                ChangeDrawKind::Dogs { effect, struck } if struck[dog] => Some(*effect),
                _ => None,
            })
            .collect()
    }

    /// The extra sheep of every change that begins at `step`, each placed by the start
    /// rule in `scene` from its change's stream: (id, position, heading), ids following
    /// on from the sheep there were.
    pub fn arriving_sheep(&mut self, step: u32, scene: &Scene) -> Vec<(u32, Vec2, f64)> {
        let mut arriving = Vec::new();
        for c in &mut self.changes {
            let ChangeDrawKind::Sheep { count } = c.kind else {
                continue;
            };
            if c.from_step != step {
                continue;
            }
            for _ in 0..count {
                let (p, heading) = World::placed(scene, &mut c.rng);
                arriving.push((self.next_sheep_id, p, heading));
                self.next_sheep_id += 1;
            }
        }
        arriving
    }

    /// Adds the sheep arriving at `world.step` after those already there; whether any did.
    fn add_arriving_sheep(&mut self, world: &mut World, scene: &Scene) -> bool {
        let arriving = self.arriving_sheep(world.step, scene);
        for &(id, p, heading) in &arriving {
            world.sheep.push(p, heading);
            world.sheep_ids.push(id);
        }
        !arriving.is_empty()
    }
}

impl DogAlteration for PerturbationState {
    /// Whether any change acts on the dogs' inputs or actions at step `step`.
    #[inline(always)]
    fn active(&self, step: u32) -> bool {
        self.changes
            .iter()
            .any(|c| c.from_step <= step && matches!(c.kind, ChangeDrawKind::Dogs { .. }))
    }

    /// Dog `dog`'s network inputs at step `step`, as its perturbed sensors give them:
    /// blind inputs read 0; noise adds one normal draw per input 1–8, in input order.
    fn inputs(&mut self, step: u32, dog: usize, inputs: &mut [f64; INPUTS]) {
        for (effect, rng) in self.striking(step, dog) {
            match effect {
                DogEffect::Blind => inputs[1..].fill(0.0),
                DogEffect::Noise { sigma } => {
                    for (k, x) in inputs.iter_mut().enumerate().skip(1) {
                        *x = clamp_input(k, *x + sigma * rng.normal());
                    }
                }
                DogEffect::Stop | DogEffect::MoveAtRandom => {}
            }
        }
    }

    /// Dog `dog`'s action at step `step`, as its perturbed actuators carry it out: a
    /// stopped dog stands still; a dog moving at random goes full speed ahead and turns by
    /// one uniform draw in [−1, 1] of its max turn.
    fn action(&mut self, step: u32, dog: usize, sim: &Simulator, action: &mut DogAction) {
        for (effect, rng) in self.striking(step, dog) {
            match effect {
                DogEffect::Stop => {
                    *action = DogAction {
                        speed: 0.0,
                        turn: 0.0,
                    }
                }
                DogEffect::MoveAtRandom => {
                    *action = DogAction {
                        speed: sim.scene.dogs.max_speed,
                        turn: rng.uniform(-1.0, 1.0) * sim.dog_max_turn,
                    }
                }
                DogEffect::Blind | DogEffect::Noise { .. } => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::network::{GENES, Network, Weights, random_weights};
    use crate::sim::simulator::{Controllers, StepBuffers, Team};
    use crate::sim::test_support::{easy_scene, world_with};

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
}

//! What a perturbation is (docs/MODEL.md §14): a named list of changes, each from a step,
//! as a perturbation file gives them; the scene in effect at a step, and the checks that a
//! perturbation can apply to a scene.

use crate::sim::scene::{FieldProblem, Scene};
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

/// Why the `k`th of `names` cannot be its name, as message texts: a name labels something
/// (`labels`: "labels a cell"), so it is letters, digits, `-`, `_` and `.`; and no two of
/// the `things` it names may share one (the first keeps it).
pub fn naming_problems(names: &[&str], k: usize, labels: &str, things: &str) -> Vec<String> {
    let name = names[k];
    let plain = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    let mut found = Vec::new();
    if !plain {
        found.push(format!(
            "`{name}` {labels}: use letters, digits, -, _ and ."
        ));
    }
    if names[..k].contains(&name) {
        found.push(format!("`{name}` names two {things}"));
    }
    found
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

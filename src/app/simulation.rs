//! The simulation as a Bevy plugin: dogs and sheep are entities, and the sensor,
//! controller, motion and capture systems call the functions of `sim` on their components,
//! so what the arena shows is exactly what the evaluator computed. It runs windowed or in
//! a headless app (MinimalPlugins) alike.

use crate::animation::Recording;
use crate::sim::action::DogAction;
use crate::sim::descriptors::DescriptorMeans;
use crate::sim::geometry::Vec2 as SimVec2;
use crate::sim::perturbation::{DogEffect, Perturbation, PerturbationState, PerturbedScene};
use crate::sim::radar::Reading;
use crate::sim::team::Controllers;
use crate::sim::world::{Agents, Pose};
use crate::sim::{Descriptors, Simulator, Swarm, World};
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;
use std::collections::{HashMap, VecDeque};

/// One synchronous step of the model: gather, sense and decide, move, capture, sample.
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct SimStep;

#[derive(Component, Clone, Copy, Debug)]
pub struct Dog {
    pub index: usize,
}

#[derive(Component, Clone, Copy, Debug)]
pub struct Sheep {
    /// Its index at the start of the trial.
    pub id: u32,
}

/// Where an agent is and where it heads, in the model's frame.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Body(pub Pose);

/// A dog's radar this step (shown as rays).
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct RadarView(pub Reading);

#[derive(Component, Clone, Copy, Debug, Default)]
pub struct DogIntent(pub DogAction);

/// A sheep's chosen turn, as a fraction of its max turn.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct SheepIntent(pub f64);

/// The trial being shown: the scene, the swarm, the seed, and how far it has come.
#[derive(Resource)]
pub struct Trial {
    /// The simulator of the scene in effect at this step (a perturbation may change it).
    pub sim: Simulator,
    /// The trial's perturbation (none: the scene as it is), its phases and its draws.
    pub perturbed: PerturbedScene,
    pub disturbance: PerturbationState,
    pub controllers: Controllers,
    /// The swarm the controllers are made from (what a recording of the trial runs).
    pub swarm: Swarm,
    /// For each dog, the controller it runs (its colour in the arena).
    pub controller_of_dog: Vec<usize>,
    pub seed: u64,
    pub step: u32,
    pub captured: u32,
    pub means: DescriptorMeans,
    /// What is being shown, in words.
    pub label: String,
}

impl Trial {
    pub fn new(
        sim: Simulator,
        swarm: &Swarm,
        controller_of_dog: Vec<usize>,
        seed: u64,
        label: String,
    ) -> Self {
        let perturbed = PerturbedScene::nominal(&sim.scene);
        let disturbance = PerturbationState::new(&perturbed.perturbation, seed, &sim.scene);
        Trial {
            controllers: Controllers::new(swarm.team()),
            swarm: swarm.clone(),
            sim,
            perturbed,
            disturbance,
            controller_of_dog,
            seed,
            step: 0,
            captured: 0,
            means: DescriptorMeans::default(),
            label,
        }
    }

    /// The same trial under `perturbation` (which must apply to the scene: perturbation
    /// files are checked on loading).
    pub fn perturbed_by(mut self, perturbation: &Perturbation) -> Self {
        let scene = self.perturbed.simulator_at(0).scene.clone();
        self.perturbed = PerturbedScene::new(&scene, perturbation);
        self.disturbance = PerturbationState::new(perturbation, self.seed, &scene);
        self.sim = self.perturbed.simulator_at(0).clone();
        self
    }

    /// What strikes dog `dog` now (empty for a dog that works as evolved).
    pub fn effects_on(&self, dog: usize) -> Vec<DogEffect> {
        self.disturbance.effects_on(self.step, dog)
    }

    /// Whether the dogs run different controllers (and so are drawn in their colours).
    pub fn controllers_distinct(&self) -> bool {
        crate::animation::colours::controllers_differ(&self.controller_of_dog)
    }

    pub fn finished(&self) -> bool {
        self.step >= self.sim.scene.steps_per_trial
    }

    /// Every sheep of the trial, extras included.
    pub fn total_sheep(&self) -> u32 {
        self.perturbed.total_sheep()
    }

    pub fn score(&self) -> f64 {
        self.captured as f64 / self.total_sheep() as f64
    }

    /// Descriptors of the steps so far (normalised, clipped).
    pub fn descriptors(&self) -> Descriptors {
        self.means.normalised(&self.sim).clipped()
    }

    /// The whole trial recorded by the evaluator's loop, from its start, for an animation
    /// or a comparison: the same scene, perturbation, seed and swarm as shown.
    pub fn recording(&self) -> Recording {
        Recording::record(
            &self.perturbed,
            self.swarm.team(),
            self.seed,
            self.controller_of_dog.clone(),
            self.label.clone(),
        )
    }
}

/// Where each agent has been over the last `Trails::STEPS` steps of the trial shown, every
/// `Trails::STRIDE`-th step: what the arena draws as trails.
#[derive(Resource, Default, Clone, Debug)]
pub struct Trails {
    /// By dog index.
    pub dogs: Vec<VecDeque<SimVec2>>,
    /// By sheep id (index at the start of the trial).
    pub sheep: HashMap<u32, VecDeque<SimVec2>>,
}

impl Trails {
    /// As long as an animation's trails.
    pub const STEPS: u32 = crate::animation::Style::DEFAULT_TRAIL;
    pub const STRIDE: u32 = crate::animation::recording::TRAIL_STRIDE;

    fn remember(&mut self, world: &World) {
        let keep = (Self::STEPS / Self::STRIDE) as usize + 1;
        let push = |q: &mut VecDeque<SimVec2>, p: SimVec2| {
            q.push_back(p);
            if q.len() > keep {
                q.pop_front();
            }
        };
        self.dogs.resize_with(world.dogs.len(), VecDeque::new);
        for (q, &p) in self.dogs.iter_mut().zip(&world.dogs.position) {
            push(q, p);
        }
        self.sheep
            .retain(|id, _| world.sheep_ids.binary_search(id).is_ok());
        for (&id, &p) in world.sheep_ids.iter().zip(&world.sheep.position) {
            push(self.sheep.entry(id).or_default(), p);
        }
    }
}

/// The world assembled from the components, in index order, with its neighbours measured.
#[derive(Resource, Default)]
pub struct Snapshot(pub World);

/// How fast the trial advances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pace {
    /// A fixed number of steps every frame: what tests and replays that must not depend on
    /// the frame rate use.
    StepsPerFrame(u32),
    /// Steps per second of wall time, whatever the frame rate: what the workbench uses, so
    /// a trial takes as long on a slow software renderer as on a fast display (as long as
    /// the machine keeps up).
    StepsPerSecond(f64),
}

/// How the trial advances: its pace, paused or not.
#[derive(Resource, Clone, Debug)]
pub struct Playback {
    pub playing: bool,
    pub pace: Pace,
    /// Steps to take even while paused (the "step" button).
    pub pending: u32,
    /// The fraction of a step the last frames at `StepsPerSecond` owe.
    pub carry: f64,
}

impl Playback {
    /// The workbench's pace: an 800-step trial in 8 s.
    pub const DEFAULT_STEPS_PER_SECOND: f64 = 100.0;
    /// The slowest and fastest pace the workbench offers.
    pub const SPEEDS: std::ops::RangeInclusive<f64> = 5.0..=3200.0;
    /// Steps one frame may take at most, so that a long frame never stalls the window.
    const MAX_STEPS_PER_FRAME: u32 = 400;

    /// A fixed number of steps per frame.
    pub fn per_frame(steps: u32) -> Self {
        Playback {
            pace: Pace::StepsPerFrame(steps),
            ..Playback::default()
        }
    }

    /// The steps due this frame, `dt` seconds after the last, while playing.
    pub fn due(&mut self, dt: f64) -> u32 {
        let due = match self.pace {
            Pace::StepsPerFrame(n) => n,
            Pace::StepsPerSecond(rate) => {
                let owed = self.carry + rate * dt;
                let whole = owed.floor().min(Self::MAX_STEPS_PER_FRAME as f64);
                self.carry = (owed - whole).min(1.0);
                whole as u32
            }
        };
        due.min(Self::MAX_STEPS_PER_FRAME)
    }

    /// Faster (`factor` > 1) or slower, within `SPEEDS`; a per-frame pace changes by whole
    /// steps.
    pub fn change_speed(&mut self, factor: f64) {
        self.pace = match self.pace {
            Pace::StepsPerSecond(r) => {
                Pace::StepsPerSecond((r * factor).clamp(*Self::SPEEDS.start(), *Self::SPEEDS.end()))
            }
            Pace::StepsPerFrame(n) => {
                Pace::StepsPerFrame(((n as f64 * factor).round() as u32).clamp(1, 64))
            }
        };
    }
}

impl Default for Playback {
    fn default() -> Self {
        Playback {
            playing: true,
            pace: Pace::StepsPerSecond(Self::DEFAULT_STEPS_PER_SECOND),
            pending: 0,
            carry: 0.0,
        }
    }
}

pub struct SimulationPlugin;

impl Plugin for SimulationPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<Snapshot>()
            .init_resource::<Trails>()
            .init_resource::<Playback>()
            .init_schedule(SimStep)
            .add_systems(
                SimStep,
                (
                    begin_step,
                    gather,
                    (sense_dogs, decide_sheep),
                    move_agents,
                    capture_sheep,
                    gather,
                    sample,
                    remember_trails,
                )
                    .chain(),
            )
            .add_systems(PostUpdate, advance);
    }
}

/// A dog's entity as a trial starts.
fn dog_entity(index: usize, pose: Pose) -> impl Bundle {
    (
        Dog { index },
        Body(pose),
        RadarView::default(),
        DogIntent::default(),
    )
}

/// A sheep's entity as a trial starts.
fn sheep_entity(id: u32, pose: Pose) -> impl Bundle {
    (Sheep { id }, Body(pose), SheepIntent::default())
}

/// Spawns the trial's start (docs/MODEL.md §3) as entities, replacing any agents there
/// were.
pub fn spawn_trial(
    commands: &mut Commands,
    trial: &Trial,
    existing: impl IntoIterator<Item = Entity>,
) {
    for e in existing {
        commands.entity(e).despawn();
    }
    let start = trial.sim.new_world(trial.seed);
    for i in 0..start.dogs.len() {
        commands.spawn(dog_entity(i, start.dogs.pose(i)));
    }
    for j in 0..start.sheep.len() {
        commands.spawn(sheep_entity(start.sheep_ids[j], start.sheep.pose(j)));
    }
    let mut trails = Trails::default();
    trails.remember(&start);
    commands.insert_resource(trails);
}

/// Runs the steps playback asks for this frame (after Update, so that a trial started
/// there is in place).
fn advance(world: &mut bevy::prelude::World) {
    let Some(trial) = world.get_resource::<Trial>() else {
        return;
    };
    let remaining = trial.sim.scene.steps_per_trial.saturating_sub(trial.step);
    let dt = world
        .get_resource::<Time>()
        .map_or(0.0, |t| t.delta_secs_f64());
    let mut playback = world.resource_mut::<Playback>();
    let wanted = if playback.playing {
        playback.due(dt)
    } else {
        0
    } + playback.pending;
    playback.pending = 0;
    for _ in 0..wanted.min(remaining) {
        world.run_schedule(SimStep);
    }
}

/// What a perturbation does before the step: a new scene takes effect, extra sheep arrive.
fn begin_step(mut commands: Commands, mut trial: ResMut<Trial>) {
    let step = trial.step;
    if trial.perturbed.phase_begins(step) {
        trial.sim = trial.perturbed.simulator_at(step).clone();
    }
    let scene = trial.sim.scene.clone();
    for (id, p, heading) in trial.disturbance.arriving_sheep(step, &scene) {
        let mut one = Agents::default();
        one.push(p, heading);
        commands.spawn(sheep_entity(id, one.pose(0)));
    }
}

fn gather(
    trial: Res<Trial>,
    mut snapshot: ResMut<Snapshot>,
    dogs: Query<(&Dog, &Body)>,
    sheep: Query<(&Sheep, &Body)>,
) {
    let mut d: Vec<(usize, Pose)> = dogs.iter().map(|(dog, b)| (dog.index, b.0)).collect();
    d.sort_by_key(|(i, _)| *i);
    let mut s: Vec<(u32, Pose)> = sheep.iter().map(|(sh, b)| (sh.id, b.0)).collect();
    s.sort_by_key(|(id, _)| *id);
    let w = &mut snapshot.0;
    w.dogs = Agents::default();
    d.iter().for_each(|(_, p)| w.dogs.push_pose(*p));
    w.sheep = Agents::default();
    s.iter().for_each(|(_, p)| w.sheep.push_pose(*p));
    w.sheep_ids = s.iter().map(|(id, _)| *id).collect();
    w.captured = trial.captured;
    w.step = trial.step;
    trial.sim.update_neighbours(w);
}

fn sense_dogs(
    mut trial: ResMut<Trial>,
    snapshot: Res<Snapshot>,
    mut dogs: Query<(&Dog, &mut RadarView, &mut DogIntent)>,
) {
    let trial = &mut *trial;
    let (sim, world) = (&trial.sim, &snapshot.0);
    // The radar once a step: shown as rays, and what the dog acts on. Dogs decide in index
    // order, the order in which a perturbation draws for them.
    let readings: Vec<Reading> = (0..world.dogs.len())
        .map(|i| sim.dog_reading(world, i))
        .collect();
    let actions = sim.decide_dogs(world, &readings, &trial.controllers, &mut trial.disturbance);
    for (dog, mut radar, mut intent) in &mut dogs {
        (radar.0, intent.0) = (readings[dog.index], actions[dog.index]);
    }
}

fn decide_sheep(
    trial: Res<Trial>,
    snapshot: Res<Snapshot>,
    mut sheep: Query<(&Sheep, &mut SheepIntent)>,
) {
    let ids = &snapshot.0.sheep_ids;
    for (s, mut intent) in &mut sheep {
        if let Ok(j) = ids.binary_search(&s.id) {
            intent.0 = trial.sim.sheep_turn(&snapshot.0, j);
        }
    }
}

fn move_agents(
    trial: Res<Trial>,
    mut dogs: Query<(&mut Body, &DogIntent), With<Dog>>,
    mut sheep: Query<(&mut Body, &SheepIntent), Without<Dog>>,
) {
    for (mut body, intent) in &mut dogs {
        body.0 = trial.sim.moved_dog(body.0, intent.0);
    }
    for (mut body, intent) in &mut sheep {
        body.0 = trial.sim.moved_sheep(body.0, intent.0);
    }
}

fn capture_sheep(
    mut commands: Commands,
    mut trial: ResMut<Trial>,
    sheep: Query<(Entity, &Body), With<Sheep>>,
) {
    for (e, body) in &sheep {
        if trial.sim.is_captured(body.0.position) {
            commands.entity(e).despawn();
            trial.captured += 1;
        }
    }
}

fn sample(mut trial: ResMut<Trial>, snapshot: Res<Snapshot>) {
    let s = trial.sim.sample(&snapshot.0);
    trial.means.add(s);
    trial.step += 1;
}

/// Every `Trails::STRIDE`-th step (and the start), where every agent now is.
fn remember_trails(trial: Res<Trial>, snapshot: Res<Snapshot>, mut trails: ResMut<Trails>) {
    if trial.step.is_multiple_of(Trails::STRIDE) {
        trails.remember(&snapshot.0);
    }
}

/// Puts a trial's start into a Bevy world directly (headless apps and tests).
pub fn insert_trial(world: &mut bevy::prelude::World, trial: Trial) {
    let start = trial.sim.new_world(trial.seed);
    for i in 0..start.dogs.len() {
        world.spawn(dog_entity(i, start.dogs.pose(i)));
    }
    for j in 0..start.sheep.len() {
        world.spawn(sheep_entity(start.sheep_ids[j], start.sheep.pose(j)));
    }
    world.insert_resource(trial);
}

/// The agents' state read back from the entities: (dog poses by index, sheep (id, pose) by id).
pub fn read_agents(world: &mut bevy::prelude::World) -> (Vec<Pose>, Vec<(u32, Pose)>) {
    let mut dogs: Vec<(usize, Pose)> = world
        .query::<(&Dog, &Body)>()
        .iter(world)
        .map(|(d, b)| (d.index, b.0))
        .collect();
    dogs.sort_by_key(|(i, _)| *i);
    let mut sheep: Vec<(u32, Pose)> = world
        .query::<(&Sheep, &Body)>()
        .iter(world)
        .map(|(s, b)| (s.id, b.0))
        .collect();
    sheep.sort_by_key(|(id, _)| *id);
    (dogs.into_iter().map(|(_, p)| p).collect(), sheep)
}

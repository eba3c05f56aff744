//! What one trial of a perturbation draws (docs/MODEL.md §14): which dogs a fault strikes,
//! the sensor noise, the random turns and where extra sheep appear, each change from its
//! own stream derived from the trial's seed; and how those draws alter the dogs' inputs and
//! actions (`DogAlteration`).

use super::change::{Change, DogEffect, Perturbation};
use crate::sim::action::{DogAction, DogAlteration};
use crate::sim::geometry::Vec2;
use crate::sim::kernels::gaussian::box_muller;
use crate::sim::kernels::lanes::{F4, LANES, M4, Real};
use crate::sim::network::{INPUTS, InputLanes};
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::scene::Scene;
use crate::sim::simulator::Simulator;
use crate::sim::streams;
use crate::sim::world::World;

/// The seed of change `k`'s stream in the trial of seed `trial_seed`.
pub fn change_seed(trial_seed: u64, k: usize) -> u64 {
    derive_seed(trial_seed, &[streams::PERTURB, k as u64])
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

/// Clamps a noisy input (of one dog, or of four in lanes) to its range: distances
/// (inputs 1, 3, 5) to [0, 1], angles (2, 4, 6, 8) to [−1, 1], the pen distance (7) to at
/// most 1. As `f64::clamp` and `f64::min` do, for any number but NaN.
#[inline(always)]
pub fn clamp_input<T: Real>(k: usize, v: T) -> T {
    let c = T::splat;
    let at_least = |v: T, low: f64| T::select(v.lt(c(low)), c(low), v);
    let at_most = |v: T, high: f64| T::select(c(high).lt(v), c(high), v);
    match k {
        1 | 3 | 5 => at_most(at_least(v, 0.0), 1.0),
        7 => at_most(v, 1.0),
        _ => at_most(at_least(v, -1.0), 1.0),
    }
}

/// The noise of every dog of a group of lanes marked in `struck` (lane by lane, in lane
/// order): each struck dog's eight normal draws as `eight_normals` makes them, laid out
/// across the lanes, pair p's two draws for inputs 2p + 1 and 2p + 2; zero elsewhere.
#[inline(always)]
fn group_normals(rng: &mut Rng, struck: [bool; LANES]) -> [[F4; 2]; 4] {
    let mut u1 = [[1.0; LANES]; 4];
    let mut u2 = [[0.0; LANES]; 4];
    for l in (0..LANES).filter(|&l| struck[l]) {
        for p in 0..4 {
            (u1[p][l], u2[p][l]) = rng.normal_uniforms();
        }
    }
    // A loop, not `array::from_fn`: a closure there kept `box_muller` out of the AVX2
    // step, computing it two lanes at a time.
    let mut z = [[F4::splat(0.0); 2]; 4];
    for p in 0..4 {
        let (first, second) = box_muller(F4(u1[p]), F4(u2[p]));
        z[p] = [first, second];
    }
    z
}

/// Eight standard normal draws from `rng`: four Box–Muller pairs, each from its two
/// uniforms in turn (as `Rng::normal_pair` draws them), the first pair's two draws first;
/// the four pairs computed at once in lanes.
#[inline(always)]
fn eight_normals(rng: &mut Rng) -> [f64; 8] {
    let mut u = [(0.0, 0.0); LANES];
    for pair in &mut u {
        *pair = rng.normal_uniforms();
    }
    let (first, second) = box_muller(F4::from_fn(|l| u[l].0), F4::from_fn(|l| u[l].1));
    std::array::from_fn(|k| {
        if k % 2 == 0 {
            first.0[k / 2]
        } else {
            second.0[k / 2]
        }
    })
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
    pub(super) fn add_arriving_sheep(&mut self, world: &mut World, scene: &Scene) -> bool {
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
    /// blind inputs read 0; noise adds one normal draw per input 1–8, in input order, the
    /// two draws of a Box–Muller pair to inputs 1 and 2, 3 and 4, and so on.
    #[inline(always)]
    fn inputs(&mut self, step: u32, dog: usize, inputs: &mut [f64; INPUTS]) {
        for (effect, rng) in self.striking(step, dog) {
            match effect {
                DogEffect::Blind => inputs[1..].fill(0.0),
                DogEffect::Noise { sigma } => {
                    let z = eight_normals(rng);
                    for (k, x) in inputs.iter_mut().enumerate().skip(1) {
                        *x = clamp_input(k, *x + sigma * z[k - 1]);
                    }
                }
                DogEffect::Stop | DogEffect::MoveAtRandom => {}
            }
        }
    }

    /// `inputs` of every dog, done change by change: each change draws from its own stream
    /// in dog order, and what it does to a dog depends on that dog's inputs alone, so each
    /// dog sees its changes in the order listed, with the same draws. The inputs stay in
    /// lanes (a group's noise is drawn four dogs across, each lane computing what one
    /// dog's draws compute), so the networks read them straight from the stores of
    /// vectors, not of lanes one by one.
    #[inline(always)]
    fn all_inputs(&mut self, step: u32, groups: &mut [InputLanes], dogs: usize) {
        for c in self.changes.iter_mut().filter(|c| c.from_step <= step) {
            let ChangeDrawKind::Dogs { effect, struck } = &c.kind else {
                continue;
            };
            for (g, inputs) in groups.iter_mut().enumerate() {
                let struck: [bool; LANES] = std::array::from_fn(|l| {
                    let dog = g * LANES + l;
                    dog < dogs && struck[dog]
                });
                let mask = M4(struck.map(|s| if s { u64::MAX } else { 0 }));
                match *effect {
                    DogEffect::Blind => {
                        for x in &mut inputs[1..] {
                            *x = mask.select(F4::splat(0.0), *x);
                        }
                    }
                    DogEffect::Noise { sigma } => {
                        let z = group_normals(&mut c.rng, struck);
                        for (k, x) in inputs.iter_mut().enumerate().skip(1) {
                            let noise = z[(k - 1) / 2][(k - 1) % 2];
                            let noisy = clamp_input(k, *x + F4::splat(sigma) * noise);
                            *x = mask.select(noisy, *x);
                        }
                    }
                    DogEffect::Stop | DogEffect::MoveAtRandom => {}
                }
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

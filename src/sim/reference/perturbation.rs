//! §14, the plain way: a perturbation's scene at each step, its draws in a trial and its
//! step (its trial is in `trial`, beside the unperturbed one). Written from docs/MODEL.md
//! §14, not from `sim::perturbation`: they share only the perturbation's data type, as the
//! rest of the reference shares the scene.

use super::dog::{DogStep, decide, dog_step};
use super::step::{Step, step_from};
use super::world::{World, place};
use crate::sim::network::INPUTS;
use crate::sim::perturbation::{Change, Perturbation};
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::{Scene, Team};

/// The scene when step `t` is taken: each scene change whose step is t or earlier, applied
/// in the order listed.
pub fn perturbed_scene(nominal: &Scene, p: &Perturbation, t: u32) -> Scene {
    let mut s = nominal.clone();
    for c in p.changes.iter().filter(|c| c.from_step <= t) {
        match c.change {
            Change::DogRadarRange { scale } => s.dogs.radar.range *= scale,
            Change::DogMaxSpeed { scale } => s.dogs.max_speed *= scale,
            Change::DogMaxTurn { scale } => s.dogs.max_turn_deg *= scale,
            Change::SheepSpeed { scale } => s.sheep.speed *= scale,
            Change::DogAvoidance { scale } => s.sheep.dog_avoidance.strength *= scale,
            Change::PenMoved { x, y } => {
                s.pen.x = x;
                s.pen.y = y;
            }
            Change::PenRadius { scale } => s.pen.radius *= scale,
            _ => {}
        }
    }
    s
}

/// One change in one trial: its stream (seeded with derive_seed(trial seed,
/// ["perturb", k]) for the k-th change) and the dogs it strikes.
struct Drawn {
    from_step: u32,
    change: Change,
    rng: Rng,
    strikes: Vec<bool>,
}

/// What a perturbation draws in one trial.
pub struct Disturbance {
    changes: Vec<Drawn>,
    next_id: u32,
}

impl Disturbance {
    /// The draws of the trial with seed `seed`: each change that strikes k dogs first
    /// shuffles 0..n partially (position j swapped with j + below(n − j), for j < k) and
    /// strikes the first k; sensor noise strikes every dog.
    pub fn new(nominal: &Scene, p: &Perturbation, seed: u64) -> Self {
        let n = nominal.dogs.count as usize;
        let changes = p
            .changes
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let mut rng = Rng::new(derive_seed(seed, &[0x0070_6572_7475_7262, k as u64]));
                let strikes = match c.change {
                    Change::DogsStop { dogs }
                    | Change::DogsMoveAtRandom { dogs }
                    | Change::DogsBlind { dogs } => {
                        let mut order: Vec<usize> = (0..n).collect();
                        for j in 0..dogs as usize {
                            let other = j + rng.below((n - j) as u64) as usize;
                            order.swap(j, other);
                        }
                        let mut strikes = vec![false; n];
                        for &d in &order[..dogs as usize] {
                            strikes[d] = true;
                        }
                        strikes
                    }
                    Change::SensorNoise { .. } => vec![true; n],
                    _ => vec![false; n],
                };
                Drawn {
                    from_step: c.from_step,
                    change: c.change.clone(),
                    rng,
                    strikes,
                }
            })
            .collect();
        Disturbance {
            changes,
            next_id: nominal.sheep.count,
        }
    }

    /// Before step `t`: the extra sheep of each change beginning at `t` are placed by the
    /// rule of §3 in `scene`, from the change's stream, after those already there.
    pub fn arrive(&mut self, world: &mut World, scene: &Scene, t: u32) {
        for c in &mut self.changes {
            if let Change::ExtraSheep { sheep } = c.change
                && c.from_step == t
            {
                for _ in 0..sheep {
                    world.sheep.push(place(scene, &mut c.rng));
                    world.sheep_ids.push(self.next_id);
                    self.next_id += 1;
                }
            }
        }
    }
}

/// Dog `i`'s step under the disturbance at step `t`: its inputs as its sensors give them
/// (blind: inputs 1–8 read 0; noise: each of inputs 1–8 plus σ times one normal draw, in
/// input order, a Box–Muller pair to inputs 1 and 2, 3 and 4, …, clamped to its range), the network on those, then its action as its
/// actuators carry it out (stopped: no move, no turn; at random: full speed, a turn of
/// one uniform draw in [−1, 1] of the max turn).
fn disturbed_dog(
    scene: &Scene,
    world: &World,
    i: usize,
    team: Team,
    d: &mut Disturbance,
    t: u32,
) -> DogStep {
    let mut s = dog_step(scene, world, i, team);
    let active = |c: &Drawn| c.from_step <= t && c.strikes[i];
    let mut x: [f64; INPUTS] = s.inputs;
    for c in d.changes.iter_mut().filter(|c| active(c)) {
        match c.change {
            Change::DogsBlind { .. } => {
                for v in &mut x[1..] {
                    *v = 0.0;
                }
            }
            Change::SensorNoise { sigma } => {
                let mut z = [0.0; INPUTS];
                for k in 0..4 {
                    (z[1 + 2 * k], z[2 + 2 * k]) = c.rng.normal_pair();
                }
                for (k, v) in x.iter_mut().enumerate().skip(1) {
                    let noisy = *v + sigma * z[k];
                    *v = match k {
                        1 | 3 | 5 => noisy.clamp(0.0, 1.0),
                        7 => noisy.min(1.0),
                        _ => noisy.clamp(-1.0, 1.0),
                    };
                }
            }
            _ => {}
        }
    }
    s.inputs = x;
    decide(scene, world, i, team, &mut s);
    for c in d.changes.iter_mut().filter(|c| active(c)) {
        match c.change {
            Change::DogsStop { .. } => {
                s.speed = 0.0;
                s.turn = 0.0;
            }
            Change::DogsMoveAtRandom { .. } => {
                s.speed = scene.dogs.max_speed;
                s.turn = c.rng.uniform(-1.0, 1.0) * scene.dogs.max_turn_deg.to_radians();
            }
            _ => {}
        }
    }
    s
}

/// Step `t` of a perturbed trial in `scene`, the scene in effect then: the dogs decide
/// in index order under the disturbance, then the step goes on as §1 has it.
pub fn perturbed_step(
    scene: &Scene,
    world: &World,
    team: Team,
    d: &mut Disturbance,
    t: u32,
) -> Step {
    let dogs = (0..world.dogs.len())
        .map(|i| disturbed_dog(scene, world, i, team, d, t))
        .collect();
    step_from(scene, world, dogs)
}

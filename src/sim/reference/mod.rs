//! The model written the plain way: a scalar twin of the fast simulation that reads like
//! `docs/MODEL.md`, section by section, and is what the fast code is tested against
//! (`tests/differential.rs`).
//!
//! Everything here is the obvious computation: f64 and the standard library's maths, every
//! ray tested against every wall and every agent, every pair of agents measured, no lanes,
//! no masks, no tables, no culling, no neighbour lists. It shares nothing with the fast
//! code but the scene (the model's numbers), the random number generator (the model's
//! randomness, §8) and the plain data types of results. To change the model, change it
//! here first, then make the fast code agree.

use super::descriptors::Descriptors;
use super::geometry::Vec2;
use super::network::{GENES, HIDDEN, INPUTS, OUTPUTS};
use super::perturbation::Perturbation;
use super::rng::Rng;
use super::scene::{RadarSpec, Scene};
use super::team::Team;
use super::trial::TrialOutcome;

mod baseline;
mod perturbation;
pub use baseline::baseline_action;
pub use perturbation::{Disturbance, perturbed_scene, perturbed_step, run_perturbed_trial};
use std::f64::consts::{PI, TAU};

/// One agent: where its centre is and where it heads (radians in (−π, π], 0 = +x,
/// positive clockwise on screen).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Agent {
    pub position: Vec2,
    pub heading: f64,
}

impl Agent {
    /// The unit vector of the heading.
    pub fn direction(&self) -> Vec2 {
        unit(self.heading)
    }
}

/// The state of a trial between steps (§1).
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub dogs: Vec<Agent>,
    /// The sheep not yet captured, in the order they were placed.
    pub sheep: Vec<Agent>,
    /// Each remaining sheep's index at the start of the trial.
    pub sheep_ids: Vec<u32>,
    pub captured: u32,
}

/// §3: every agent, dogs first, then sheep, draws x then y uniformly in the placement box
/// until its centre is farther than `min_pen_distance` from the pen centre, then its
/// heading uniformly in [0, 2π).
pub fn start(scene: &Scene, seed: u64) -> World {
    let mut rng = Rng::new(seed);
    let dogs = (0..scene.dogs.count)
        .map(|_| place(scene, &mut rng))
        .collect();
    let sheep = (0..scene.sheep.count)
        .map(|_| place(scene, &mut rng))
        .collect();
    World {
        dogs,
        sheep,
        sheep_ids: (0..scene.sheep.count).collect(),
        captured: 0,
    }
}

/// One agent placed by the rule of §3, from `rng`.
fn place(scene: &Scene, rng: &mut Rng) -> Agent {
    let margin = scene.placement.margin;
    let pen = pen_centre(scene);
    loop {
        let x = rng.uniform(margin, scene.arena.width - margin);
        let y = rng.uniform(margin, scene.arena.height - margin);
        let position = Vec2::new(x, y);
        if (position - pen).length() > scene.placement.min_pen_distance {
            let heading = wrap(rng.uniform(0.0, TAU));
            return Agent { position, heading };
        }
    }
}

// §4. The radar.

/// What a radar reports of one kind of object: the nearest hit's distance from the
/// sensing agent's centre and the angle of the ray that made it, relative to the heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub distance: f64,
    pub angle: f64,
}

/// The nearest wall, dog and sheep hit, each `None` when no ray hits one within range.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reading {
    pub wall: Option<Hit>,
    pub dog: Option<Hit>,
    pub sheep: Option<Hit>,
}

/// The angles of a radar's rays relative to the heading, in degrees in (−180°, 180°]:
/// every `ray_spacing_deg` from −fov/2 to +fov/2 for a partial field of view, or from 0°
/// round the whole turn (not repeating 0° at 360°) for a field of view of 360°.
pub fn ray_angles_deg(radar: &RadarSpec) -> Vec<f64> {
    // The small allowance keeps a last ray that decimal rounding would drop (90/15 etc.
    // are exact, but 100/12.5-like ratios need not be).
    if radar.fov_deg >= 360.0 {
        let count = (360.0 / radar.ray_spacing_deg + 1e-9).floor() as usize;
        (0..count)
            .map(|k| wrap_deg(k as f64 * radar.ray_spacing_deg))
            .collect()
    } else {
        let count = (radar.fov_deg / radar.ray_spacing_deg + 1e-9).floor() as usize + 1;
        (0..count)
            .map(|k| wrap_deg(-radar.fov_deg / 2.0 + k as f64 * radar.ray_spacing_deg))
            .collect()
    }
}

/// What one ray meets first of each kind of object, within the radar's range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHits {
    /// Relative to the heading, radians.
    pub angle: f64,
    pub wall: Option<f64>,
    pub dog: Option<f64>,
    pub sheep: Option<f64>,
}

/// Every ray of `radar` of the agent `me`, tested against the arena's walls and the discs
/// of the dogs and the sheep centred at the given points (`me` not among them).
pub fn rays(
    scene: &Scene,
    radar: &RadarSpec,
    me: &Agent,
    dogs: &[Vec2],
    sheep: &[Vec2],
) -> Vec<RayHits> {
    let o = me.position;
    let r = scene.body_radius;
    let in_range = |t: Option<f64>| t.filter(|&t| t <= radar.range);
    let nearest_disc = |u: Vec2, centres: &[Vec2]| {
        let hits = centres.iter().filter_map(|&c| ray_to_disc(o, u, c, r));
        in_range(hits.reduce(f64::min))
    };
    ray_angles_deg(radar)
        .into_iter()
        .map(|angle_deg| {
            let angle = angle_deg.to_radians();
            let u = unit(me.heading + angle);
            RayHits {
                angle,
                wall: in_range(ray_to_walls(scene, o, u)),
                dog: nearest_disc(u, dogs),
                sheep: nearest_disc(u, sheep),
            }
        })
        .collect()
}

/// The radar's report of one kind of object: the nearest hit over all rays. Equal
/// distances go to the ray of smallest absolute angle, then to the negative (left) one.
pub fn nearest(rays: &[RayHits], kind: impl Fn(&RayHits) -> Option<f64>) -> Option<Hit> {
    let hits = rays.iter().filter_map(|ray| {
        kind(ray).map(|distance| Hit {
            distance,
            angle: ray.angle,
        })
    });
    hits.reduce(|best, hit| {
        let better = hit.distance < best.distance
            || (hit.distance == best.distance && ray_rank(hit.angle) < ray_rank(best.angle));
        if better { hit } else { best }
    })
}

fn reading(rays: &[RayHits]) -> Reading {
    Reading {
        wall: nearest(rays, |r| r.wall),
        dog: nearest(rays, |r| r.dog),
        sheep: nearest(rays, |r| r.sheep),
    }
}

/// A ray's tie-break order: smaller absolute angle first, then the negative one.
fn ray_rank(angle: f64) -> (f64, bool) {
    (angle.abs(), angle > 0.0)
}

/// Where a ray from `o` along the unit vector `u` first meets the border of the arena
/// [0, width] × [0, height], for `o` inside it.
fn ray_to_walls(scene: &Scene, o: Vec2, u: Vec2) -> Option<f64> {
    let (w, h) = (scene.arena.width, scene.arena.height);
    let crossings = [
        (u.x > 0.0).then(|| (w - o.x) / u.x),
        (u.x < 0.0).then(|| (0.0 - o.x) / u.x),
        (u.y > 0.0).then(|| (h - o.y) / u.y),
        (u.y < 0.0).then(|| (0.0 - o.y) / u.y),
    ];
    crossings.into_iter().flatten().reduce(f64::min)
}

/// Where a ray from `o` along the unit vector `u` first meets the disc of radius `r`
/// around `c`: at 0 when the ray starts inside the disc.
fn ray_to_disc(o: Vec2, u: Vec2, c: Vec2, r: f64) -> Option<f64> {
    let w = c - o;
    if w.length() <= r {
        return Some(0.0);
    }
    let along = w.dot(u);
    let off = u.cross(w);
    (along > 0.0 && off.abs() <= r).then(|| along - (r * r - off * off).sqrt())
}

// §5. Dogs.

/// What a dog sensed and decided in one step.
#[derive(Clone, Debug, PartialEq)]
pub struct DogStep {
    pub rays: Vec<RayHits>,
    pub reading: Reading,
    pub inputs: [f64; INPUTS],
    /// Speed and turn, each in [−1, 1].
    pub outputs: [f64; OUTPUTS],
    /// px this step, forward when positive.
    pub speed: f64,
    /// Radians this step, clockwise when positive.
    pub turn: f64,
}

/// The nine network inputs of a dog, from its reading and its place relative to the pen.
pub fn dog_inputs(scene: &Scene, me: &Agent, reading: &Reading) -> [f64; INPUTS] {
    let range = scene.dogs.radar.range;
    let seen = |hit: Option<Hit>| match hit {
        Some(h) => [1.0 - h.distance / range, h.angle / PI],
        None => [0.0, 0.0],
    };
    let [wall_d, wall_a] = seen(reading.wall);
    let [dog_d, dog_a] = seen(reading.dog);
    let [sheep_d, sheep_a] = seen(reading.sheep);
    let pen_d = 1.0 - pen_edge_distance(scene, me.position) / scene.dogs.pen_distance_scale;
    let pen_a = bearing(me, pen_centre(scene)) / PI;
    [
        1.0, wall_d, wall_a, dog_d, dog_a, sheep_d, sheep_a, pen_d, pen_a,
    ]
}

/// The 9 → 10 → 2 network with tanh on both layers: gene 9h + i weighs input i into
/// hidden node h, gene 90 + 10o + h hidden node h into output o.
pub fn network(weights: &[f64; GENES], inputs: &[f64; INPUTS]) -> [f64; OUTPUTS] {
    let hidden: [f64; HIDDEN] = std::array::from_fn(|h| {
        let sum: f64 = (0..INPUTS)
            .map(|i| weights[INPUTS * h + i] * inputs[i])
            .sum();
        sum.tanh()
    });
    std::array::from_fn(|o| {
        let sum: f64 = (0..HIDDEN)
            .map(|h| weights[HIDDEN * INPUTS + HIDDEN * o + h] * hidden[h])
            .sum();
        sum.tanh()
    })
}

/// Dog `i`'s step: its radar sees the walls, the other dogs and the remaining sheep, and
/// its controller (its network, or the team's baseline of §16) decides.
pub fn dog_step(scene: &Scene, world: &World, i: usize, team: Team) -> DogStep {
    let me = &world.dogs[i];
    let rays = rays(
        scene,
        &scene.dogs.radar,
        me,
        &positions_but(&world.dogs, i),
        &positions(&world.sheep),
    );
    let reading = reading(&rays);
    let inputs = dog_inputs(scene, me, &reading);
    let mut step = DogStep {
        rays,
        reading,
        inputs,
        outputs: [0.0; OUTPUTS],
        speed: 0.0,
        turn: 0.0,
    };
    decide(scene, world, i, team, &mut step);
    step
}

/// Sets the outputs (fractions of the max speed and turn) and the action of a dog whose
/// inputs are `step.inputs`.
fn decide(scene: &Scene, world: &World, i: usize, team: Team, step: &mut DogStep) {
    let (max_speed, max_turn) = (scene.dogs.max_speed, scene.dogs.max_turn_deg.to_radians());
    match team {
        Team::Baseline(b) => {
            (step.speed, step.turn) = baseline_action(scene, world, i, b, &step.inputs);
            step.outputs = [step.speed / max_speed, step.turn / max_turn];
        }
        networks => {
            let weights = networks
                .weights(i)
                .expect("a team of networks has every dog's");
            step.outputs = network(weights, &step.inputs);
            step.speed = step.outputs[0] * max_speed;
            step.turn = step.outputs[1] * max_turn;
        }
    }
}

// §6. Sheep.

/// Which of the sheep's rules set its turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SheepRule {
    AvoidDog,
    AvoidPen,
    AvoidWall,
    AvoidSheep,
    Flock,
}

/// What a sheep sensed and decided in one step.
#[derive(Clone, Debug, PartialEq)]
pub struct SheepStep {
    pub rays: Vec<RayHits>,
    pub reading: Reading,
    pub rule: SheepRule,
    /// A fraction of the max turn, clockwise when positive.
    pub turn: f64,
}

/// Turning away from an object at distance `d` and angle `a` noticed within `radius`:
/// right (+) when it is on the left or dead ahead, left when it is on the right.
pub fn avoid(d: f64, a: f64, radius: f64) -> f64 {
    let side = if a <= 0.0 { 1.0 } else { -1.0 };
    side * (1.0 - a.abs() / PI) * (1.0 - d / radius)
}

/// Sheep `j`'s step: the first rule that applies, in priority order.
pub fn sheep_step(scene: &Scene, world: &World, j: usize) -> SheepStep {
    let rules = &scene.sheep;
    let me = &world.sheep[j];
    let rays = rays(
        scene,
        &rules.radar,
        me,
        &positions(&world.dogs),
        &positions_but(&world.sheep, j),
    );
    let reading = reading(&rays);
    let within = |hit: Option<Hit>, radius: f64| hit.filter(|h| h.distance <= radius);
    let decided = |rule, turn| SheepStep {
        rays: rays.clone(),
        reading,
        rule,
        turn,
    };
    let dogs = &rules.dog_avoidance;
    if let Some(h) = within(reading.dog, dogs.radius) {
        return decided(
            SheepRule::AvoidDog,
            dogs.strength * avoid(h.distance, h.angle, dogs.radius),
        );
    }
    let pen = &rules.pen_avoidance;
    let edge = pen_edge_distance(scene, me.position);
    if edge <= pen.radius {
        let a = bearing(me, pen_centre(scene));
        return decided(
            SheepRule::AvoidPen,
            pen.strength * avoid(edge, a, pen.radius),
        );
    }
    let walls = &rules.wall_avoidance;
    if let Some(h) = within(reading.wall, walls.radius) {
        return decided(
            SheepRule::AvoidWall,
            walls.strength * avoid(h.distance, h.angle, walls.radius),
        );
    }
    let others = &rules.sheep_avoidance;
    if let Some(h) = within(reading.sheep, others.radius) {
        return decided(
            SheepRule::AvoidSheep,
            others.strength * avoid(h.distance, h.angle, others.radius),
        );
    }
    let mates: Vec<Agent> = (world.sheep.iter().enumerate())
        .filter(|&(k, _)| k != j)
        .map(|(_, s)| *s)
        .collect();
    decided(SheepRule::Flock, flocking(scene, me, &mates))
}

/// Cohesion towards the centroid of the other sheep within the flocking radius (by centre
/// distance) and alignment with their mean heading, as a fraction of the max turn.
fn flocking(scene: &Scene, me: &Agent, mates: &[Agent]) -> f64 {
    let f = &scene.sheep.flocking;
    let near: Vec<&Agent> = mates
        .iter()
        .filter(|m| (m.position - me.position).length() <= f.radius)
        .collect();
    if near.is_empty() {
        return 0.0;
    }
    let n = near.len() as f64;
    let mean = |v: &dyn Fn(&Agent) -> Vec2| {
        let sum = near.iter().fold(Vec2::ZERO, |s, m| s + v(m));
        sum * (1.0 / n)
    };
    let centroid = mean(&|m| m.position);
    let mean_heading = mean(&|m| m.direction());
    let to_centroid = centroid - me.position;
    let towards = if to_centroid.length() > 0.0 {
        to_centroid * (1.0 / to_centroid.length())
    } else {
        Vec2::ZERO
    };
    let h = me.direction();
    let desired = h + towards * f.coherence + (mean_heading - h) * f.alignment;
    let turn = signed_angle(h, desired) / scene.sheep.max_turn_deg.to_radians();
    turn.clamp(-f.max_turn, f.max_turn)
}

// §1, §7. A step and a trial.

/// Everything one step decided, and the world after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub dogs: Vec<DogStep>,
    pub sheep: Vec<SheepStep>,
    /// The world after the moves and the captures.
    pub after: World,
    /// The start indices of the sheep captured in this step.
    pub captured: Vec<u32>,
}

/// One synchronous step: every agent senses the world as it is and decides; then every
/// agent turns and moves (a dog at its chosen speed, a sheep at the scene's), its centre
/// kept inside the walls; then the sheep within the pen are captured.
pub fn step(scene: &Scene, world: &World, team: Team) -> Step {
    let dogs: Vec<DogStep> = (0..world.dogs.len())
        .map(|i| dog_step(scene, world, i, team))
        .collect();
    step_from(scene, world, dogs)
}

/// The rest of a step once the dogs have decided: the sheep decide, all move, the sheep
/// within the pen are captured.
fn step_from(scene: &Scene, world: &World, dogs: Vec<DogStep>) -> Step {
    let sheep: Vec<SheepStep> = (0..world.sheep.len())
        .map(|j| sheep_step(scene, world, j))
        .collect();
    let sheep_turn = scene.sheep.max_turn_deg.to_radians();
    let mut after = World {
        dogs: world
            .dogs
            .iter()
            .zip(&dogs)
            .map(|(d, s)| moved(scene, d, s.turn, s.speed))
            .collect(),
        sheep: Vec::new(),
        sheep_ids: Vec::new(),
        captured: world.captured,
    };
    let mut captured = Vec::new();
    for ((s, decision), &id) in world.sheep.iter().zip(&sheep).zip(&world.sheep_ids) {
        let s = moved(scene, s, decision.turn * sheep_turn, scene.sheep.speed);
        if (s.position - pen_centre(scene)).length() <= scene.pen.radius {
            captured.push(id);
            after.captured += 1;
        } else {
            after.sheep.push(s);
            after.sheep_ids.push(id);
        }
    }
    Step {
        dogs,
        sheep,
        after,
        captured,
    }
}

/// Turned by `turn`, then moved `distance` along the new heading, the disc kept inside
/// the walls.
pub fn moved(scene: &Scene, agent: &Agent, turn: f64, distance: f64) -> Agent {
    let heading = wrap(agent.heading + turn);
    let p = agent.position + unit(heading) * distance;
    let r = scene.body_radius;
    Agent {
        position: Vec2::new(
            p.x.clamp(r, scene.arena.width - r),
            p.y.clamp(r, scene.arena.height - r),
        ),
        heading,
    }
}

/// One step's behaviour sample (§7), each distance in px averaged over the dogs: to the
/// nearest other dog (none for a lone dog), to the nearest remaining sheep (none when
/// every sheep is captured), to the pen's edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub dog_dog: Option<f64>,
    pub dog_sheep: Option<f64>,
    pub dog_pen: f64,
}

pub fn sample(scene: &Scene, world: &World) -> Sample {
    let n = world.dogs.len() as f64;
    let sheep = positions(&world.sheep);
    let nearest =
        |p: Vec2, others: &[Vec2]| (others.iter()).map(|&q| (q - p).length()).reduce(f64::min);
    let mut sums = (0.0, 0.0, 0.0);
    for (i, d) in world.dogs.iter().enumerate() {
        let p = d.position;
        sums.0 += nearest(p, &positions_but(&world.dogs, i)).unwrap_or(0.0);
        sums.1 += nearest(p, &sheep).unwrap_or(0.0);
        sums.2 += pen_edge_distance(scene, p);
    }
    Sample {
        dog_dog: (world.dogs.len() > 1).then_some(sums.0 / n),
        dog_sheep: (!sheep.is_empty()).then_some(sums.1 / n),
        dog_pen: sums.2 / n,
    }
}

/// A whole trial from its seed: the steps of the scene, each sampled after it; the
/// descriptors are the means of the samples (0 where there were none) over the scene's
/// practical maxima, not yet clipped. The unperturbed trial of §14.
pub fn run_trial(scene: &Scene, team: Team, seed: u64) -> TrialOutcome {
    run_perturbed_trial(scene, team, seed, &Perturbation::none())
}

/// The sums of a trial's samples, and their means at its end.
#[derive(Default)]
struct SampleMeans {
    sums: [f64; 3],
    counts: [u32; 3],
}

impl SampleMeans {
    fn add(&mut self, s: Sample) {
        for (k, v) in [s.dog_dog, s.dog_sheep, Some(s.dog_pen)]
            .into_iter()
            .enumerate()
        {
            if let Some(v) = v {
                self.sums[k] += v;
                self.counts[k] += 1;
            }
        }
    }

    fn descriptors(&self, scene: &Scene) -> Descriptors {
        let mean = |k: usize| {
            if self.counts[k] == 0 {
                0.0
            } else {
                self.sums[k] / self.counts[k] as f64
            }
        };
        let m = &scene.descriptors;
        Descriptors {
            dog_dog: mean(0) / m.dog_dog_max,
            dog_sheep: mean(1) / m.dog_sheep_max,
            dog_pen: mean(2) / m.dog_pen_max,
        }
    }
}

// Geometry.

fn positions(agents: &[Agent]) -> Vec<Vec2> {
    agents.iter().map(|a| a.position).collect()
}

/// The positions of all agents but the `skip`-th.
fn positions_but(agents: &[Agent], skip: usize) -> Vec<Vec2> {
    (agents.iter().enumerate())
        .filter(|&(k, _)| k != skip)
        .map(|(_, a)| a.position)
        .collect()
}

pub(crate) fn pen_centre(scene: &Scene) -> Vec2 {
    Vec2::new(scene.pen.x, scene.pen.y)
}

/// The distance from `p` to the pen's edge; 0 inside the pen.
pub fn pen_edge_distance(scene: &Scene, p: Vec2) -> f64 {
    ((p - pen_centre(scene)).length() - scene.pen.radius).max(0.0)
}

/// The angle of `target` seen from `me`, relative to its heading, in (−π, π], positive
/// to the right; 0 for a target at `me`'s centre.
pub fn bearing(me: &Agent, target: Vec2) -> f64 {
    let to = target - me.position;
    if to == Vec2::ZERO {
        return 0.0;
    }
    signed_angle(me.direction(), to)
}

/// The angle that turns `from` towards `to`, in (−π, π], positive clockwise on screen.
pub(crate) fn signed_angle(from: Vec2, to: Vec2) -> f64 {
    let a = from.cross(to).atan2(from.dot(to));
    if a == -PI { PI } else { a }
}

/// The unit vector of an angle.
fn unit(angle: f64) -> Vec2 {
    Vec2::new(angle.cos(), angle.sin())
}

/// An angle brought into (−π, π].
pub fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(TAU);
    if a > PI { a - TAU } else { a }
}

/// An angle in degrees brought into (−180°, 180°].
fn wrap_deg(angle: f64) -> f64 {
    let a = angle.rem_euclid(360.0);
    if a > 180.0 { a - 360.0 } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_support::easy_scene;

    fn agent(x: f64, y: f64, heading_deg: f64) -> Agent {
        Agent {
            position: Vec2::new(x, y),
            heading: wrap(heading_deg.to_radians()),
        }
    }

    fn world(dogs: &[Agent], sheep: &[Agent]) -> World {
        World {
            dogs: dogs.to_vec(),
            sheep: sheep.to_vec(),
            sheep_ids: (0..sheep.len() as u32).collect(),
            captured: 0,
        }
    }

    #[test]
    fn rays_are_every_15_degrees_across_the_field_of_view() {
        let scene = easy_scene();
        let dog = ray_angles_deg(&scene.dogs.radar);
        assert_eq!(
            dog,
            (0..13).map(|k| -90.0 + 15.0 * k as f64).collect::<Vec<_>>()
        );
        let sheep = ray_angles_deg(&scene.sheep.radar);
        assert_eq!(sheep.len(), 24);
        assert_eq!(sheep[12], 180.0);
        assert_eq!(sheep[13], -165.0);
    }

    #[test]
    fn a_dog_aligned_with_a_sheep_sees_it_on_ray_0_at_the_disc_edge() {
        let scene = easy_scene();
        let w = world(&[agent(100.0, 300.0, 0.0)], &[agent(150.0, 300.0, 90.0)]);
        let step = dog_step(&scene, &w, 0, Team::Homogeneous(&[0.0; GENES]));
        assert_eq!(
            step.reading.sheep,
            Some(Hit {
                distance: 47.5,
                angle: 0.0
            })
        );
        assert_eq!(step.reading.dog, None);
        assert_eq!(step.inputs[5], 1.0 - 47.5 / 100.0);
    }

    #[test]
    fn a_sheep_next_to_a_wall_turns_away() {
        let scene = easy_scene();
        // 10 px below the top wall heading east: the wall is on its −90° ray.
        let w = world(&[agent(500.0, 500.0, 0.0)], &[agent(100.0, 10.0, 0.0)]);
        let s = sheep_step(&scene, &w, 0);
        assert_eq!(s.rule, SheepRule::AvoidWall);
        let hit = s.reading.wall.unwrap();
        assert!((hit.distance - 10.0).abs() < 1e-12 && hit.angle == -PI / 2.0);
        assert!((s.turn - 0.5 * (1.0 - 10.0 / 15.0)).abs() < 1e-12);
        assert!(s.turn > 0.0, "a wall on the left turns it right");
    }

    #[test]
    fn equal_distances_go_to_the_smaller_angle_then_the_left() {
        let scene = easy_scene();
        let dog = agent(300.0, 150.0, 0.0);
        let left = agent(300.0, 110.0, 0.0);
        let right = agent(300.0, 190.0, 0.0);
        let s = dog_step(
            &scene,
            &world(&[dog], &[right, left]),
            0,
            Team::Homogeneous(&[0.0; GENES]),
        );
        assert_eq!(s.reading.sheep.unwrap().angle, -PI / 2.0);
        let ahead = agent(340.0, 150.0, 0.0);
        let s = dog_step(
            &scene,
            &world(&[dog], &[right, left, ahead]),
            0,
            Team::Homogeneous(&[0.0; GENES]),
        );
        assert_eq!(s.reading.sheep.unwrap().angle, 0.0);
    }

    #[test]
    fn a_sheep_stepping_into_the_pen_is_captured_and_removed() {
        let scene = easy_scene();
        let w = world(
            &[agent(590.0, 590.0, 0.0)],
            &[agent(199.5, 300.0, 0.0), agent(100.0, 500.0, 0.0)],
        );
        let s = step(&scene, &w, Team::Homogeneous(&[0.0; GENES]));
        assert_eq!(s.captured, vec![0]);
        assert_eq!(s.after.sheep_ids, vec![1]);
        assert_eq!(s.after.captured, 1);
    }

    #[test]
    fn a_dog_turns_then_moves_and_stays_inside_the_walls() {
        let scene = easy_scene();
        let a = moved(&scene, &agent(100.0, 100.0, 0.0), PI / 2.0, -2.0);
        assert!((a.position - Vec2::new(100.0, 98.0)).length() < 1e-12);
        let a = moved(&scene, &agent(3.0, 300.0, 180.0), 0.0, 2.0);
        assert_eq!(a.position, Vec2::new(2.5, 300.0));
    }
}

//! The fast simulation against the reference model (`sim::reference`, docs/MODEL.md):
//! one step from many hand-picked and random world states, every quantity compared
//! within a tolerance derived below; and whole trials, whose mean outcomes must agree
//! statistically.
//!
//! The reference shares no code with the fast path but the scene, the random number
//! generator and the plain data types of results, so agreement here says that the fast
//! code computes the model, not merely that it agrees with a sibling.

use rayon::prelude::*;
use sheepdog::experiment::baseline_file::load_baselines;
use sheepdog::experiment::genome_file::load_genome;
use sheepdog::experiment::load_scene;
use sheepdog::experiment::perturbation_file::load_perturbations;
use sheepdog::sim::action::Unaltered;
use sheepdog::sim::baseline::Baseline;
use sheepdog::sim::geometry::Vec2;
use sheepdog::sim::network::{GENES, HIDDEN, INPUTS, Weights, random_weights};
use sheepdog::sim::perturbation::{Perturbation, PerturbationState, PerturbedScene};
use sheepdog::sim::radar::Sighting;
use sheepdog::sim::reference::{self, Agent, RayHits};
use sheepdog::sim::rng::Rng;
use sheepdog::sim::step::StepBuffers;
use sheepdog::sim::team::Controllers;
use sheepdog::sim::world::{Agents, World};
use sheepdog::sim::{Scene, Simulator, Team};
use std::f64::consts::PI;
use std::path::Path;

fn path(relative: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

fn shipped(name: &str) -> Scene {
    load_scene(&path(&format!("scenes/{name}.ron"))).unwrap()
}

/// The shipped scenes, and two that exercise what they do not: longer and wider radars,
/// spacings that do not divide the field of view or the turn, avoidance radii beyond the
/// sensing range, a larger flocking radius, another arena and pen.
fn scenes() -> Vec<Scene> {
    let mut wide = shipped("easy");
    wide.name = "wide".into();
    wide.arena.width = 800.0;
    wide.arena.height = 500.0;
    wide.pen.x = 520.0;
    wide.pen.y = 230.0;
    wide.pen.radius = 80.0;
    wide.placement.min_pen_distance = 80.0;
    wide.body_radius = 3.0;
    wide.dogs.count = 9;
    wide.dogs.radar.range = 180.0;
    wide.dogs.radar.fov_deg = 270.0;
    wide.dogs.radar.ray_spacing_deg = 10.0;
    wide.sheep.count = 14;
    wide.sheep.radar.range = 80.0;
    wide.sheep.radar.ray_spacing_deg = 20.0;
    wide.sheep.dog_avoidance.radius = 70.0;
    wide.sheep.sheep_avoidance.radius = 8.0;
    wide.sheep.flocking.radius = 90.0;

    let mut odd = shipped("difficult");
    odd.name = "odd".into();
    odd.dogs.radar.fov_deg = 120.0;
    odd.dogs.radar.ray_spacing_deg = 7.0;
    odd.sheep.radar.ray_spacing_deg = 25.0;
    odd.sheep.dog_avoidance.radius = 60.0;
    odd.sheep.wall_avoidance.radius = 55.0;
    odd.dogs.max_turn_deg = 170.0;
    for s in [&wide, &odd] {
        assert!(s.problems().is_empty(), "{}: {:?}", s.name, s.problems());
    }
    vec![
        shipped("easy"),
        shipped("medium"),
        shipped("difficult"),
        wide,
        odd,
    ]
}

// Tolerances. Both codes round every operation to within 2⁻⁵³ relative, on coordinates
// below 10³ px; the fast sin/cos, atan2 and tanh are within 2.3e-16, 4.5e-16 and 3e-16 of
// the library's (their own tests hold them to it), and the fast code keeps each heading's
// unit vector from its sin/cos where the reference takes the library's. So ray directions
// differ by a few 1e-16, and any point along a ray or offset between agents, 10³ px at
// most, by less than:
const OFFSET: f64 = 1e-12;
/// A ray's angle: the reference computes it from degrees, the fast code by adding
/// radians; a heading differs by the rounding of a sum of angles below 4π.
const ANGLE: f64 = 1e-14;

/// A hit on a disc of radius `r` is along − √(r² − off²): at a ray that grazes the disc,
/// the root turns an error δ of `off` into up to √(2rδ). Walls: gap / cos θ with
/// cos θ ≥ gap / range, off by OFFSET · range / gap at most, far less.
fn distance_tolerance(scene: &Scene) -> f64 {
    OFFSET + (2.0 * scene.body_radius * OFFSET).sqrt()
}

/// The bearing of a point `d` px away: the offsets' error turned into an angle.
fn bearing_tolerance(d: f64) -> f64 {
    ANGLE + OFFSET / d.max(1e-3)
}

/// How far each network output may move when each input i moves by at most `dx[i]`:
/// tanh is 1-Lipschitz, so hidden node h moves by Σᵢ |w₁[h, i]| dxᵢ, output o by
/// Σₕ |w₂[o, h]| times that; plus the fast tanh's error at each of the two layers.
fn network_tolerance(w: &Weights, dx: &[f64; INPUTS]) -> [f64; 2] {
    const TANH: f64 = 3e-16;
    let hidden: Vec<f64> = (0..HIDDEN)
        .map(|h| {
            (0..INPUTS)
                .map(|i| w[INPUTS * h + i].abs() * dx[i])
                .sum::<f64>()
                + TANH
                + 1e-16
        })
        .collect();
    std::array::from_fn(|o| {
        (0..HIDDEN)
            .map(|h| w[HIDDEN * INPUTS + HIDDEN * o + h].abs() * hidden[h])
            .sum::<f64>()
            + TANH
            + 1e-16
    })
}

/// The worst error seen of each quantity, as a fraction of its tolerance.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn check(&mut self, what: &'static str, fast: f64, slow: f64, tolerance: f64, case: &str) {
        let error = (fast - slow).abs();
        assert!(
            error <= tolerance,
            "{case}: {what}: fast {fast:?}, reference {slow:?}, off by {error:e} > {tolerance:e}"
        );
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some((_, worst)) => *worst = worst.max(error / tolerance),
            None => self.0.push((what, error / tolerance)),
        }
    }

    /// An agent's place and heading after a move, within [position, heading] tolerances.
    fn pose(
        &mut self,
        what: [&'static str; 2],
        (p, heading): (Vec2, f64),
        expected: &Agent,
        [at, towards]: [f64; 2],
        case: &str,
    ) {
        self.check(what[0], p.x, expected.position.x, at, case);
        self.check(what[0], p.y, expected.position.y, at, case);
        self.angle(what[1], heading, expected.heading, towards, case);
    }

    fn angle(&mut self, what: &'static str, fast: f64, slow: f64, tolerance: f64, case: &str) {
        // Angles near ±π are the same angle: compare the wrapped difference.
        let d = reference::wrap(fast - slow);
        self.check(what, d, 0.0, tolerance, case);
    }
}

/// How a fast radar's sighting compares with the reference's.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Agreement {
    Same,
    /// Two rays within rounding of a tie (or a hit within rounding of the reach): either
    /// answer is right, and what follows from it may differ.
    Tie,
}

/// Compares what a fast radar saw of one kind of object (within `reach`) with the
/// reference's `rays`.
#[allow(clippy::too_many_arguments)]
fn compare_sighting(
    worst: &mut Worst,
    what: &'static str,
    fast: Sighting,
    rays: &[RayHits],
    kind: fn(&RayHits) -> Option<f64>,
    reach: f64,
    tolerance: f64,
    case: &str,
) -> Agreement {
    let within = |ray: &RayHits| kind(ray).filter(|&d| d <= reach);
    let slow = reference::nearest(rays, within);
    let same_ray = |a: f64, b: f64| reference::wrap(a - b).abs() <= ANGLE;
    match (fast.hit(), slow) {
        (None, None) => Agreement::Same,
        (Some(f), Some(s)) if same_ray(f.angle, s.angle) => {
            worst.check(what, f.distance, s.distance, tolerance, case);
            worst.angle(what, f.angle, s.angle, ANGLE, case);
            Agreement::Same
        }
        (Some(f), Some(s)) => {
            let there = rays
                .iter()
                .find(|r| same_ray(r.angle, f.angle))
                .and_then(within);
            assert!(
                there.is_some_and(|d| (d - s.distance).abs() <= tolerance)
                    && (f.distance - s.distance).abs() <= tolerance,
                "{case}: {what}: fast sees {f:?}, reference {s:?} (and {there:?} on that ray)"
            );
            Agreement::Tie
        }
        (f, s) => {
            let d = f.map_or_else(|| s.unwrap().distance, |f| f.distance);
            assert!(
                (d - reach).abs() <= tolerance,
                "{case}: {what}: fast sees {f:?}, reference {s:?} within {reach}"
            );
            Agreement::Tie
        }
    }
}

/// A world state in both representations.
struct State {
    fast: World,
    slow: reference::World,
    label: String,
}

fn state(sim: &Simulator, dogs: &[Agent], sheep: &[Agent], label: String) -> State {
    let team = |list: &[Agent]| {
        let mut a = Agents::default();
        for s in list {
            a.push(s.position, s.heading);
        }
        a
    };
    let mut fast = World {
        dogs: team(dogs),
        sheep: team(sheep),
        sheep_ids: (0..sheep.len() as u32).collect(),
        ..Default::default()
    };
    sim.update_neighbours(&mut fast);
    let slow = reference::World {
        dogs: dogs.to_vec(),
        sheep: sheep.to_vec(),
        sheep_ids: (0..sheep.len() as u32).collect(),
        captured: 0,
    };
    State { fast, slow, label }
}

fn agent(x: f64, y: f64, heading_deg: f64) -> Agent {
    Agent {
        position: Vec2::new(x, y),
        heading: reference::wrap(heading_deg.to_radians()),
    }
}

/// Hand-picked states of a scene: agents at the walls and in the corners, in and at the
/// pen, touching and overlapping, tied between symmetric rays, alone with nothing in range.
fn special_states(sim: &Simulator) -> Vec<State> {
    let s = &sim.scene;
    let (w, h, r) = (s.arena.width, s.arena.height, s.body_radius);
    let (cx, cy, pr) = (s.pen.x, s.pen.y, s.pen.radius);
    let far = |k: usize| agent(40.0 + 7.0 * k as f64, h - 40.0, 0.0);
    let fill = |mut list: Vec<Agent>, n: usize| {
        while list.len() < n {
            list.push(far(list.len()));
        }
        list.truncate(n);
        list
    };
    let dogs_n = s.dogs.count as usize;
    let mut states = Vec::new();
    let mut add = |dogs: Vec<Agent>, sheep: Vec<Agent>, label: &str| {
        states.push(state(sim, &fill(dogs, dogs_n), &sheep, label.to_string()));
    };
    // Against each wall and in a corner, facing it, along it, away from it.
    for heading in [0.0, 45.0, 90.0, 180.0, -90.0, -135.0] {
        add(
            vec![
                agent(r, h / 2.0, heading),
                agent(w - r, h / 3.0, heading),
                agent(w / 3.0, r, heading),
                agent(w / 2.0, h - r, heading),
                agent(r, r, heading),
            ],
            vec![
                agent(r, h / 4.0, heading),
                agent(w - r, h - r, heading),
                agent(w / 4.0, 10.0, heading),
                agent(w - 14.0, h / 2.0, heading),
            ],
            "at the walls",
        );
    }
    // In the pen (dogs), at its centre, and sheep just outside its edge facing it.
    add(
        vec![
            agent(cx, cy, 30.0),
            agent(cx + 0.5 * pr, cy, 180.0),
            agent(cx, cy - pr - 10.0, 90.0),
        ],
        vec![
            agent(cx - pr - 1e-9, cy, 0.0),
            agent(cx, cy + pr + 30.0, -90.0),
            agent(cx + pr + 50.0, cy, 180.0),
        ],
        "in and at the pen",
    );
    // Touching and overlapping: discs closer than two radii, and exactly one radius apart.
    add(
        vec![
            agent(100.0, 100.0, 0.0),
            agent(100.0 + r, 100.0, 90.0),
            agent(100.0, 100.0 + 1.5 * r, 45.0),
        ],
        vec![
            agent(100.0 + 2.0 * r, 100.0, 0.0),
            agent(100.0 + 2.0 * r, 100.0 + 0.1, 10.0),
            agent(100.0 + 2.0 * r + 1e-9, 100.0 + 2.0 * r, 200.0),
        ],
        "touching",
    );
    // Ties: heading along an axis, objects at mirrored places either side, so that rays of
    // opposite angles meet them at the same distance.
    for d in [20.0, 40.0] {
        add(
            vec![agent(300.0, 250.0, 0.0)],
            vec![
                agent(300.0 + d * 0.5, 250.0 - d, 0.0),
                agent(300.0 + d * 0.5, 250.0 + d, 0.0),
                agent(300.0, 250.0 - d, 0.0),
                agent(300.0, 250.0 + d, 0.0),
            ],
            "ties between rays",
        );
    }
    add(
        vec![agent(300.0, 30.0, 0.0), agent(300.0, 70.0, 90.0)],
        vec![agent(100.0, 30.0, 180.0)],
        "a tie between walls and dogs",
    );
    // Alone: nothing in range of anything.
    add(
        vec![agent(w / 2.0, 150.0, 10.0)],
        vec![agent(150.0, h / 2.0, 0.0)],
        "nothing in range",
    );
    add(vec![agent(w / 2.0, 150.0, 10.0)], vec![], "no sheep left");
    states
}

/// A random state: agents scattered, clustered, at the walls, near the pen, touching.
fn random_state(sim: &Simulator, rng: &mut Rng, k: usize) -> State {
    let s = &sim.scene;
    let (w, h, r) = (s.arena.width, s.arena.height, s.body_radius);
    let centre = Vec2::new(s.pen.x, s.pen.y);
    let cluster = Vec2::new(rng.uniform(r, w - r), rng.uniform(r, h - r));
    let mut placed: Vec<Vec2> = Vec::new();
    let mut one = |rng: &mut Rng, is_sheep: bool| loop {
        let heading = if rng.chance(0.2) {
            // Axis-aligned and ray-aligned headings, where exact ties can arise.
            reference::wrap((15.0 * rng.below(24) as f64).to_radians())
        } else {
            rng.uniform(-PI, PI)
        };
        let p = match rng.below(6) {
            0 => Vec2::new(rng.uniform(r, w - r), rng.uniform(r, h - r)),
            1 | 2 => cluster + Vec2::new(rng.uniform(-40.0, 40.0), rng.uniform(-40.0, 40.0)),
            3 => match rng.below(4) {
                0 => Vec2::new(r, rng.uniform(r, h - r)),
                1 => Vec2::new(w - r, rng.uniform(r, h - r)),
                2 => Vec2::new(rng.uniform(r, w - r), rng.uniform(r, 20.0)),
                _ => Vec2::new(rng.uniform(r, w - r), h - r),
            },
            4 => {
                let a = rng.uniform(-PI, PI);
                centre + Vec2::new(a.cos(), a.sin()) * (s.pen.radius + rng.uniform(0.0, 70.0))
            }
            _ => match placed.last() {
                Some(&q) => {
                    let a = rng.uniform(-PI, PI);
                    q + Vec2::new(a.cos(), a.sin()) * rng.uniform(0.0, 3.0 * r)
                }
                None => cluster,
            },
        };
        let p = Vec2::new(p.x.clamp(r, w - r), p.y.clamp(r, h - r));
        // Sheep in the pen would have been captured; and keep off the pen's very centre,
        // where its bearing is undefined (the special states test that point).
        let to_centre = (p - centre).length();
        if (is_sheep && to_centre <= s.pen.radius) || to_centre < 0.1 {
            continue;
        }
        placed.push(p);
        return Agent {
            position: p,
            heading,
        };
    };
    let dogs: Vec<Agent> = (0..s.dogs.count).map(|_| one(rng, false)).collect();
    let sheep_n = rng.below(s.sheep.count as u64 + 1);
    let sheep: Vec<Agent> = (0..sheep_n).map(|_| one(rng, true)).collect();
    state(sim, &dogs, &sheep, format!("random state {k}"))
}

/// One step of `st` by both codes, every quantity compared.
/// Returns how many agents saw a tie within rounding (whose decisions then go unchecked).
fn compare_step(sim: &Simulator, team: Team, st: &State, worst: &mut Worst) -> usize {
    let scene = &sim.scene;
    let case = format!("{} / {}", scene.name, st.label);
    let case = case.as_str();
    let dist = distance_tolerance(scene);
    let slow = reference::step(scene, &st.slow, team);
    let controllers = Controllers::new(team);
    let mut batch = Vec::new();
    sim.dog_actions(
        &st.fast,
        &controllers,
        &mut batch,
        &mut Vec::new(),
        &mut Unaltered,
    );
    let readings: Vec<_> = (0..st.fast.dogs.len())
        .map(|i| sim.dog_reading(&st.fast, i))
        .collect();
    let one_by_one = sim.decide_dogs(&st.fast, &readings, &controllers, &mut Unaltered);
    let range = scene.dogs.radar.range;
    let pen = Vec2::new(scene.pen.x, scene.pen.y);
    let pen_scale = scene.dogs.pen_distance_scale;
    // Each dog's tolerances of speed and turn, for its move below.
    let mut motion_tolerance = Vec::new();
    let mut ties = 0;
    let mut tied_dogs = vec![false; slow.dogs.len()];
    let mut tied_sheep = vec![false; slow.sheep.len()];
    for (i, expected) in slow.dogs.iter().enumerate() {
        let reading = sim.dog_reading(&st.fast, i);
        let seen = [
            (
                "dog's wall",
                reading.wall,
                (|r| r.wall) as fn(&RayHits) -> Option<f64>,
            ),
            ("dog's dog", reading.dog, |r| r.dog),
            ("dog's sheep", reading.sheep, |r| r.sheep),
        ];
        let agreement: Vec<Agreement> = seen
            .into_iter()
            .map(|(what, fast, kind)| {
                compare_sighting(worst, what, fast, &expected.rays, kind, range, dist, case)
            })
            .collect();
        if agreement.contains(&Agreement::Tie) {
            ties += 1;
            tied_dogs[i] = true;
            motion_tolerance.push((f64::INFINITY, f64::INFINITY));
            continue;
        }
        let inputs = sim.dog_inputs(&st.fast, i);
        let to_pen = (pen - st.slow.dogs[i].position).length();
        let dx: [f64; INPUTS] = [
            0.0,
            dist / range,
            ANGLE / PI,
            dist / range,
            ANGLE / PI,
            dist / range,
            ANGLE / PI,
            OFFSET / pen_scale,
            bearing_tolerance(to_pen) / PI,
        ];
        for k in 0..INPUTS {
            worst.check("dog's inputs", inputs[k], expected.inputs[k], dx[k], case);
        }
        let (speed_tol, turn_tol) = match (team, controllers.network(i)) {
            (Team::Baseline(baseline), _) => baseline_tolerance(baseline, &dx, scene),
            (_, Some(network)) => {
                let out_tol = network_tolerance(team.weights(i).unwrap(), &dx);
                let out = network.forward(&inputs);
                worst.check(
                    "network's speed",
                    out.speed,
                    expected.outputs[0],
                    out_tol[0],
                    case,
                );
                worst.check(
                    "network's turn",
                    out.turn,
                    expected.outputs[1],
                    out_tol[1],
                    case,
                );
                (
                    out_tol[0] * scene.dogs.max_speed,
                    out_tol[1] * scene.dogs.max_turn_deg.to_radians(),
                )
            }
            (_, None) => unreachable!("a team of networks has a network for every dog"),
        };
        // The workbench's one dog at a time and the evaluator's four at a time.
        for action in [one_by_one[i], batch[i]] {
            worst.check("dog's speed", action.speed, expected.speed, speed_tol, case);
            worst.check("dog's turn", action.turn, expected.turn, turn_tol, case);
        }
        motion_tolerance.push((speed_tol, turn_tol));
    }
    // A sheep's rules are Lipschitz in what they read: avoid(d, a, R) moves by at most
    // 1/R per px and 1/π per radian, times the rule's strength. Flocking turns by the
    // angle of a sum of unit vectors, off by a few ulps (unless the neighbours' centroid
    // is within a hair of the sheep, which random states do not produce).
    let rules = &scene.sheep;
    let sheep_max_turn = rules.max_turn_deg.to_radians();
    let avoidance = [
        &rules.dog_avoidance,
        &rules.pen_avoidance,
        &rules.wall_avoidance,
        &rules.sheep_avoidance,
    ];
    let sheep_turn_tol = avoidance
        .iter()
        .map(|a| a.strength * (dist / a.radius + bearing_tolerance(scene.pen.radius) / PI))
        .fold(1e-12 / sheep_max_turn, f64::max);
    let near = &st.fast.neighbours;
    let (w, h, r) = (scene.arena.width, scene.arena.height, scene.body_radius);
    for (j, expected) in slow.sheep.iter().enumerate() {
        // What the fast radar sees within each rule's radius, as the rules ask it.
        let view = st.fast.sheep.viewpoint(j);
        let radar = &sim.sheep_radar;
        let sheep_range = rules.radar.range;
        let seen = [
            (
                "sheep's dog",
                radar.nearest_disc(
                    view,
                    &near.dogs_near_sheep[j],
                    r,
                    rules.dog_avoidance.radius,
                ),
                rules.dog_avoidance.radius,
                (|r| r.dog) as fn(&RayHits) -> Option<f64>,
            ),
            (
                "sheep's wall",
                radar.nearest_wall(view, w, h, rules.wall_avoidance.radius),
                rules.wall_avoidance.radius,
                |r| r.wall,
            ),
            (
                "sheep's sheep",
                radar.nearest_disc(
                    view,
                    &near.sheep_near_sheep[j],
                    r,
                    rules.sheep_avoidance.radius,
                ),
                rules.sheep_avoidance.radius,
                |r| r.sheep,
            ),
        ];
        let agreement: Vec<Agreement> = seen
            .into_iter()
            .map(|(what, fast, radius, kind)| {
                let reach = radius.min(sheep_range);
                compare_sighting(worst, what, fast, &expected.rays, kind, reach, dist, case)
            })
            .collect();
        if agreement.contains(&Agreement::Tie) {
            ties += 1;
            tied_sheep[j] = true;
            continue;
        }
        let turn = sim.sheep_turn(&st.fast, j);
        worst.check("sheep's turn", turn, expected.turn, sheep_turn_tol, case);
    }
    // The whole step: moves, walls, captures. A move turns, then goes `speed` along the
    // new heading: off by the speed's error plus the speed times the heading's.
    let mut fast = st.fast.clone();
    sim.step(&mut fast, &controllers, &mut StepBuffers::default());
    if ties > 0 {
        // Who moved where may differ from here on: compare only the agents that saw alike.
        if fast.sheep_ids != slow.after.sheep_ids {
            return ties;
        }
    }
    assert_eq!(fast.sheep_ids, slow.after.sheep_ids, "{case}: captures");
    assert_eq!(fast.captured, slow.after.captured, "{case}: captures");
    let mut moved_tol: f64 = 0.0;
    for (i, expected) in slow.after.dogs.iter().enumerate() {
        if tied_dogs[i] {
            continue;
        }
        let (speed_tol, turn_tol) = motion_tolerance[i];
        let heading_tol = turn_tol + ANGLE;
        let tol = OFFSET + speed_tol + slow.dogs[i].speed.abs() * heading_tol;
        moved_tol = moved_tol.max(tol);
        let moved = (fast.dogs.position[i], fast.dogs.heading[i]);
        worst.pose(
            ["dog's position", "dog's heading"],
            moved,
            expected,
            [tol, heading_tol],
            case,
        );
    }
    let heading_tol = sheep_turn_tol * sheep_max_turn + ANGLE;
    let tol = OFFSET + rules.speed * heading_tol;
    for (j, expected) in slow.after.sheep.iter().enumerate() {
        let start = slow.after.sheep_ids[j] as usize;
        if tied_sheep[start] {
            continue;
        }
        moved_tol = moved_tol.max(tol);
        let moved = (fast.sheep.position[j], fast.sheep.heading[j]);
        worst.pose(
            ["sheep's position", "sheep's heading"],
            moved,
            expected,
            [tol, heading_tol],
            case,
        );
    }
    if ties > 0 {
        return ties;
    }
    // The sample after the step: means of distances between agents that each moved by
    // at most `moved_tol`.
    let sample_tol = 2.0 * moved_tol + OFFSET;
    let (f, s) = (sim.sample(&fast), reference::sample(scene, &slow.after));
    let pair = |a: Option<f64>, b: Option<f64>, what, worst: &mut Worst| match (a, b) {
        (Some(a), Some(b)) => worst.check(what, a, b, sample_tol, case),
        (a, b) => assert_eq!(a.is_some(), b.is_some(), "{case}: {what}"),
    };
    pair(f.dog_dog, s.dog_dog, "sample D", worst);
    pair(f.dog_sheep, s.dog_sheep, "sample S", worst);
    worst.check("sample P", f.dog_pen, s.dog_pen, sample_tol, case);
    0
}

/// How far a baseline's speed and turn may move when its inputs move by `dx`: the
/// herder's turn is Lipschitz in the angles it reads (gain × weight each); Strömbom's
/// dogs read positions, which both codes hold exactly, so only the rounding of the
/// flock's centre, its geometry and an atan2 remain.
fn baseline_tolerance(baseline: &Baseline, dx: &[f64; INPUTS], scene: &Scene) -> (f64, f64) {
    let max_turn = scene.dogs.max_turn_deg.to_radians();
    match baseline {
        Baseline::Herder(h) => (
            1e-12,
            h.gain * (h.sheep_weight.abs() * dx[6] + h.pen_weight.abs() * dx[8]) * max_turn + 1e-12,
        ),
        Baseline::Strombom(_) => (1e-9, 1e-9),
    }
}

fn herder() -> Weights {
    load_genome(&path("tests/data/herder.ron"), 1).unwrap()[0]
}

fn champion() -> Weights {
    load_genome(&path("tests/data/champion-shom-easy.ron"), 1).unwrap()[0]
}

#[test]
fn one_step_agrees_with_the_reference_from_many_states() {
    let mut rng = Rng::new(2024);
    let mut worst = Worst::default();
    let mut states_tried = 0;
    let (mut ties, mut agents) = (0, 0);
    let baselines = load_baselines(None).unwrap();
    for scene in scenes() {
        let sim = Simulator::new(&scene);
        let dogs = scene.dogs.count as usize;
        let team: Vec<Weights> = (0..dogs).map(|_| random_weights(&mut rng)).collect();
        // Large weights saturate the network; small ones keep it in its linear range.
        let gentle: Weights = std::array::from_fn(|_| rng.uniform(-0.2, 0.2));
        let mut states = special_states(&sim);
        states.extend((0..600).map(|k| random_state(&sim, &mut rng, k)));
        for st in &states {
            for t in [
                Team::Heterogeneous(&team),
                Team::Homogeneous(&team[0]),
                Team::Homogeneous(&gentle),
                Team::Baseline(&baselines[0]),
                Team::Baseline(&baselines[1]),
            ] {
                let tied = compare_step(&sim, t, st, &mut worst);
                if tied > 0 {
                    println!(
                        "{} / {}: {tied} agents saw a tie within rounding",
                        scene.name, st.label
                    );
                }
                ties += tied;
                agents += st.slow.dogs.len() + st.slow.sheep.len();
            }
        }
        states_tried += states.len();
    }
    // Ties within rounding need two rays to meet objects at the same distance to within
    // 1e-6 px: rare but for the hand-built states that make them on purpose.
    assert!(ties * 1000 < agents, "{ties} of {agents} agents saw ties");
    println!(
        "{states_tried} states, {agents} agents of which {ties} saw ties within rounding; worst error of each quantity, as a fraction of its tolerance:"
    );
    for (what, w) in &worst.0 {
        println!("  {what:<18} {w:.3e}");
    }
}

/// Mean and standard error of the differences of paired samples.
fn paired(diffs: &[f64]) -> (f64, f64) {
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
        let scene = shipped(name);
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

#[test]
fn the_reference_places_agents_exactly_as_the_fast_code() {
    // Placement is the same draws in the same order (docs/MODEL.md §3, §8): the start of
    // every trial is the same to the last bit.
    for scene in scenes() {
        let sim = Simulator::new(&scene);
        for seed in 0..50 {
            let (fast, slow) = (sim.new_world(seed), reference::start(&scene, seed));
            for (i, a) in slow.dogs.iter().enumerate() {
                assert_eq!(fast.dogs.pose(i).position, a.position);
                assert_eq!(fast.dogs.pose(i).heading, a.heading);
            }
            for (j, a) in slow.sheep.iter().enumerate() {
                assert_eq!(fast.sheep.pose(j).position, a.position);
                assert_eq!(fast.sheep.pose(j).heading, a.heading);
            }
        }
    }
}

#[test]
fn exact_ties_go_to_the_smaller_angle_then_the_left_in_both() {
    // Heading along an axis, objects mirrored either side: both codes compute the two
    // rays' distances exactly alike, so the tie rule alone decides (docs/MODEL.md §4).
    let sim = Simulator::new(&shipped("easy"));
    let team = Team::Homogeneous(&[0.0; GENES]);
    for d in [20.0, 40.0, 60.0] {
        for (x, y) in [(0.5, -1.0), (0.0, -1.0), (2.0, -1.0), (1.0, -1.0)] {
            let sheep = [
                agent(300.0 + d * x, 250.0 + d * y, 0.0),
                agent(300.0 + d * x, 250.0 - d * y, 0.0),
            ];
            let st = state(
                &sim,
                &[agent(300.0, 250.0, 0.0)],
                &sheep,
                format!("tie at {d}"),
            );
            let fast = sim.dog_reading(&st.fast, 0).sheep.hit();
            let slow = reference::step(&sim.scene, &st.slow, team).dogs[0]
                .reading
                .sheep;
            let (Some(fast), Some(slow)) = (fast, slow) else {
                assert_eq!(fast.is_some(), slow.is_some(), "{d} {x} {y}");
                continue;
            };
            assert_eq!(fast.distance, slow.distance, "{d} {x} {y}");
            assert_eq!(fast.angle, slow.angle, "{d} {x} {y}");
            assert!(fast.angle <= 0.0, "the left ray wins a tie: {fast:?}");
        }
    }
}

#[test]
fn a_dog_aligned_with_a_sheep_reads_it_identically_in_both() {
    let sim = Simulator::new(&shipped("easy"));
    let st = state(
        &sim,
        &[agent(100.0, 300.0, 0.0)],
        &[agent(150.0, 300.0, 0.0)],
        "aligned".into(),
    );
    let fast = sim.dog_reading(&st.fast, 0).sheep.hit().unwrap();
    let slow = reference::dog_step(&sim.scene, &st.slow, 0, Team::Homogeneous(&[0.0; GENES]))
        .reading
        .sheep
        .unwrap();
    assert_eq!((fast.distance, fast.angle), (47.5, 0.0));
    assert_eq!((slow.distance, slow.angle), (47.5, 0.0));
}

// Perturbations (docs/MODEL.md §14): the fast code's perturbed step and trial against the
// reference's own twin of each change.

fn shipped_perturbations(scenes: &[&Scene]) -> Vec<Perturbation> {
    load_perturbations(Some(&path("scenes/perturbations.ron")), scenes).unwrap()
}

/// One step of both codes under each shipped perturbation, taken at the step where all of
/// its changes hold, from random states, with the same draws: every dog's and sheep's
/// position and heading after the step, and the captures, agree.
#[test]
fn one_perturbed_step_agrees_with_the_reference_from_many_states() {
    const STATES: usize = 60;
    let team_weights: Vec<Weights> = (0..20)
        .map(|k| random_weights(&mut Rng::new(500 + k)))
        .collect();
    let (mut compared, mut ties) = (0usize, 0usize);
    for name in ["easy", "difficult"] {
        let nominal = shipped(name);
        let team = Team::Heterogeneous(&team_weights[..nominal.dogs.count as usize]);
        let controllers = Controllers::new(team);
        for p in shipped_perturbations(&[&nominal]) {
            let t = p.changes.iter().map(|c| c.from_step).max().unwrap_or(0);
            let perturbed = PerturbedScene::new(&nominal, &p);
            let scene_t = reference::perturbed_scene(&nominal, &p, t);
            let mut rng = Rng::new(t as u64 + 3);
            for k in 0..STATES {
                let seed = 1000 + k as u64;
                let sim = perturbed.simulator_at(t);
                let mut st = random_state(sim, &mut rng, k);
                st.fast.step = t;
                let mut state = PerturbationState::new(&p, seed, &nominal);
                let mut disturbance = reference::Disturbance::new(&nominal, &p, seed);
                // Draws made before step t (random turns, noise) are not made here: both
                // codes draw from step t on, from the start of each stream.
                let sim = perturbed.before_step(&mut st.fast, &mut state);
                disturbance.arrive(&mut st.slow, &scene_t, t);
                let mut buffers = StepBuffers::default();
                sim.altered_step(&mut st.fast, &controllers, &mut buffers, &mut state);
                let after =
                    reference::perturbed_step(&scene_t, &st.slow, team, &mut disturbance, t).after;
                let fast = &st.fast;
                assert_eq!(fast.dogs.len(), after.dogs.len());
                let mut differs = 0;
                for (i, d) in after.dogs.iter().enumerate() {
                    let off = (fast.dogs.position[i] - d.position).length();
                    let turn = (fast.dogs.heading[i] - d.heading).abs();
                    differs += (off > 1e-9 || turn > 1e-9) as usize;
                }
                if fast.sheep_ids == after.sheep_ids {
                    for (j, s) in after.sheep.iter().enumerate() {
                        let off = (fast.sheep.position[j] - s.position).length();
                        differs += (off > 1e-9) as usize;
                    }
                } else {
                    differs += 1;
                }
                compared += 1;
                if differs > 0 {
                    // A tie within rounding between two rays sends one agent another way:
                    // allowed as in the unperturbed test, counted, and bounded below.
                    ties += 1;
                    assert!(
                        differs <= 2,
                        "{name} / {} / {}: {differs} agents differ after the step",
                        p.name,
                        st.label
                    );
                }
                assert_eq!(
                    fast.captured, after.captured,
                    "{name} / {} / {}",
                    p.name, st.label
                );
            }
        }
    }
    println!(
        "perturbed one-step: {compared} states, {ties} with an agent sent another way by a tie"
    );
    assert!(
        ties * 100 <= compared,
        "{ties} of {compared} states disagree: more than rounding ties explain"
    );
}

/// Whole trials under each shipped perturbation: the mean captured fraction and each
/// descriptor mean of the fast code and the reference, paired by seed, agree within 4
/// standard errors (4 rather than 3: 24 perturbations × 4 quantities are compared).
#[test]
fn whole_perturbed_trials_agree_with_the_reference_statistically() {
    const TRIALS: u64 = 30;
    let scene = shipped("easy");
    let w = champion();
    let team = Team::Homogeneous(&w);
    let mut failures = Vec::new();
    for p in shipped_perturbations(&[&scene]) {
        let perturbed = PerturbedScene::new(&scene, &p);
        let pairs: Vec<_> = (0..TRIALS)
            .into_par_iter()
            .map(|seed| {
                (
                    perturbed.run_trial(team, seed),
                    reference::run_perturbed_trial(&scene, team, seed, &p),
                )
            })
            .collect();
        for (what, f) in [
            (
                "captured",
                (|t: &sheepdog::sim::TrialOutcome| t.score) as fn(&_) -> f64,
            ),
            ("D", |t| t.descriptors.dog_dog),
            ("S", |t| t.descriptors.dog_sheep),
            ("P", |t| t.descriptors.dog_pen),
        ] {
            let diffs: Vec<f64> = pairs.iter().map(|(a, b)| f(a) - f(b)).collect();
            let mean = pairs.iter().map(|(a, _)| f(a)).sum::<f64>() / TRIALS as f64;
            let (diff, se) = paired(&diffs);
            println!(
                "{:<16} {what:<8} fast mean {mean:.4}  fast − reference {diff:+.5} ± {se:.5}",
                p.name
            );
            if diff.abs() > 4.0 * se + 1e-12 {
                failures.push(format!("{} {what}: {diff:+} > 4 × {se}", p.name));
            }
        }
    }
    assert!(failures.is_empty(), "disagreements: {failures:#?}");
}

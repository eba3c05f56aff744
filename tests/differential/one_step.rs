//! One step from many hand-picked and random states by both codes: every reading, input,
//! decision, move and sample compared within its tolerance.

use crate::common::setup::shipped_scene;
use crate::states::{State, random_state, scenes, special_states};
use crate::tolerance::{
    ANGLE, OFFSET, Worst, baseline_tolerance, bearing_tolerance, distance_tolerance,
    network_tolerance,
};
use sheepdog::experiment::baseline_file::load_baselines;
use sheepdog::sim::action::Unaltered;
use sheepdog::sim::geometry::Vec2;
use sheepdog::sim::kernels::candidates::BY_CELLS_FROM;
use sheepdog::sim::network::{INPUTS, Weights, random_weights};
use sheepdog::sim::radar::Sighting;
use sheepdog::sim::reference::{self, RayHits};
use sheepdog::sim::rng::Rng;
use sheepdog::sim::step::StepBuffers;
use sheepdog::sim::team::Controllers;
use sheepdog::sim::{Simulator, Team};
use std::f64::consts::PI;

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
                let out_tol = network_tolerance(team.weights(i).unwrap(), &inputs, &dx);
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

#[test]
fn one_step_agrees_with_the_reference_in_a_crowd_of_hundreds() {
    // The easy scene four times as large at the same density: its 320 dogs and up to 160
    // sheep find their neighbours among candidates made through cells
    // (`kernels::candidates`), the reference by every pair.
    let scene = shipped_scene("easy").scaled(4);
    assert!(scene.dogs.count as usize >= BY_CELLS_FROM);
    let sim = Simulator::new(&scene);
    let mut rng = Rng::new(2025);
    let team: Vec<Weights> = (0..scene.dogs.count)
        .map(|_| random_weights(&mut rng))
        .collect();
    let mut worst = Worst::default();
    let (mut ties, mut agents) = (0, 0);
    for k in 0..12 {
        let st = random_state(&sim, &mut rng, k);
        for t in [Team::Heterogeneous(&team), Team::Homogeneous(&team[0])] {
            ties += compare_step(&sim, t, &st, &mut worst);
            agents += st.slow.dogs.len() + st.slow.sheep.len();
        }
    }
    assert!(ties * 1000 < agents, "{ties} of {agents} agents saw ties");
}

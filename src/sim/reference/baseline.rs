//! The hand-designed shepherds of §16, the plain way: the twin that
//! `sim::baseline` is tested against.

use super::geometry::{pen_centre, signed_angle};
use super::world::{Agent, World, bearing};
use crate::sim::Scene;
use crate::sim::baseline::{Baseline, Herder, Strombom};
use crate::sim::geometry::Vec2;
use crate::sim::network::INPUTS;

/// Dog `i`'s speed (px) and turn (radians) under `baseline`, given its inputs.
pub fn baseline_action(
    scene: &Scene,
    world: &World,
    i: usize,
    baseline: &Baseline,
    inputs: &[f64; INPUTS],
) -> (f64, f64) {
    match baseline {
        Baseline::Herder(h) => herder(scene, h, inputs),
        Baseline::Strombom(s) => strombom(scene, world, i, s),
    }
}

/// Full speed (a fraction of it); seeing a sheep (input 5 above 0), a turn of
/// gain × (sheep weight × sheep angle − pen weight × pen angle), clamped to ±1 of the
/// max turn; seeing none, the search turn.
fn herder(scene: &Scene, h: &Herder, x: &[f64; INPUTS]) -> (f64, f64) {
    let fraction = if x[5] > 0.0 {
        let raw = h.gain * (h.sheep_weight * x[6] - h.pen_weight * x[8]);
        raw.clamp(-1.0, 1.0)
    } else {
        h.search_turn
    };
    (
        h.speed * scene.dogs.max_speed,
        fraction * scene.dogs.max_turn_deg.to_radians(),
    )
}

/// Where dog `i` heads, then how it gets there.
fn strombom(scene: &Scene, world: &World, i: usize, s: &Strombom) -> (f64, f64) {
    if world.sheep.is_empty() {
        return (0.0, 0.0);
    }
    let target = strombom_target(scene, world, i, s);
    let me: &Agent = &world.dogs[i];
    let max_turn = scene.dogs.max_turn_deg.to_radians();
    let turn = bearing(me, target).clamp(-max_turn, max_turn);
    let stand_off = s.stand_off * s.agent_distance;
    let near_sheep = world
        .sheep
        .iter()
        .any(|sh| (sh.position - me.position).length() < stand_off);
    let speed = if near_sheep {
        0.0
    } else {
        (target - me.position).length().min(scene.dogs.max_speed)
    };
    (speed, turn)
}

/// Dog `i`'s point: the collecting point of the stray it was given, or its place on the
/// driving arc; inside the walls.
fn strombom_target(scene: &Scene, world: &World, i: usize, s: &Strombom) -> Vec2 {
    let n = world.sheep.len() as f64;
    let mut centre = Vec2::ZERO;
    for sh in &world.sheep {
        centre += sh.position * (1.0 / n);
    }
    let r_a = s.agent_distance;
    let limit = r_a * n.powf(s.switch_exponent);
    let from_centre = |p: Vec2| (p - centre).length();
    // Strays, farthest first; a stable sort keeps equals in the sheep's order.
    let mut strays: Vec<usize> = (0..world.sheep.len())
        .filter(|&j| from_centre(world.sheep[j].position) > limit)
        .collect();
    strays.sort_by(|&a, &b| {
        let (da, db) = (
            from_centre(world.sheep[a].position),
            from_centre(world.sheep[b].position),
        );
        db.partial_cmp(&da).unwrap()
    });
    let mut taken = vec![false; world.dogs.len()];
    for j in strays {
        let stray = world.sheep[j].position;
        let mut nearest: Option<usize> = None;
        for (k, d) in world.dogs.iter().enumerate() {
            if taken[k] {
                continue;
            }
            let closer = match nearest {
                None => true,
                Some(m) => {
                    (d.position - stray).length() < (world.dogs[m].position - stray).length()
                }
            };
            if closer {
                nearest = Some(k);
            }
        }
        let Some(k) = nearest else { break };
        taken[k] = true;
        if k == i {
            let out = (stray - centre) * (1.0 / from_centre(stray));
            return clamped(scene, stray + out * (s.collect_behind * r_a));
        }
    }
    let away = centre - pen_centre(scene);
    let behind = if away.length() > 0.0 {
        away * (1.0 / away.length())
    } else {
        Vec2::new(1.0, 0.0)
    };
    // The free dogs in the order they stand around the flock, seen from behind it.
    let side = |k: usize| signed_angle(behind, world.dogs[k].position - centre);
    let mut drivers: Vec<usize> = (0..world.dogs.len()).filter(|&k| !taken[k]).collect();
    drivers.sort_by(|&a, &b| side(a).partial_cmp(&side(b)).unwrap());
    let slot = drivers.iter().position(|&k| k == i).unwrap();
    let angle = if drivers.len() > 1 {
        s.drive_arc_deg.to_radians() * (slot as f64 / (drivers.len() - 1) as f64 - 0.5)
    } else {
        0.0
    };
    let direction = Vec2::new(
        behind.x * angle.cos() - behind.y * angle.sin(),
        behind.x * angle.sin() + behind.y * angle.cos(),
    );
    clamped(scene, centre + direction * (r_a * n.powf(s.drive_exponent)))
}

/// A point kept a body radius inside the walls, as agents' centres are.
fn clamped(scene: &Scene, p: Vec2) -> Vec2 {
    let r = scene.body_radius;
    Vec2::new(
        p.x.clamp(r, scene.arena.width - r),
        p.y.clamp(r, scene.arena.height - r),
    )
}

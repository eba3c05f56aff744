//! The radar of docs/MODEL.md §4, the plain way: every ray tested against every wall and
//! every agent's disc, the nearest hit of each kind kept.

use super::geometry::{unit, wrap_deg};
use super::world::Agent;
use crate::sim::Scene;
use crate::sim::geometry::Vec2;
use crate::sim::scene::RadarSpec;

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

pub(super) fn reading(rays: &[RayHits]) -> Reading {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Team;
    use crate::sim::network::GENES;
    use crate::sim::reference::dog::dog_step;
    use crate::sim::reference::test_support::{agent, world};
    use crate::sim::test_support::easy_scene;
    use std::f64::consts::PI;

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
}

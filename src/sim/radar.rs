//! The radar sensor shared by dogs and sheep (docs/MODEL.md §4).
//!
//! Rays leave the agent's centre at fixed angles to its heading. For each kind of object the
//! radar reports the nearest hit over all rays: its distance along the ray and the ray's
//! angle. Equal distances go to the ray with the smallest absolute angle, then the negative
//! one: each ray carries its rank in that order, and a hit replaces the nearest so far when
//! it is nearer, or as near on a ray of better rank.
//!
//! What is computed here is the model's: the rays' layout and ranks, where a ray meets a
//! wall or a disc, and which objects are looked at. Which rays are worth testing against an
//! object (`kernels::ray_choice`: only those that can meet it first, each then tested
//! exactly) and how the nearest hit is kept (`kernels::nearest_hit`: with masks, not
//! branches) are the fast code's business; `sim::reference` tests every ray. What a ray is
//! and what it sights (`Ray`, `Sighting`, `Hit`) are the kernel's types, which the radar
//! reports in.

pub use super::kernels::nearest_hit::{Hit, Ray, Sighting};

use super::geometry::Vec2;
use super::kernels::branchless::{Mask, Num, lt};
use super::kernels::math::wrap_near;
use super::kernels::nearest_hit::NearestHit;
use super::kernels::neighbours::Neighbour;
use super::kernels::ray_choice::RayChoice;
use super::scene::RadarSpec;
use std::f64::consts::{FRAC_PI_2, PI};

/// The nearest hit of each kind of object.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reading {
    pub wall: Sighting,
    pub dog: Sighting,
    pub sheep: Sighting,
}

#[derive(Clone, Debug)]
pub struct Radar {
    range: f64,
    /// Rays in angular order: ray k is at −fov/2 + k·spacing (from 0 all round).
    rays: Vec<Ray>,
    /// The ray of rank 0.
    preferred: usize,
    choice: RayChoice,
}

/// An agent's viewpoint: where it is, its heading and that heading's unit vector.
#[derive(Clone, Copy, Debug)]
pub struct Viewpoint {
    pub origin: Vec2,
    /// Radians in (−π, π].
    pub heading: f64,
    pub direction: Vec2,
}

impl Radar {
    pub fn new(spec: &RadarSpec) -> Self {
        let full_circle = spec.fov_deg >= 360.0;
        // The small allowance keeps a last ray that decimal rounding of the ratio would
        // drop.
        let (first_deg, count) = if full_circle {
            (
                0.0,
                ((360.0 / spec.ray_spacing_deg) + 1e-9).floor() as usize,
            )
        } else {
            (
                -spec.fov_deg / 2.0,
                ((spec.fov_deg / spec.ray_spacing_deg) + 1e-9).floor() as usize + 1,
            )
        };
        // Laid out in degrees, where rays either side of the heading are exact mirror
        // images (so are their radians, sines and cosines), and ties between them are
        // decided by rank alone.
        let degrees: Vec<f64> = (0..count)
            .map(|k| wrap_degrees(first_deg + k as f64 * spec.ray_spacing_deg))
            .collect();
        let mut by_rank: Vec<usize> = (0..count).collect();
        by_rank.sort_by(|&a, &b| {
            let (a, b) = (degrees[a], degrees[b]);
            a.abs().total_cmp(&b.abs()).then((a > 0.0).cmp(&(b > 0.0)))
        });
        let mut rays: Vec<Ray> = degrees
            .iter()
            .map(|&deg| {
                let angle = deg.to_radians();
                let u = Vec2::from_angle(angle);
                Ray {
                    angle,
                    cos: u.x,
                    sin: u.y,
                    rank: 0.0,
                }
            })
            .collect();
        for (r, &k) in by_rank.iter().enumerate() {
            rays[k].rank = r as f64;
        }
        Radar {
            range: spec.range,
            preferred: by_rank[0],
            choice: RayChoice::new(
                spec.fov_deg,
                spec.ray_spacing_deg,
                first_deg.to_radians(),
                count,
            ),
            rays,
        }
    }

    pub fn range(&self) -> f64 {
        self.range
    }

    /// The rays' angles relative to the heading, radians, in angular order.
    pub fn ray_angles(&self) -> impl Iterator<Item = f64> + '_ {
        self.rays.iter().map(|r| r.angle)
    }

    /// The nearest hit on the arena's border ([0, width] × [0, height]) within `reach`
    /// (at most the radar's range).
    ///
    /// A ray's hit is the nearest of its crossings with the walls, so the nearest hit over
    /// all rays is the nearest, over the walls within reach, of each wall's nearest crossing
    /// by any ray: each near wall is tested against the rays that can cross it first.
    #[inline(always)]
    pub fn nearest_wall(&self, view: Viewpoint, width: f64, height: f64, reach: f64) -> Sighting {
        let reach = reach.min(self.range);
        let (o, h) = (view.origin, view.direction);
        let mut nearest = NearestHit::none();
        // Each wall's distance; its outward normal is WALL_NORMALS' entry.
        let gaps = [width - o.x, o.x, height - o.y, o.y];
        for (wall, &gap) in gaps.iter().enumerate() {
            if gap > reach {
                continue;
            }
            let test = |k: usize, nearest: &mut NearestHit| {
                nearest.offer_ray(&self.rays[k], h, reach, |u| {
                    // u·normal for the axis normals.
                    let towards = match wall {
                        0 => u.x,
                        1 => -u.x,
                        2 => u.y,
                        _ => -u.y,
                    };
                    wall_crossing(gap, towards)
                })
            };
            if self.choice.tests_every_ray() {
                (0..self.rays.len()).for_each(|k| test(k, &mut nearest));
                continue;
            }
            // Both angles are within (−π, π]: at most one turn to undo.
            let normal = wrap_near(WALL_NORMALS[wall] - view.heading);
            let [below, above] = self.choice.rays_around(normal);
            test(below, &mut nearest);
            test(above, &mut nearest);
        }
        nearest.sighting()
    }

    /// The nearest hit on any of the discs of radius `radius` whose centres lie at the
    /// neighbours' offsets, within `reach` (at most the radar's range). A ray that starts
    /// inside a disc hits it at distance 0.
    #[inline(always)]
    pub fn nearest_disc(
        &self,
        view: Viewpoint,
        neighbours: &[Neighbour],
        radius: f64,
        reach: f64,
    ) -> Sighting {
        let reach = reach.min(self.range);
        let beyond = (reach + radius) * (reach + radius);
        let r2 = radius * radius;
        let one_ray = self.choice.one_ray_beyond(r2);
        let h = view.direction;
        let mut nearest = NearestHit::none();
        for n in neighbours {
            let (w, l2) = (n.offset, n.distance_squared);
            if l2 > beyond {
                continue;
            }
            if l2 <= r2 {
                // Every ray starts inside the disc: the preferred one wins the tie.
                nearest.offer(Num::new(0.0), &self.rays[self.preferred]);
                continue;
            }
            // The disc's centre in the agent's frame.
            let (ahead, right) = (h.dot(w), h.cross(w));
            if self.choice.misses_behind(ahead, radius) {
                continue;
            }
            let test = |k: usize, nearest: &mut NearestHit| {
                nearest.offer_ray(&self.rays[k], h, reach, |u| disc_entry(u, w, r2))
            };
            if self.choice.tests_every_ray() {
                (0..self.rays.len()).for_each(|k| test(k, &mut nearest));
            } else if l2 > one_ray {
                test(self.choice.nearest_ray(ahead, right), &mut nearest);
            } else {
                let [below, above] = self.choice.rays_around_bearing(ahead, right);
                test(below, &mut nearest);
                test(above, &mut nearest);
            }
        }
        nearest.sighting()
    }
}

/// Where a ray meets a wall `gap` px away, `towards` being the component of the ray's
/// direction along the wall's outward normal: at gap / towards, if it heads towards it.
#[inline(always)]
fn wall_crossing(gap: f64, towards: f64) -> (f64, Mask) {
    (gap / towards, lt(0.0, towards))
}

/// Where a ray along the unit vector `u` enters a disc of squared radius `r2` whose centre
/// is at `w` from the ray's start (outside it): at along − √(r² − off²), with `along` the
/// centre's distance along the ray and `off` its distance from the ray's line, if the disc
/// is ahead. The root is NaN when the ray passes beside the disc, which no comparison
/// accepts.
#[inline(always)]
fn disc_entry(u: Vec2, w: Vec2, r2: f64) -> (f64, Mask) {
    let along = w.dot(u);
    let off = u.cross(w);
    (along - (r2 - off * off).sqrt(), lt(0.0, along))
}

/// An angle in degrees brought into (−180°, 180°].
fn wrap_degrees(angle: f64) -> f64 {
    let a = angle.rem_euclid(360.0);
    if a > 180.0 { a - 360.0 } else { a }
}

/// The angles of the walls' outward normals: +x, −x, +y, −y.
const WALL_NORMALS: [f64; 4] = [0.0, PI, FRAC_PI_2, -FRAC_PI_2];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_support::{neighbours_of, view};

    fn dog_radar() -> Radar {
        Radar::new(&RadarSpec {
            range: 100.0,
            fov_deg: 180.0,
            ray_spacing_deg: 15.0,
        })
    }

    fn sheep_radar() -> Radar {
        Radar::new(&RadarSpec {
            range: 50.0,
            fov_deg: 360.0,
            ray_spacing_deg: 15.0,
        })
    }

    fn see(
        radar: &Radar,
        v: Viewpoint,
        centres: &[Vec2],
        skip: Option<usize>,
        reach: f64,
    ) -> Option<Hit> {
        radar
            .nearest_disc(v, &neighbours_of(v.origin, centres, skip), 2.5, reach)
            .hit()
    }

    fn deg(a: f64) -> f64 {
        a.to_radians()
    }

    #[test]
    fn dog_radar_has_13_rays_from_minus_90_to_90_and_sheep_radar_24_all_round() {
        let dog: Vec<f64> = dog_radar().ray_angles().map(f64::to_degrees).collect();
        assert_eq!(dog.len(), 13);
        assert!((dog[0] + 90.0).abs() < 1e-9 && (dog[12] - 90.0).abs() < 1e-9);
        let sheep: Vec<f64> = sheep_radar().ray_angles().map(f64::to_degrees).collect();
        assert_eq!(sheep.len(), 24);
        assert!(sheep.iter().any(|a| (a - 180.0).abs() < 1e-9));
        assert!(sheep.iter().all(|a| *a > -180.0 && *a <= 180.0 + 1e-9));
    }

    #[test]
    fn dog_sees_sheep_straight_ahead_on_ray_0_at_the_disc_edge() {
        let hit = see(
            &dog_radar(),
            view(100.0, 300.0, 0.0),
            &[Vec2::new(150.0, 300.0)],
            None,
            100.0,
        )
        .expect("sheep ahead is seen");
        assert!((hit.distance - 47.5).abs() < 1e-9, "{hit:?}");
        assert_eq!(hit.angle, 0.0);
    }

    #[test]
    fn dog_sees_sheep_60_degrees_right_on_the_plus_60_ray() {
        let at = Vec2::new(100.0, 300.0) + Vec2::from_angle(deg(60.0)) * 40.0;
        let hit = see(&dog_radar(), view(100.0, 300.0, 0.0), &[at], None, 100.0)
            .expect("sheep to the right is seen");
        assert!((hit.angle - deg(60.0)).abs() < 1e-9);
        assert!((hit.distance - 37.5).abs() < 1e-9);
    }

    #[test]
    fn dog_does_not_see_behind_it_nor_beyond_range() {
        let radar = dog_radar();
        let v = view(300.0, 300.0, 0.0);
        assert_eq!(
            see(&radar, v, &[Vec2::new(250.0, 300.0)], None, 100.0),
            None
        );
        assert_eq!(
            see(&radar, v, &[Vec2::new(403.0, 300.0)], None, 100.0),
            None
        );
        // At 102.5 the disc edge is exactly at range.
        assert!(see(&radar, v, &[Vec2::new(402.5, 300.0)], None, 100.0).is_some());
    }

    #[test]
    fn a_disc_between_rays_is_missed() {
        // At 7.5° and 80 px, a 2.5 px disc spans only ±1.8°: no ray at 0° or 15° touches it.
        let at = Vec2::new(300.0, 300.0) + Vec2::from_angle(deg(7.5)) * 80.0;
        assert_eq!(
            see(&dog_radar(), view(300.0, 300.0, 0.0), &[at], None, 100.0),
            None
        );
    }

    #[test]
    fn a_close_disc_is_hit_by_the_ray_nearest_its_centre() {
        // 10 px away at 5°: rays 0° and 15° both cross it; 0° is nearer the centre.
        let at = Vec2::new(300.0, 300.0) + Vec2::from_angle(deg(5.0)) * 10.0;
        let hit = see(&dog_radar(), view(300.0, 300.0, 0.0), &[at], None, 100.0).unwrap();
        assert_eq!(hit.angle, 0.0);
        let expected =
            10.0 * deg(5.0).cos() - (2.5f64.powi(2) - (10.0 * deg(5.0).sin()).powi(2)).sqrt();
        assert!((hit.distance - expected).abs() < 1e-9);
    }

    #[test]
    fn the_nearest_of_several_discs_wins_and_self_is_ignored() {
        let centres = [
            Vec2::new(300.0, 300.0),
            Vec2::new(360.0, 300.0),
            Vec2::new(300.0, 330.0),
        ];
        let hit = see(
            &dog_radar(),
            view(300.0, 300.0, 0.0),
            &centres,
            Some(0),
            100.0,
        )
        .unwrap();
        assert!((hit.distance - 27.5).abs() < 1e-9);
        assert!((hit.angle - deg(90.0)).abs() < 1e-9);
    }

    #[test]
    fn equal_distances_go_to_the_smallest_angle_then_the_left() {
        let radar = dog_radar();
        let v = view(300.0, 300.0, 0.0);
        let left = Vec2::new(300.0, 260.0); // −90°
        let right = Vec2::new(300.0, 340.0); // +90°
        let hit = see(&radar, v, &[right, left], None, 100.0).unwrap();
        assert!((hit.angle + deg(90.0)).abs() < 1e-9);
        let ahead = Vec2::new(340.0, 300.0);
        let hit = see(&radar, v, &[right, left, ahead], None, 100.0).unwrap();
        assert_eq!(hit.angle, 0.0);
    }

    #[test]
    fn sheep_sees_a_dog_behind_it() {
        let hit = see(
            &sheep_radar(),
            view(300.0, 300.0, 0.0),
            &[Vec2::new(270.0, 300.0)],
            None,
            50.0,
        )
        .expect("a sheep sees all round");
        assert!((hit.distance - 27.5).abs() < 1e-9);
        assert!((hit.angle - PI).abs() < 1e-9);
    }

    #[test]
    fn a_ray_starting_inside_a_disc_hits_at_zero() {
        let hit = see(
            &sheep_radar(),
            view(300.0, 300.0, 0.0),
            &[Vec2::new(301.0, 301.0)],
            None,
            50.0,
        )
        .unwrap();
        assert_eq!(hit.distance, 0.0);
        assert_eq!(hit.angle, 0.0);
    }

    #[test]
    fn wall_ahead_is_seen_within_range_only() {
        let radar = dog_radar();
        let hit = radar
            .nearest_wall(view(540.0, 300.0, 0.0), 600.0, 600.0, 100.0)
            .hit()
            .unwrap();
        assert!((hit.distance - 60.0).abs() < 1e-9);
        assert_eq!(hit.angle, 0.0);
        assert_eq!(
            radar
                .nearest_wall(view(300.0, 300.0, 0.0), 600.0, 600.0, 100.0)
                .hit(),
            None
        );
        // The only near wall is behind: outside a 180° field of view, and the ±90° rays run
        // parallel to it.
        assert_eq!(
            radar
                .nearest_wall(view(50.0, 300.0, 0.0), 600.0, 600.0, 100.0)
                .hit(),
            None
        );
    }

    #[test]
    fn wall_seen_at_an_angle_is_reported_on_the_ray_that_reaches_it_first() {
        // 40 px from the top wall, heading east: the −90° ray meets it at 40 px.
        let hit = dog_radar()
            .nearest_wall(view(300.0, 40.0, 0.0), 600.0, 600.0, 100.0)
            .hit()
            .unwrap();
        assert!((hit.distance - 40.0).abs() < 1e-9);
        assert!((hit.angle + deg(90.0)).abs() < 1e-9);
    }

    #[test]
    fn rotated_heading_rotates_what_is_seen() {
        // Heading south (90°), a sheep below is straight ahead.
        let hit = see(
            &dog_radar(),
            view(300.0, 300.0, 90.0),
            &[Vec2::new(300.0, 350.0)],
            None,
            100.0,
        )
        .unwrap();
        assert!(hit.angle.abs() < 1e-9);
        assert!((hit.distance - 47.5).abs() < 1e-9);
    }
}

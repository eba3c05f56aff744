//! The radar sensor shared by dogs and sheep (docs/MODEL.md §4).
//!
//! Rays leave the agent's centre at fixed angles to its heading. For each kind of object the
//! radar reports the nearest hit over all rays: its distance along the ray and the ray's
//! angle. Equal distances go to the ray with the smallest absolute angle, then the negative
//! one: each ray carries its rank in that order, and a hit replaces the best so far when it
//! is nearer, or as near on a ray of better rank.
//!
//! A disc or wall is tested only against the rays that can touch it first: the ray closest
//! in angle to a disc's bearing (or the two either side of it, for a disc close enough to
//! span several rays), and the rays either side of a wall's normal. Which rays those are is
//! found from an approximate bearing (or, for a far disc in a forward field of view, from
//! the signs of cross products with the directions half-way between rays), and each is
//! then tested exactly, so the culling never changes a result.
//!
//! Whether a given ray hits is data no branch predictor can learn, so a ray's test and the
//! comparison with the best hit so far choose with masks (`branchless`), which the compiler
//! cannot turn back into branches as it did with plain selects. Which discs are close or
//! behind the agent is left to branches: testing every disc on two rays, or a disc behind
//! on one, without them was measured slower, the extra work costing more than the
//! mispredictions.

use super::branchless::{Mask, Num, le, lt};
use super::geometry::{Vec2, wrap_near};
use super::neighbours::Neighbour;
use super::scene::RadarSpec;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A radar hit: distance from the sensing agent's centre, and the angle of the ray that
/// made it relative to the heading, radians in (−π, π], positive clockwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub distance: f64,
    pub angle: f64,
}

/// What a radar reports of one kind of object: the nearest hit, or none (distance ∞,
/// angle 0). A plain pair rather than an `Option`, so that turning it into network inputs
/// needs no branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sighting {
    pub distance: f64,
    pub angle: f64,
}

impl Sighting {
    pub const NONE: Sighting = Sighting {
        distance: f64::INFINITY,
        angle: 0.0,
    };

    pub fn hit(self) -> Option<Hit> {
        (self.distance < f64::INFINITY).then_some(Hit {
            distance: self.distance,
            angle: self.angle,
        })
    }
}

impl Default for Sighting {
    fn default() -> Self {
        Sighting::NONE
    }
}

/// The nearest hit of each kind of object.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reading {
    pub wall: Sighting,
    pub dog: Sighting,
    pub sheep: Sighting,
}

#[derive(Clone, Debug)]
struct Ray {
    angle: f64,
    cos: f64,
    sin: f64,
    /// Tie-break rank: 0 is the preferred ray. A float, so that `Best::offer` compares
    /// ranks with masks, as it does distances.
    rank: f64,
}

/// How the rays are laid out, which decides how candidate rays are found.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Layout {
    /// A field of view of at most 180°: no window can wrap, and discs behind the agent can
    /// be skipped without computing their bearing.
    Forward,
    /// All round, evenly spaced over the whole turn: windows wrap from the last ray to the
    /// first.
    Circle,
    /// Anything else (a wider partial field of view, or spacing that does not divide the
    /// turn): every ray is tested. No shipped scene has one.
    Other,
}

#[derive(Clone, Debug)]
pub struct Radar {
    range: f64,
    /// Angle of the first ray in angular order, radians, and rays per radian.
    first: f64,
    per_radian: f64,
    layout: Layout,
    /// Rays in angular order (index k is at `first + k * spacing`).
    rays: Vec<Ray>,
    /// Indices into `rays`, in tie-break order.
    by_rank: Vec<usize>,
    /// A disc whose centre is farther than its radius times √`one_ray` can only be touched
    /// by the ray nearest its bearing: it spans less than half a spacing either side, less
    /// the slack of the approximate bearing. 1 / sin²(spacing / 2 − slack), or ∞.
    one_ray: f64,
    /// For `Layout::Forward`: the directions half-way between consecutive rays, as cosines
    /// and sines of their angles (see `nearest_forward_ray`).
    midway_cos: Vec<f64>,
    midway_sin: Vec<f64>,
}

/// An agent's viewpoint: where it is, its heading and that heading's unit vector.
#[derive(Clone, Copy, Debug)]
pub struct Viewpoint {
    pub origin: Vec2,
    /// Radians in (−π, π].
    pub heading: f64,
    pub direction: Vec2,
}

/// The best hit so far: its distance, its ray's rank and its ray's angle, or ∞, −1 and 0
/// for none, which a miss (at ∞) does not replace.
#[derive(Clone, Copy)]
struct Best {
    distance: Num,
    rank: Num,
    angle: Num,
}

impl Best {
    #[inline(always)]
    fn none() -> Best {
        Best {
            distance: Num::new(f64::INFINITY),
            rank: Num::new(-1.0),
            angle: Num::new(0.0),
        }
    }

    /// Keeps a hit at `distance` (∞ for a miss) on `ray` if it beats the best so far:
    /// nearer, or as near on a ray of better rank.
    #[inline]
    fn offer(&mut self, distance: Num, ray: &Ray) {
        let rank = Num::new(ray.rank);
        let nearer = distance.lt(self.distance);
        let better = nearer | (distance.eq(self.distance) & rank.lt(self.rank));
        self.distance = better.choose(distance, self.distance);
        self.rank = better.choose(rank, self.rank);
        self.angle = better.choose(Num::new(ray.angle), self.angle);
    }

    fn sighting(self) -> Sighting {
        Sighting {
            distance: self.distance.get(),
            angle: self.angle.get(),
        }
    }
}

impl Radar {
    pub fn new(spec: &RadarSpec) -> Self {
        let spacing = spec.ray_spacing_deg.to_radians();
        let full_circle = spec.fov_deg >= 360.0;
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
        let first = first_deg.to_radians();
        // Laid out in degrees, where rays either side of the heading are exact mirror
        // images (so are their radians, sines and cosines), and ties between them are
        // decided by rank alone.
        let degrees: Vec<f64> = (0..count)
            .map(|k| wrap_degrees(first_deg + k as f64 * spec.ray_spacing_deg))
            .collect();
        let angles: Vec<f64> = degrees.iter().map(|a| a.to_radians()).collect();
        let mut by_rank: Vec<usize> = (0..count).collect();
        by_rank.sort_by(|&a, &b| {
            let (a, b) = (degrees[a], degrees[b]);
            a.abs().total_cmp(&b.abs()).then((a > 0.0).cmp(&(b > 0.0)))
        });
        let mut rays: Vec<Ray> = angles
            .iter()
            .map(|&angle| {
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
        let layout = if spec.fov_deg <= 180.0 {
            Layout::Forward
        } else if full_circle && (count as f64 * spacing - TAU).abs() < 1e-9 {
            Layout::Circle
        } else {
            Layout::Other
        };
        let margin = spacing / 2.0 - ANGLE_SLACK;
        let midways: Vec<f64> = match layout {
            Layout::Forward => (1..count)
                .map(|k| first + (k as f64 - 0.5) * spacing)
                .collect(),
            _ => Vec::new(),
        };
        Radar {
            midway_cos: midways.iter().map(|a| a.cos()).collect(),
            midway_sin: midways.iter().map(|a| a.sin()).collect(),
            range: spec.range,
            first,
            per_radian: 1.0 / spacing,
            layout,
            rays,
            by_rank,
            one_ray: if margin > 0.0 {
                1.0 / margin.sin().powi(2)
            } else {
                f64::INFINITY
            },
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
    /// by any ray; and a wall is crossed nearest by the rays closest in angle to its normal.
    /// Only those (either side of each near wall's normal) are tested, each against its
    /// own wall.
    #[inline(always)]
    pub fn nearest_wall(&self, view: Viewpoint, width: f64, height: f64, reach: f64) -> Sighting {
        let reach = reach.min(self.range);
        let (o, h) = (view.origin, view.direction);
        let mut best = Best::none();
        // Each wall's distance; its outward normal is WALL_NORMALS' entry.
        let gaps = [width - o.x, o.x, height - o.y, o.y];
        for (wall, &gap) in gaps.iter().enumerate() {
            if gap > reach {
                continue;
            }
            let test = |k: usize, best: &mut Best| {
                self.offer_ray(best, k, h, reach, |u| {
                    // u·normal for the axis normals: exactly the dot product where it is > 0.
                    let towards = match wall {
                        0 => u.x,
                        1 => -u.x,
                        2 => u.y,
                        _ => -u.y,
                    };
                    (gap / towards, lt(0.0, towards))
                })
            };
            if self.layout == Layout::Other {
                (0..self.rays.len()).for_each(|k| test(k, &mut best));
                continue;
            }
            // The rays either side of the normal: the closest in angle meets the wall first.
            // Both angles are within (−π, π]: at most one turn to undo.
            let index = self.index(wrap_near(WALL_NORMALS[wall] - view.heading));
            let [below, above] = self.bracket(index);
            test(below, &mut best);
            test(above, &mut best);
        }
        best.sighting()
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
        let cull = (reach + radius) * (reach + radius);
        let r2 = radius * radius;
        let one_ray = r2 * self.one_ray;
        let h = view.direction;
        let mut best = Best::none();
        for n in neighbours {
            let (w, l2) = (n.offset, n.distance_squared);
            if l2 > cull {
                continue;
            }
            if l2 <= r2 {
                best.offer(Num::new(0.0), &self.rays[self.by_rank[0]]);
                continue;
            }
            let (ahead, right) = (h.dot(w), h.cross(w));
            if self.layout == Layout::Forward && ahead < -radius {
                continue;
            }
            let test = |k: usize, best: &mut Best| {
                self.offer_ray(best, k, h, reach, |u| {
                    let along = w.dot(u);
                    let off = u.cross(w);
                    // NaN when the ray passes beside the disc, which fails the comparison.
                    (along - (r2 - off * off).sqrt(), lt(0.0, along))
                })
            };
            if self.layout == Layout::Other {
                (0..self.rays.len()).for_each(|k| test(k, &mut best));
                continue;
            }
            if l2 > one_ray {
                // Most discs: small enough, seen from here, for one ray at most.
                let k = if self.layout == Layout::Forward {
                    self.nearest_forward_ray(ahead, right)
                } else {
                    self.nearest_ray(self.index(approx_atan2(right, ahead)))
                };
                test(k, &mut best);
            } else {
                // Close enough to span several rays. The ray closest in angle to the
                // centre's bearing still meets the disc first (a ray farther in angle passes
                // farther from the centre), so only the two either side of the bearing are
                // tested: they hold the closest, or both closest on a tie.
                let [below, above] = self.bracket(self.index(approx_atan2(right, ahead)));
                test(below, &mut best);
                test(above, &mut best);
            }
        }
        best.sighting()
    }

    /// Offers `best` the hit of ray `k` of an agent heading along `h`: `hit` gives, from the
    /// ray's direction, the distance along it and whether the ray meets the object ahead;
    /// a hit counts within `reach`.
    #[inline(always)]
    fn offer_ray(
        &self,
        best: &mut Best,
        k: usize,
        h: Vec2,
        reach: f64,
        hit: impl Fn(Vec2) -> (f64, Mask),
    ) {
        let ray = &self.rays[k];
        let (t, ahead) = hit(h.rotated(ray.cos, ray.sin));
        let t = (ahead & le(t, reach)).choose(Num::new(t), Num::new(f64::INFINITY));
        best.offer(t, ray);
    }

    /// The fractional ray index of a relative angle (a ray at each integer).
    fn index(&self, angle: f64) -> f64 {
        (angle - self.first) * self.per_radian
    }

    /// The ray nearest the bearing of a disc at (`ahead`, `right`) in the agent's frame, in
    /// a forward field of view: the number of half-way directions between rays that the
    /// disc lies clockwise of. Each test is a sign (of the cross product with that
    /// direction), independent of the others and exact but for the last bit: quicker to
    /// reach than the bearing itself. Right for every disc not culled as behind the agent
    /// (one so close to the side line that it is within half a ray of the edge ray), and
    /// for a disc one ray at most can touch, the last bit decides only between two rays
    /// that both miss it.
    #[inline]
    fn nearest_forward_ray(&self, ahead: f64, right: f64) -> usize {
        let sides = self.midway_cos.iter().zip(&self.midway_sin);
        sides
            .filter(|&(&c, &s)| c * right - s * ahead > 0.0)
            .count()
    }

    /// The ray nearest a fractional index (the nearest edge ray beyond a forward field of
    /// view). Not for `Layout::Other`.
    #[inline]
    fn nearest_ray(&self, index: f64) -> usize {
        let [k] = self.rays_at([round(index)]);
        k
    }

    /// The rays either side of a fractional index: the ray below it (or at it) and the
    /// next, in angular order. Beyond a forward field of view, the nearest edge ray twice
    /// (testing a ray twice changes nothing); all round, taken round the turn. An index off
    /// by less than half a ray still brackets the ray closest to the true one, or both on
    /// a tie. Not for `Layout::Other`.
    #[inline]
    fn bracket(&self, index: f64) -> [usize; 2] {
        // The integer part, or one less at an exact integer: either brackets the closest
        // ray, as the index is off by far less than half a ray.
        let below = round(index - 0.5);
        self.rays_at([below, below + 1])
    }

    /// The rays of integer indices: the nearest edge ray beyond a forward field of view,
    /// taken round the turn all round. Indices come from bearings within ±π of the first
    /// ray (at 0 all round), so at most one turn is undone. Not for `Layout::Other`.
    #[inline]
    fn rays_at<const N: usize>(&self, ks: [i64; N]) -> [usize; N] {
        let n = self.rays.len() as i64;
        match self.layout {
            Layout::Forward => ks.map(|k| k.clamp(0, n - 1) as usize),
            _ => ks.map(|k| {
                (if k < 0 {
                    k + n
                } else if k >= n {
                    k - n
                } else {
                    k
                }) as usize
            }),
        }
    }
}

/// An angle in degrees brought into (−180°, 180°].
fn wrap_degrees(angle: f64) -> f64 {
    let a = angle.rem_euclid(360.0);
    if a > 180.0 { a - 360.0 } else { a }
}

/// The angles of the walls' outward normals: +x, −x, +y, −y.
const WALL_NORMALS: [f64; 4] = [0.0, PI, FRAC_PI_2, -FRAC_PI_2];

/// How far `approx_atan2` may be off, with a wide margin: rays are chosen with this slack,
/// then tested exactly.
const ANGLE_SLACK: f64 = 1e-3;

/// atan2 to within 1e-4 rad (a minimax polynomial on [0, 1] and octant folding): only used
/// to choose which rays to test, several times cheaper than the exact function. It sits on
/// the critical path of every disc's test, so its polynomial is no longer than the slack
/// (ten times its error) needs.
fn approx_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den) = if ax >= ay { (ay, ax) } else { (ax, ay) };
    if den == 0.0 {
        return 0.0;
    }
    let z = num / den;
    let (z2, c) = (z * z, &ATAN_COEFFICIENTS);
    // Estrin's order: a shorter chain of dependent operations than Horner's.
    let z4 = z2 * z2;
    let mut a = z * ((c[0] + c[1] * z2) + z4 * (c[2] + c[3] * z2));
    if ay > ax {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    lt(y, 0.0).select(-a, a)
}

/// The minimax polynomial of `approx_atan2`: atan z ≈ z·Σ cₙ z²ⁿ on [0, 1], within
/// 8.2e-5 (fitted by iteratively reweighted least squares).
const ATAN_COEFFICIENTS: [f64; 4] = [
    0.999_213_881,
    -0.321_175_684,
    0.146_266_231,
    -0.038_987_716_1,
];

/// `x` rounded to the nearest integer (ties to even), for |x| < 2³¹: adding 1.5·2⁵² leaves
/// it in the low bits of the sum, which is quicker than a saturating conversion.
fn round(x: f64) -> i64 {
    ((x + 6_755_399_441_055_744.0).to_bits() as u32 as i32).into()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::geometry::wrap_angle;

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

    /// The neighbours list of an agent at `origin` among discs at `centres`, `skip` being
    /// the agent itself.
    fn around(origin: Vec2, centres: &[Vec2], skip: Option<usize>) -> Vec<Neighbour> {
        centres
            .iter()
            .enumerate()
            .filter(|&(i, _)| Some(i) != skip)
            .map(|(i, &c)| Neighbour {
                index: i as u32,
                offset: c - origin,
                distance_squared: (c - origin).length_squared(),
            })
            .collect()
    }

    fn see(
        radar: &Radar,
        v: Viewpoint,
        centres: &[Vec2],
        skip: Option<usize>,
        reach: f64,
    ) -> Option<Hit> {
        radar
            .nearest_disc(v, &around(v.origin, centres, skip), 2.5, reach)
            .hit()
    }

    fn deg(a: f64) -> f64 {
        a.to_radians()
    }

    fn view(x: f64, y: f64, heading_deg: f64) -> Viewpoint {
        let heading = wrap_angle(deg(heading_deg));
        Viewpoint {
            origin: Vec2::new(x, y),
            heading,
            direction: Vec2::from_angle(heading),
        }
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
    fn approx_atan2_is_within_its_slack_everywhere() {
        let mut worst: f64 = 0.0;
        for k in 0..20_000 {
            let a = -PI + TAU * (k as f64 + 0.5) / 20_000.0;
            for r in [0.01, 1.0, 300.0] {
                let (y, x) = (r * a.sin(), r * a.cos());
                worst = worst.max(wrap_angle(approx_atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 8.5e-5, "worst error {worst}");
        assert!(worst < ANGLE_SLACK / 10.0);
    }

    #[test]
    fn the_nearest_forward_ray_is_counted_from_the_midways() {
        let radar = dog_radar();
        let ray = |bearing_deg: f64| {
            let (right, ahead) = deg(bearing_deg).sin_cos();
            radar.nearest_forward_ray(ahead * 40.0, right * 40.0)
        };
        // Rays every 15° from −90° (ray 0) to 90° (ray 12); 0° is ray 6.
        assert_eq!(ray(0.0), 6);
        assert_eq!(ray(7.4), 6);
        assert_eq!(ray(7.6), 7);
        assert_eq!(ray(-7.6), 5);
        assert_eq!(ray(89.0), 12);
        assert_eq!(ray(-89.0), 0);
        // Just behind the side line (not culled when within a radius of it): the edge ray.
        assert_eq!(ray(96.0), 12);
        assert_eq!(ray(-96.0), 0);
        // As the nearest ray of the bearing's index, away from the midways.
        let mut rng = crate::sim::rng::Rng::new(6);
        for _ in 0..10_000 {
            let b = rng.uniform(-97.0, 97.0);
            let between = ((b + 90.0) / 15.0).rem_euclid(1.0);
            if (between - 0.5).abs() < 1e-3 {
                continue;
            }
            let (right, ahead) = deg(b).sin_cos();
            let expected = radar.nearest_ray(radar.index(deg(b)));
            assert_eq!(radar.nearest_forward_ray(ahead, right), expected, "{b}°");
        }
    }

    #[test]
    fn culling_never_changes_what_is_seen() {
        // Against a brute-force scan of every ray, for many random layouts.
        let mut rng = crate::sim::rng::Rng::new(5);
        let other = |range, fov_deg, ray_spacing_deg| {
            Radar::new(&RadarSpec {
                range,
                fov_deg,
                ray_spacing_deg,
            })
        };
        // The shipped radars, and layouts that exercise the other ways of choosing rays:
        // fine spacing, a wide partial field of view, spacing that does not divide 360°.
        for radar in [
            dog_radar(),
            sheep_radar(),
            other(100.0, 120.0, 7.0),
            other(50.0, 360.0, 10.0),
            other(100.0, 270.0, 15.0),
            other(50.0, 360.0, 25.0),
        ] {
            for _ in 0..3000 {
                let v = view(
                    rng.uniform(0.0, 600.0),
                    rng.uniform(0.0, 600.0),
                    rng.uniform(-180.0, 180.0),
                );
                let centres: Vec<Vec2> = (0..6)
                    .map(|_| {
                        v.origin + Vec2::from_angle(rng.uniform(-PI, PI)) * rng.uniform(0.0, 110.0)
                    })
                    .collect();
                let fast = see(&radar, v, &centres, None, 100.0);
                assert_eq!(
                    fast,
                    brute_force_disc(&radar, v, &centres, 2.5),
                    "{v:?} {centres:?}"
                );
                let fast = radar.nearest_wall(v, 600.0, 600.0, 100.0).hit();
                let slow = brute_force_wall(&radar, v, 600.0, 600.0);
                match (fast, slow) {
                    (Some(f), Some(s)) => {
                        assert!(
                            (f.distance - s.distance).abs() < 1e-9 && f.angle == s.angle,
                            "{v:?} {f:?} {s:?}"
                        )
                    }
                    (f, s) => assert_eq!(f, s, "{v:?}"),
                }
            }
        }
    }

    fn ray_dirs(radar: &Radar, v: Viewpoint) -> Vec<(f64, Vec2)> {
        radar
            .by_rank
            .iter()
            .map(|&k| {
                (
                    radar.rays[k].angle,
                    Vec2::from_angle(radar.rays[k].angle).rotated(v.direction.x, v.direction.y),
                )
            })
            .collect()
    }

    fn brute_force_disc(radar: &Radar, v: Viewpoint, centres: &[Vec2], r: f64) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (angle, u) in ray_dirs(radar, v) {
            for &c in centres {
                let w = c - v.origin;
                let t = if w.length() <= r {
                    0.0
                } else {
                    let (along, off) = (w.dot(u), u.cross(w));
                    if along <= 0.0 || off.abs() > r {
                        continue;
                    }
                    along - (r * r - off * off).sqrt()
                };
                if t <= radar.range && best.is_none_or(|b| t < b.distance) {
                    best = Some(Hit { distance: t, angle });
                }
            }
        }
        best
    }

    fn brute_force_wall(radar: &Radar, v: Viewpoint, w: f64, h: f64) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (angle, u) in ray_dirs(radar, v) {
            let mut t = f64::INFINITY;
            for (d, n) in [
                (w - v.origin.x, u.x),
                (-v.origin.x, u.x),
                (h - v.origin.y, u.y),
                (-v.origin.y, u.y),
            ] {
                if d / n > 0.0 || (d == 0.0 && n != 0.0 && d.signum() == n.signum()) {
                    t = t.min(d / n);
                }
            }
            if t <= radar.range && best.is_none_or(|b| t < b.distance - 1e-12) {
                best = Some(Hit { distance: t, angle });
            }
        }
        best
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

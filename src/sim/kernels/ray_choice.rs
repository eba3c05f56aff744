//! Which rays of a radar can meet an object first, so that only those are tested (each
//! then exactly): the ray closest in angle to a disc's bearing (or the two either side of
//! it, for a disc close enough to span several rays), and the two either side of a wall's
//! normal. A farther ray can only meet the object later, or miss it, so the choice never
//! changes what the radar reports; the test below holds it to a scan of every ray.
//!
//! Which rays those are is found from an approximate bearing (`math::approx_atan2`), or for
//! a far disc in a forward field of view from the signs of cross products with the
//! directions half-way between rays, which is quicker to reach than the bearing itself.
//! Discs behind a forward field of view are skipped before any of this. Which discs are
//! close or behind is decided with branches, which predict well: testing every disc on two
//! rays, or a disc behind on one, would cost more work than the mispredictions it saves.

use super::math::{approx_atan2, round};
use std::f64::consts::TAU;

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

/// How far `approx_atan2` may be off, with a wide margin (ten times its error): rays are
/// chosen with this slack, then tested exactly.
const ANGLE_SLACK: f64 = 1e-3;

#[derive(Clone, Debug)]
pub struct RayChoice {
    /// Angle of the first ray in angular order, radians, and rays per radian.
    first: f64,
    per_radian: f64,
    count: usize,
    layout: Layout,
    /// A disc whose centre is farther than its radius times √`one_ray` can only be touched
    /// by the ray nearest its bearing: it spans less than half a spacing either side, less
    /// the slack of the approximate bearing. 1 / sin²(spacing / 2 − slack), or ∞.
    one_ray: f64,
    /// For `Layout::Forward`: the directions half-way between consecutive rays, as cosines
    /// and sines of their angles (see `nearest_forward_ray`).
    midway_cos: Vec<f64>,
    midway_sin: Vec<f64>,
}

impl RayChoice {
    /// For a radar of `count` rays from `first` (radians), `spacing_deg` apart over a field
    /// of view of `fov_deg` (degrees, as a scene gives them).
    pub fn new(fov_deg: f64, spacing_deg: f64, first: f64, count: usize) -> Self {
        let spacing = spacing_deg.to_radians();
        let full_circle = fov_deg >= 360.0;
        let layout = if fov_deg <= 180.0 {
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
        RayChoice {
            first,
            per_radian: 1.0 / spacing,
            count,
            layout,
            one_ray: if margin > 0.0 {
                1.0 / margin.sin().powi(2)
            } else {
                f64::INFINITY
            },
            midway_cos: midways.iter().map(|a| a.cos()).collect(),
            midway_sin: midways.iter().map(|a| a.sin()).collect(),
        }
    }

    /// Whether every ray must be tested against every object (no layout to exploit).
    pub fn tests_every_ray(&self) -> bool {
        self.layout == Layout::Other
    }

    /// Whether a disc of `radius` whose centre is `ahead` px in front of the agent (negative
    /// behind) is out of sight: wholly behind a field of view of at most 180°.
    #[inline(always)]
    pub fn misses_behind(&self, ahead: f64, radius: f64) -> bool {
        self.layout == Layout::Forward && ahead < -radius
    }

    /// The squared centre distance beyond which a disc of squared radius `r2` can be touched
    /// by one ray at most.
    pub fn one_ray_beyond(&self, r2: f64) -> f64 {
        r2 * self.one_ray
    }

    /// The ray (its index in angular order) nearest the bearing of a disc at (`ahead`,
    /// `right`) in the agent's frame: the only one that can touch a disc beyond
    /// `one_ray_beyond`. Not for every-ray layouts.
    #[inline(always)]
    pub fn nearest_ray(&self, ahead: f64, right: f64) -> usize {
        if self.layout == Layout::Forward {
            self.nearest_forward_ray(ahead, right)
        } else {
            let [k] = self.rays_at([round(self.index(approx_atan2(right, ahead)))]);
            k
        }
    }

    /// The two rays either side of the bearing of a disc at (`ahead`, `right`): the ray
    /// closest in angle to the bearing meets a disc first (a ray farther in angle passes
    /// farther from the centre), so they hold the closest, or both closest on a tie. Not
    /// for every-ray layouts.
    #[inline(always)]
    pub fn rays_around_bearing(&self, ahead: f64, right: f64) -> [usize; 2] {
        self.bracket(self.index(approx_atan2(right, ahead)))
    }

    /// The two rays either side of a relative angle (a wall's normal, which the ray closest
    /// in angle to it crosses first). Not for every-ray layouts.
    #[inline(always)]
    pub fn rays_around(&self, angle: f64) -> [usize; 2] {
        self.bracket(self.index(angle))
    }

    /// The fractional ray index of a relative angle (a ray at each integer).
    fn index(&self, angle: f64) -> f64 {
        (angle - self.first) * self.per_radian
    }

    /// The ray nearest the bearing of a disc at (`ahead`, `right`) in a forward field of
    /// view: the number of half-way directions between rays that the disc lies clockwise
    /// of. Each test is a sign (of the cross product with that direction), independent of
    /// the others and exact but for the last bit. Right for every disc not culled as behind
    /// the agent (one so close to the side line that it is within half a ray of the edge
    /// ray), and for a disc one ray at most can touch, the last bit decides only between
    /// two rays that both miss it.
    #[inline]
    fn nearest_forward_ray(&self, ahead: f64, right: f64) -> usize {
        let sides = self.midway_cos.iter().zip(&self.midway_sin);
        sides
            .filter(|&(&c, &s)| c * right - s * ahead > 0.0)
            .count()
    }

    /// The rays either side of a fractional index: the ray below it (or at it) and the
    /// next, in angular order. Beyond a forward field of view, the nearest edge ray twice
    /// (testing a ray twice changes nothing); all round, taken round the turn. An index off
    /// by less than half a ray still brackets the ray closest to the true one, or both on
    /// a tie.
    #[inline]
    fn bracket(&self, index: f64) -> [usize; 2] {
        // The integer part, or one less at an exact integer: either brackets the closest
        // ray, as the index is off by far less than half a ray.
        let below = round(index - 0.5);
        self.rays_at([below, below + 1])
    }

    /// The rays of integer indices: the nearest edge ray beyond a forward field of view,
    /// taken round the turn all round. Indices come from bearings within ±π of the first
    /// ray (at 0 all round), so at most one turn is undone.
    #[inline]
    fn rays_at<const N: usize>(&self, ks: [i64; N]) -> [usize; N] {
        let n = self.count as i64;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::geometry::Vec2;
    use crate::sim::radar::{Hit, Radar, Viewpoint};
    use crate::sim::scene::RadarSpec;
    use crate::sim::test_support::{neighbours_of, view};
    use std::f64::consts::PI;

    fn dog_spec() -> RadarSpec {
        RadarSpec {
            range: 100.0,
            fov_deg: 180.0,
            ray_spacing_deg: 15.0,
        }
    }

    fn dog_choice() -> RayChoice {
        let spec = dog_spec();
        RayChoice::new(spec.fov_deg, spec.ray_spacing_deg, -PI / 2.0, 13)
    }

    fn deg(a: f64) -> f64 {
        a.to_radians()
    }

    fn see(radar: &Radar, v: Viewpoint, centres: &[Vec2], reach: f64) -> Option<Hit> {
        let near = neighbours_of(v.origin, centres, None);
        radar.nearest_disc(v, &near, 2.5, reach).hit()
    }

    #[test]
    fn the_nearest_forward_ray_is_counted_from_the_midways() {
        let radar = dog_choice();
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
            let [expected] = radar.rays_at([round(radar.index(deg(b)))]);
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
            other(100.0, 180.0, 15.0),
            other(50.0, 360.0, 15.0),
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
                let fast = see(&radar, v, &centres, 100.0);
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

    /// Every ray's angle and direction, in tie-break order.
    fn ray_dirs(radar: &Radar, v: Viewpoint) -> Vec<(f64, Vec2)> {
        let mut angles: Vec<f64> = radar.ray_angles().collect();
        angles.sort_by(|a, b| {
            a.abs()
                .total_cmp(&b.abs())
                .then((*a > 0.0).cmp(&(*b > 0.0)))
        });
        angles
            .into_iter()
            .map(|a| (a, Vec2::from_angle(a).rotated(v.direction.x, v.direction.y)))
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
                if t <= radar.range() && best.is_none_or(|b| t < b.distance) {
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
            if t <= radar.range() && best.is_none_or(|b| t < b.distance - 1e-12) {
                best = Some(Hit { distance: t, angle });
            }
        }
        best
    }
}

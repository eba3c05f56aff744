//! The nearest hit so far of a radar's scan, kept and chosen with masks: whether a ray
//! hits, and whether a hit beats the nearest so far, is data no branch predictor can learn,
//! so every choice is made with `branchless` masks rather than branches, and the three
//! numbers stay where masks choose (a vector register on x86_64) between offers.
//!
//! Its rule is the radar's (docs/MODEL.md §4): a hit replaces the nearest so far when it is
//! nearer, or as near on a ray of better rank. The radar's tests and the differential tests
//! against `sim::reference` hold it to that.

use super::branchless::{Mask, Num, le};
use super::vec2::Vec2;

/// One ray: its angle relative to the heading (radians), that angle's cosine and sine,
/// and its tie-break rank (0 is the preferred ray; a float, so that ranks are compared
/// with masks as distances are).
#[derive(Clone, Debug)]
pub struct Ray {
    pub angle: f64,
    pub cos: f64,
    pub sin: f64,
    pub rank: f64,
}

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

/// The nearest hit so far: its distance, its ray's rank and its ray's angle, or ∞, −1 and 0
/// for none, which a miss (at ∞) does not replace.
#[derive(Clone, Copy)]
pub struct NearestHit {
    distance: Num,
    rank: Num,
    angle: Num,
}

impl NearestHit {
    #[inline(always)]
    pub fn none() -> NearestHit {
        NearestHit {
            distance: Num::new(f64::INFINITY),
            rank: Num::new(-1.0),
            angle: Num::new(0.0),
        }
    }

    /// Keeps a hit at `distance` (∞ for a miss) on `ray` if it beats the nearest so far:
    /// nearer, or as near on a ray of better rank.
    #[inline]
    pub fn offer(&mut self, distance: Num, ray: &Ray) {
        let rank = Num::new(ray.rank);
        let nearer = distance.lt(self.distance);
        let better = nearer | (distance.eq(self.distance) & rank.lt(self.rank));
        self.distance = better.choose(distance, self.distance);
        self.rank = better.choose(rank, self.rank);
        self.angle = better.choose(Num::new(ray.angle), self.angle);
    }

    /// Offers the hit of `ray` of an agent heading along the unit vector `h`: `hit` gives,
    /// from the ray's direction, the distance along it and whether the ray meets the object
    /// ahead; a hit counts within `reach`.
    #[inline(always)]
    pub fn offer_ray(&mut self, ray: &Ray, h: Vec2, reach: f64, hit: impl Fn(Vec2) -> (f64, Mask)) {
        let (t, ahead) = hit(h.rotated(ray.cos, ray.sin));
        let t = (ahead & le(t, reach)).choose(Num::new(t), Num::new(f64::INFINITY));
        self.offer(t, ray);
    }

    pub fn sighting(self) -> Sighting {
        Sighting {
            distance: self.distance.get(),
            angle: self.angle.get(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ray(angle: f64, rank: f64) -> Ray {
        Ray {
            angle,
            cos: angle.cos(),
            sin: angle.sin(),
            rank,
        }
    }

    #[test]
    fn the_nearest_hit_wins_and_ties_go_to_the_better_rank() {
        // Against the plain rule, over offers in every order.
        let rays = [
            ray(0.0, 0.0),
            ray(-0.25, 1.0),
            ray(0.25, 2.0),
            ray(-0.5, 3.0),
        ];
        let offers = [
            (5.0, 2),
            (3.0, 1),
            (f64::INFINITY, 0),
            (3.0, 3),
            (3.0, 2),
            (7.0, 0),
        ];
        for start in 0..offers.len() {
            let mut fast = NearestHit::none();
            let mut plain: Option<(f64, f64, f64)> = None;
            for k in 0..offers.len() {
                let (d, r) = offers[(start + k) % offers.len()];
                fast.offer(Num::new(d), &rays[r]);
                let better = d < f64::INFINITY
                    && plain.is_none_or(|(pd, pr, _)| d < pd || (d == pd && rays[r].rank < pr));
                if better {
                    plain = Some((d, rays[r].rank, rays[r].angle));
                }
            }
            let s = fast.sighting();
            assert_eq!(
                s.hit().map(|h| (h.distance, h.angle)),
                plain.map(|p| (p.0, p.2))
            );
        }
        assert_eq!(NearestHit::none().sighting(), Sighting::NONE);
    }
}

//! The sums of a step's behaviour sample (docs/MODEL.md §7), four dogs at a time: the same
//! additions in the same order as a plain loop over the dogs (their twins, in the tests),
//! the square roots and pen distances taken in lanes.

use super::lanes::{F4, LANES};
use crate::sim::geometry::Vec2;
use crate::sim::simulator::Simulator;

impl Simulator {
    /// Σ `pen_edge_distance` over the dogs at `dogs`, in order, from −0 as `Iterator::sum`
    /// adds.
    #[inline(always)]
    pub(crate) fn pen_edge_distance_sum(&self, dogs: &[Vec2]) -> f64 {
        let c = self.pen_centre;
        let mut pen = -0.0;
        for group in dogs.chunks(LANES) {
            let at = |l: usize| group[l.min(group.len() - 1)];
            let edge = self.pen_edge_distances(
                F4::from_fn(|l| at(l).x - c.x),
                F4::from_fn(|l| at(l).y - c.y),
            );
            for &e in &edge.0[..group.len()] {
                pen += e;
            }
        }
        pen
    }
}

/// Σ √dᵢ in order, as `Iterator::sum` adds (from −0), the roots taken four at a time.
#[inline(always)]
pub fn sum_of_roots(d2: &[f64]) -> f64 {
    let mut sum = -0.0;
    for group in d2.chunks(LANES) {
        let roots = F4::from_fn(|l| group[l.min(group.len() - 1)]).sqrt();
        for &r in &roots.0[..group.len()] {
            sum += r;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::rng::Rng;
    use crate::sim::test_support::easy_scene;

    #[test]
    fn sums_in_lanes_are_the_plain_sums_to_the_last_bit() {
        let sim = Simulator::new(&easy_scene());
        let mut rng = Rng::new(17);
        for n in [1, 3, 4, 5, 20] {
            let dogs: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.uniform(2.5, 597.5), rng.uniform(2.5, 597.5)))
                .collect();
            let plain = dogs.iter().fold(-0.0, |s, &p| s + sim.pen_edge_distance(p));
            assert_eq!(
                sim.pen_edge_distance_sum(&dogs).to_bits(),
                plain.to_bits(),
                "{n}"
            );
            let d2: Vec<f64> = dogs.iter().map(|p| p.length_squared()).collect();
            let plain = d2.iter().fold(-0.0, |s: f64, d| s + d.sqrt());
            assert_eq!(sum_of_roots(&d2).to_bits(), plain.to_bits(), "{n}");
        }
    }
}

//! The sums of a step's behaviour sample (docs/MODEL.md §7), four dogs at a time: the same
//! additions in the same order as a plain loop over the dogs (its twin, in the tests), the
//! square roots taken in lanes.

use super::lanes::{F4, LANES};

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

    #[test]
    fn sums_of_roots_in_lanes_are_the_plain_sums_to_the_last_bit() {
        let mut rng = Rng::new(17);
        for n in [1, 3, 4, 5, 20] {
            let d2: Vec<f64> = (0..n).map(|_| rng.uniform(0.0, 4e5)).collect();
            let plain = d2.iter().fold(-0.0, |s: f64, d| s + d.sqrt());
            assert_eq!(sum_of_roots(&d2).to_bits(), plain.to_bits(), "{n}");
        }
    }
}

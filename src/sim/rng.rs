//! The model's only source of randomness (docs/MODEL.md §8).
//!
//! Owned here rather than taken from a crate so that a run stays a pure function of its
//! seed forever: a dependency upgrade can never change which start positions or which
//! mutations a seed gives. Seeds are mixed with SplitMix64; streams are xoshiro256++.

/// SplitMix64's finaliser: a bijective, well-avalanching mix of 64 bits.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A seed derived from a parent seed and a sequence of numbers (a path of generation,
/// individual, trial…): distinct paths give unrelated seeds.
pub fn derive_seed(parent: u64, path: &[u64]) -> u64 {
    path.iter().fold(mix(parent), |h, &n| mix(h ^ mix(n)))
}

/// xoshiro256++ (Blackman & Vigna), seeded through SplitMix64. Its state is plain data,
/// saved in checkpoints so that a resumed run draws what it would have drawn.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    pub fn new(seed: u64) -> Self {
        let mut z = seed;
        let mut next = || {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            mix(z.wrapping_sub(0x9E37_79B9_7F4A_7C15))
        };
        Rng {
            s: [next(), next(), next(), next()],
        }
    }

    /// Whether the state is all zeros: xoshiro never reaches it from a seed, and once
    /// there draws only zeros.
    pub fn is_degenerate(&self) -> bool {
        self.s == [0; 4]
    }

    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = (s[0].wrapping_add(s[3])).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1), 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [low, high).
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.unit()
    }

    /// Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject). `n` must be > 0.
    pub fn below(&mut self, n: u64) -> u64 {
        debug_assert!(n > 0);
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = (self.next_u64() as u128) * (n as u128);
            if (m as u64) >= threshold {
                return (m >> 64) as u64;
            }
        }
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    /// A standard normal draw (Box–Muller; one of the pair is used, so every draw
    /// consumes exactly two uniforms and streams stay easy to reason about), with the
    /// library's ln and cos.
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = self.normal_uniforms();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Two independent standard normal draws from the same two uniforms (Box–Muller's
    /// pair): √(−2 ln u₁) · (cos 2πu₂, sin 2πu₂), with the library's ln, cos and sin.
    /// Sensor noise draws its normals this way (`kernels::gaussian` computes the same).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let (u1, u2) = self.normal_uniforms();
        let radius = (-2.0 * u1.ln()).sqrt();
        let (sin, cos) = (std::f64::consts::TAU * u2).sin_cos();
        (radius * cos, radius * sin)
    }

    /// The two uniforms of a normal draw: u₁ = 1 − unit() in (0, 1], where ln is finite,
    /// then u₂ = unit().
    pub fn normal_uniforms(&mut self) -> (f64, f64) {
        let u1 = 1.0 - self.unit();
        (u1, self.unit())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_other_seed_other_stream() {
        let a: Vec<u64> = (0..4)
            .scan(Rng::new(7), |r, _| Some(r.next_u64()))
            .collect();
        let b: Vec<u64> = (0..4)
            .scan(Rng::new(7), |r, _| Some(r.next_u64()))
            .collect();
        let c: Vec<u64> = (0..4)
            .scan(Rng::new(8), |r, _| Some(r.next_u64()))
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn derived_seeds_depend_on_every_part_of_the_path() {
        let base = derive_seed(1, &[2, 3, 4]);
        assert_ne!(base, derive_seed(1, &[2, 3, 5]));
        assert_ne!(base, derive_seed(1, &[3, 2, 4]));
        assert_ne!(base, derive_seed(2, &[2, 3, 4]));
        assert_eq!(base, derive_seed(1, &[2, 3, 4]));
    }

    #[test]
    fn below_stays_in_range_and_covers_it() {
        let mut rng = Rng::new(3);
        let mut seen = [0u32; 7];
        for _ in 0..7000 {
            seen[rng.below(7) as usize] += 1;
        }
        assert!(seen.iter().all(|&n| (800..1200).contains(&n)), "{seen:?}");
    }

    #[test]
    fn unit_and_normal_have_the_right_moments() {
        let mut rng = Rng::new(11);
        let n = 200_000;
        let (mut su, mut sn, mut sn2) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let u = rng.unit();
            assert!((0.0..1.0).contains(&u));
            su += u;
            let z = rng.normal();
            sn += z;
            sn2 += z * z;
        }
        let n = n as f64;
        assert!((su / n - 0.5).abs() < 0.005);
        assert!((sn / n).abs() < 0.01);
        assert!((sn2 / n - 1.0).abs() < 0.01);
    }

    #[test]
    fn a_normal_pair_is_two_uncorrelated_standard_normals_from_two_uniforms() {
        let (mut rng, mut uniforms) = (Rng::new(12), Rng::new(12));
        let n = 200_000;
        let (mut s, mut s2, mut sxy) = ([0.0; 2], [0.0; 2], 0.0);
        for _ in 0..n {
            let (x, y) = rng.normal_pair();
            let (u1, u2) = uniforms.normal_uniforms();
            let radius = (-2.0 * u1.ln()).sqrt();
            let (sin, cos) = (std::f64::consts::TAU * u2).sin_cos();
            assert_eq!((x, y), (radius * cos, radius * sin));
            for (k, z) in [x, y].into_iter().enumerate() {
                s[k] += z;
                s2[k] += z * z;
            }
            sxy += x * y;
        }
        let n = n as f64;
        // Standard errors: 1/√n ≈ 0.0022 for the means and the cross moment, √(2/n) for
        // the second moments; the bounds are about 4.5 of them.
        for k in 0..2 {
            assert!((s[k] / n).abs() < 0.01, "mean {}", s[k] / n);
            assert!((s2[k] / n - 1.0).abs() < 0.015, "variance {}", s2[k] / n);
        }
        assert!((sxy / n).abs() < 0.01, "correlation {}", sxy / n);
    }
}

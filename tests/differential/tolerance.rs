//! How far each quantity of the fast code may be from the reference's, derived from how
//! each code rounds; and the worst error seen of each, as a fraction of its tolerance.

use sheepdog::sim::Scene;
use sheepdog::sim::baseline::Baseline;
use sheepdog::sim::geometry::Vec2;
use sheepdog::sim::network::{HIDDEN, INPUTS, Weights};
use sheepdog::sim::reference::{self, Agent};

// Tolerances. Both codes round every operation to within 2⁻⁵³ relative, on coordinates
// below 10³ px, but for the fast code's networks (f32: `network_tolerance`); the fast
// sin/cos and atan2 are within 2.3e-16 and 4.5e-16 of the library's (their own tests hold
// them to it), and the fast code keeps each heading's unit vector from its sin/cos where
// the reference takes the library's. So ray directions differ by a few 1e-16, and any
// point along a ray or offset between agents, 10³ px at most, by less than:
pub const OFFSET: f64 = 1e-12;
/// A ray's angle: the reference computes it from degrees, the fast code by adding
/// radians; a heading differs by the rounding of a sum of angles below 4π.
pub const ANGLE: f64 = 1e-14;

/// A hit on a disc of radius `r` is along − √(r² − off²): at a ray that grazes the disc,
/// the root turns an error δ of `off` into up to √(2rδ). Walls: gap / cos θ with
/// cos θ ≥ gap / range, off by OFFSET · range / gap at most, far less.
pub fn distance_tolerance(scene: &Scene) -> f64 {
    OFFSET + (2.0 * scene.body_radius * OFFSET).sqrt()
}

/// The bearing of a point `d` px away: the offsets' error turned into an angle.
pub fn bearing_tolerance(d: f64) -> f64 {
    ANGLE + OFFSET / d.max(1e-3)
}

/// How far each network output may move when each input i moves by at most `dx[i]`, for
/// inputs `x`: tanh is 1-Lipschitz, so hidden node h moves by Σᵢ |w₁[h, i]| dxᵢ, output o by
/// Σₕ |w₂[o, h]| times that. The fast network computes in f32 besides (docs/MODEL.md §13),
/// with u = 2⁻²⁴: rounding each weight and input to f32 and then their product moves a term
/// by 3u of its size, and each addition rounds by u of the partial sum, which is at most
/// the sum of the terms' sizes. So a hidden sum of 9 terms is off by 12u·Σᵢ |w₁xᵢ| more, an
/// output's of 10 terms (its hidden values already f32, each at most 1) by
/// 12u·Σₕ |w₂[o, h]|; and each layer's tanh by up to 3.6e-7.
pub fn network_tolerance(w: &Weights, x: &[f64; INPUTS], dx: &[f64; INPUTS]) -> [f64; 2] {
    const TANH: f64 = 3.6e-7;
    const ROUNDING: f64 = 12.0 / (1u64 << 24) as f64;
    let hidden: Vec<f64> = (0..HIDDEN)
        .map(|h| {
            (0..INPUTS)
                .map(|i| {
                    let wi = w[INPUTS * h + i].abs();
                    wi * dx[i] + ROUNDING * wi * (x[i].abs() + dx[i])
                })
                .sum::<f64>()
                + TANH
        })
        .collect();
    std::array::from_fn(|o| {
        (0..HIDDEN)
            .map(|h| {
                let wh = w[HIDDEN * INPUTS + HIDDEN * o + h].abs();
                wh * hidden[h] + ROUNDING * wh
            })
            .sum::<f64>()
            + TANH
    })
}

/// The worst error seen of each quantity, as a fraction of its tolerance.
#[derive(Default)]
pub struct Worst(pub Vec<(&'static str, f64)>);

impl Worst {
    pub fn check(&mut self, what: &'static str, fast: f64, slow: f64, tolerance: f64, case: &str) {
        let error = (fast - slow).abs();
        assert!(
            error <= tolerance,
            "{case}: {what}: fast {fast:?}, reference {slow:?}, off by {error:e} > {tolerance:e}"
        );
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some((_, worst)) => *worst = worst.max(error / tolerance),
            None => self.0.push((what, error / tolerance)),
        }
    }

    /// An agent's place and heading after a move, within [position, heading] tolerances.
    pub fn pose(
        &mut self,
        what: [&'static str; 2],
        (p, heading): (Vec2, f64),
        expected: &Agent,
        [at, towards]: [f64; 2],
        case: &str,
    ) {
        self.check(what[0], p.x, expected.position.x, at, case);
        self.check(what[0], p.y, expected.position.y, at, case);
        self.angle(what[1], heading, expected.heading, towards, case);
    }

    pub fn angle(&mut self, what: &'static str, fast: f64, slow: f64, tolerance: f64, case: &str) {
        // Angles near ±π are the same angle: compare the wrapped difference.
        let d = reference::wrap(fast - slow);
        self.check(what, d, 0.0, tolerance, case);
    }
}

/// How far a baseline's speed and turn may move when its inputs move by `dx`: the
/// herder's turn is Lipschitz in the angles it reads (gain × weight each); Strömbom's
/// dogs read positions, which both codes hold exactly, so only the rounding of the
/// flock's centre, its geometry and an atan2 remain.
pub fn baseline_tolerance(baseline: &Baseline, dx: &[f64; INPUTS], scene: &Scene) -> (f64, f64) {
    let max_turn = scene.dogs.max_turn_deg.to_radians();
    match baseline {
        Baseline::Herder(h) => (
            1e-12,
            h.gain * (h.sheep_weight.abs() * dx[6] + h.pen_weight.abs() * dx[8]) * max_turn + 1e-12,
        ),
        Baseline::Strombom(_) => (1e-9, 1e-9),
    }
}

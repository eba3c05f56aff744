//! The dog's evolved controller (docs/MODEL.md §5): a fully connected 9 → 10 → 2 network with
//! tanh on both layers and no bias but input 0.

use super::lanes::{F4, LANES, Real};
use super::tanh_table::TANH_SIXTEENTHS;

pub const INPUTS: usize = 9;
pub const HIDDEN: usize = 10;
pub const OUTPUTS: usize = 2;
/// Genes of one dog's controller: `W1` (hidden-major) then `W2` (output-major).
pub const GENES: usize = HIDDEN * INPUTS + OUTPUTS * HIDDEN;

/// The 110 weights of one dog's network, each in [−1, 1].
pub type Weights = [f64; GENES];

/// Weights uniform in [−1, 1], drawn in gene order.
pub fn random_weights(rng: &mut super::rng::Rng) -> Weights {
    std::array::from_fn(|_| rng.uniform(-1.0, 1.0))
}

/// The network's two outputs, each in [−1, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs {
    /// Fraction of the max speed, forward when positive.
    pub speed: f64,
    /// Fraction of the max turn, clockwise when positive.
    pub turn: f64,
}

/// A controller ready to run: the weights of docs/MODEL.md's layout (genes 9h..9h+8 feed
/// hidden node h; genes 90+10o..90+10o+9 feed output o), stored input-major so that each
/// input adds to all hidden sums in one contiguous sweep. Each sum still adds its terms in
/// input order.
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    to_hidden: [[f64; HIDDEN]; INPUTS],
    to_output: [[f64; OUTPUTS]; HIDDEN],
}

impl Network {
    pub fn new(weights: &Weights) -> Self {
        let mut to_hidden = [[0.0; HIDDEN]; INPUTS];
        let mut to_output = [[0.0; OUTPUTS]; HIDDEN];
        for h in 0..HIDDEN {
            for i in 0..INPUTS {
                to_hidden[i][h] = weights[INPUTS * h + i];
            }
            for o in 0..OUTPUTS {
                to_output[h][o] = weights[HIDDEN * INPUTS + HIDDEN * o + h];
            }
        }
        Network {
            to_hidden,
            to_output,
        }
    }

    pub fn forward(&self, inputs: &[f64; INPUTS]) -> Outputs {
        let [speed, turn] = forward(&self.to_hidden, &self.to_output, inputs);
        Outputs { speed, turn }
    }
}

/// Four networks side by side, lane l of every weight belonging to network l: four dogs'
/// controllers run at once, one vector instruction doing the same step of all four. The
/// forward pass is the one `Network::forward` runs, on lanes, so each lane's outputs are
/// its network's to the last bit.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkLanes {
    to_hidden: [[F4; HIDDEN]; INPUTS],
    to_output: [[F4; OUTPUTS]; HIDDEN],
}

/// The inputs of four dogs, input-major: `[i].0[l]` is input i of the dog in lane l.
pub type InputLanes = [F4; INPUTS];

impl NetworkLanes {
    pub fn new(networks: [&Network; LANES]) -> Self {
        NetworkLanes {
            to_hidden: std::array::from_fn(|i| {
                std::array::from_fn(|h| F4::from_fn(|l| networks[l].to_hidden[i][h]))
            }),
            to_output: std::array::from_fn(|h| {
                std::array::from_fn(|o| F4::from_fn(|l| networks[l].to_output[h][o]))
            }),
        }
    }

    /// The four networks' outputs: speeds, then turns, lane by lane.
    #[inline(always)]
    pub fn forward(&self, inputs: &InputLanes) -> [F4; OUTPUTS] {
        forward(&self.to_hidden, &self.to_output, inputs)
    }
}

/// The forward pass of one network (`f64`) or of four side by side (`F4`): each sum adds
/// its terms in input (or hidden node) order, from 0.
#[inline(always)]
fn forward<T: Real>(
    to_hidden: &[[T; HIDDEN]; INPUTS],
    to_output: &[[T; OUTPUTS]; HIDDEN],
    inputs: &[T; INPUTS],
) -> [T; OUTPUTS] {
    let mut hidden = [T::splat(0.0); HIDDEN];
    for (row, &x) in to_hidden.iter().zip(inputs) {
        for (sum, &w) in hidden.iter_mut().zip(row) {
            *sum = *sum + w * x;
        }
    }
    // Loops rather than `map`, whose closure may not be inlined into an AVX2 caller.
    for h in hidden.iter_mut() {
        *h = tanh(*h);
    }
    let mut out = [T::splat(0.0); OUTPUTS];
    for (row, &y) in to_output.iter().zip(&hidden) {
        for (sum, &w) in out.iter_mut().zip(row) {
            *sum = *sum + w * y;
        }
    }
    for o in out.iter_mut() {
        *o = tanh(*o);
    }
    out
}

/// tanh, of one f64 or of each of four lanes (`Real`), within 2.3e-16 of the libm function
/// everywhere, and within 7e-16 of it relative to its value (so also near 0, unlike
/// 1 − 2/(e²ˣ + 1)).
///
/// 12 of these per dog per step were most of the network's cost through libm's `exp`. This
/// one has no call and no branch: with a = |x| rounded to a sixteenth and b = |x| − a
/// (|b| ≤ 1/32), tanh|x| = tanh a + tanh b · sech²a / (1 + tanh a · tanh b), where tanh a
/// and sech²a come from a table and tanh b from a short series. The correction term is
/// small, so its rounding is negligible next to that of the table entry: the result is
/// within about half an ulp plus the final rounding.
#[inline(always)]
pub fn tanh<T: Real>(x: T) -> T {
    let k = T::splat;
    // Beyond 20, tanh rounds to 1 (the table's last entries are 1 and their sech² 0).
    let y = x.abs();
    let y = T::select(y.lt(k(TANH_CAP)), y, k(TANH_CAP));
    // 16·y rounded to the nearest integer j by adding 1.5·2⁵², which leaves j in the low
    // bits of the sum.
    let shifted = y * k(16.0) + k(ROUND_SHIFT);
    // Exact: a = j/16 is within a factor 2 of y whenever j > 0.
    let b = y - (shifted - k(ROUND_SHIFT)) * k(1.0 / 16.0);
    // tanh b by its series to b⁹ (the next term is below 3e-19), in Estrin's order for a
    // short dependency chain.
    let b2 = b * b;
    let b4 = b2 * b2;
    let tanh_b = b + b
        * b2
        * ((k(-1.0 / 3.0) + b2 * k(2.0 / 15.0)) + b4 * (k(-17.0 / 315.0) + b2 * k(62.0 / 2835.0)));
    let [tanh_a, sech2_a] = shifted.lookup(0x1ff, &TANH_TABLE);
    (tanh_a + tanh_b * sech2_a / (k(1.0) + tanh_a * tanh_b)).copysign(x)
}

const TANH_CAP: f64 = 20.0;
/// 1.5·2⁵²: adding it to a number of magnitude below 2⁵¹ rounds it to an integer.
const ROUND_SHIFT: f64 = 6755399441055744.0;

/// [tanh(j/16), sech²(j/16)] for j = 0..=320, sech² as (1 − tanh)(1 + tanh); then [1, 0]
/// up to 511, so that any 9-bit index is in bounds and the lookup needs no check.
const TANH_TABLE: [[f64; 2]; 512] = {
    let mut table = [[1.0, 0.0]; 512];
    let mut j = 0;
    while j < 321 {
        let t = TANH_SIXTEENTHS[j];
        table[j] = [t, (1.0 - t) * (1.0 + t)];
        j += 1;
    }
    table
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Inputs that tell every position apart.
    const X: [f64; INPUTS] = [1.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];

    fn forward(weights: &Weights, inputs: &[f64; INPUTS]) -> Outputs {
        Network::new(weights).forward(inputs)
    }

    #[test]
    fn tanh_matches_the_library_function() {
        let mut worst: f64 = 0.0;
        for k in -40_000..=40_000 {
            let x = k as f64 * 5e-4;
            worst = worst.max((tanh(x) - x.tanh()).abs());
        }
        assert!(worst <= 3e-16, "worst absolute error {worst}");
        let mut rng = crate::sim::rng::Rng::new(8);
        let mut worst_relative: f64 = 0.0;
        for _ in 0..200_000 {
            let x = rng.uniform(-1.0, 1.0) * 10f64.powf(rng.uniform(-8.0, 1.4));
            worst_relative = worst_relative.max(((tanh(x) - x.tanh()) / x.tanh()).abs());
        }
        assert!(
            worst_relative <= 7e-16,
            "worst relative error {worst_relative}"
        );
        assert_eq!(tanh(0.0), 0.0);
        assert_eq!(tanh(800.0), 1.0);
        assert_eq!(tanh(-800.0), -1.0);
    }

    #[test]
    fn four_lanes_give_exactly_what_each_network_gives_alone() {
        let mut rng = crate::sim::rng::Rng::new(9);
        let networks: Vec<Network> = (0..LANES)
            .map(|_| Network::new(&random_weights(&mut rng)))
            .collect();
        // Inputs over the whole range, with large sums (tanh saturating) and exact zeros.
        let inputs: Vec<[f64; INPUTS]> = (0..LANES)
            .map(|l| {
                std::array::from_fn(|i| match (i, l) {
                    (0, _) => 1.0,
                    (_, 3) => 0.0,
                    _ => rng.uniform(-1.0, 1.0) * if l == 2 { 40.0 } else { 1.0 },
                })
            })
            .collect();
        let lanes = NetworkLanes::new(std::array::from_fn(|l| &networks[l]));
        let x: InputLanes = std::array::from_fn(|i| F4::from_fn(|l| inputs[l][i]));
        let [speed, turn] = lanes.forward(&x);
        for l in 0..LANES {
            let alone = networks[l].forward(&inputs[l]);
            assert_eq!(speed.0[l].to_bits(), alone.speed.to_bits(), "lane {l}");
            assert_eq!(turn.0[l].to_bits(), alone.turn.to_bits(), "lane {l}");
        }
    }

    #[test]
    fn tanh_of_lanes_is_tanh_of_each_lane_alone() {
        let mut rng = crate::sim::rng::Rng::new(10);
        for _ in 0..20_000 {
            let x = F4(std::array::from_fn(|_| {
                rng.uniform(-1.0, 1.0) * 10f64.powf(rng.uniform(-6.0, 2.0))
            }));
            let t = tanh(x);
            for l in 0..LANES {
                assert_eq!(
                    t.0[l].to_bits(),
                    tanh::<f64>(x.0[l]).to_bits(),
                    "{}",
                    x.0[l]
                );
            }
        }
        let edge = tanh(F4([0.0, -0.0, 800.0, -20.0]));
        assert_eq!(
            edge.0.map(f64::to_bits),
            [0.0, -0.0, 1.0, -1.0].map(f64::to_bits)
        );
    }

    #[test]
    fn zero_weights_give_zero_outputs() {
        let out = forward(&[0.0; GENES], &X);
        assert_eq!(
            out,
            Outputs {
                speed: 0.0,
                turn: 0.0
            }
        );
    }

    #[test]
    fn each_input_reaches_its_hidden_node_and_each_hidden_node_its_output() {
        for h in 0..HIDDEN {
            for i in 0..INPUTS {
                for o in 0..OUTPUTS {
                    let mut w = [0.0; GENES];
                    w[INPUTS * h + i] = 0.5;
                    w[HIDDEN * INPUTS + HIDDEN * o + h] = -0.75;
                    let out = forward(&w, &X);
                    let expected = tanh(-0.75 * tanh(0.5 * X[i]));
                    let (hit, other) = if o == 0 {
                        (out.speed, out.turn)
                    } else {
                        (out.turn, out.speed)
                    };
                    assert!((hit - expected).abs() < 1e-15, "h{h} i{i} o{o}");
                    assert_eq!(other, 0.0, "h{h} i{i} o{o}");
                }
            }
        }
    }

    #[test]
    fn a_hand_computed_two_node_case() {
        // Hidden 0 sums bias and input 5 (nearest-sheep distance); output 1 reads hidden 0
        // and hidden 3 (which reads input 8, the pen angle).
        let mut w = [0.0; GENES];
        w[0] = 0.2;
        w[5] = -0.4;
        w[3 * INPUTS + 8] = 1.0;
        w[90 + 10] = 0.6;
        w[90 + 13] = -0.3;
        let h0 = tanh(0.2 * 1.0 - 0.4 * 0.5); // 0
        let h3 = tanh(0.8);
        let out = forward(&w, &X);
        assert_eq!(out.speed, 0.0);
        assert!((out.turn - tanh(0.6 * h0 - 0.3 * h3)).abs() < 1e-15);
        assert!((out.turn - (-0.3 * 0.8f64.tanh()).tanh()).abs() < 1e-15);
    }
}

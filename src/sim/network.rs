//! The dog's evolved controller (docs/MODEL.md §5): a fully connected 9 → 10 → 2 network with
//! tanh on both layers and no bias but input 0, computed in f32; and eight networks side by
//! side in vector lanes (`NetworkLanes`), which run the same forward pass for eight dogs at
//! once.

use super::kernels::lanes::F4;
use super::kernels::single_lanes::{F32x8, SINGLE_LANES, Single};
use super::kernels::tanh_single::tanh;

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
/// hidden node h; genes 90+10o..90+10o+9 feed output o) rounded to f32, stored input-major
/// so that each input adds to all hidden sums in one contiguous sweep. Each sum still adds
/// its terms in input order.
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    pub(super) to_hidden: [[f32; HIDDEN]; INPUTS],
    pub(super) to_output: [[f32; OUTPUTS]; HIDDEN],
}

impl Network {
    pub fn new(weights: &Weights) -> Self {
        let mut to_hidden = [[0.0; HIDDEN]; INPUTS];
        let mut to_output = [[0.0; OUTPUTS]; HIDDEN];
        for h in 0..HIDDEN {
            for i in 0..INPUTS {
                to_hidden[i][h] = weights[INPUTS * h + i] as f32;
            }
            for o in 0..OUTPUTS {
                to_output[h][o] = weights[HIDDEN * INPUTS + HIDDEN * o + h] as f32;
            }
        }
        Network {
            to_hidden,
            to_output,
        }
    }

    /// The outputs for `inputs`, each rounded to f32 first.
    pub fn forward(&self, inputs: &[f64; INPUTS]) -> Outputs {
        let x = inputs.map(|x| x as f32);
        let [speed, turn] = forward(&self.to_hidden, &self.to_output, &x);
        Outputs {
            speed: speed as f64,
            turn: turn as f64,
        }
    }
}

/// Eight networks side by side, lane l of every weight belonging to network l: eight dogs'
/// controllers run at once, one vector instruction doing the same step of all eight. The
/// forward pass is the one `Network::forward` runs, on lanes, so each lane's outputs are
/// its network's to the last bit.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkLanes {
    to_hidden: [[F32x8; HIDDEN]; INPUTS],
    to_output: [[F32x8; OUTPUTS]; HIDDEN],
}

/// The inputs of four dogs, input-major: `[i].0[l]` is input i of the dog in lane l. The
/// dogs' sensors fill them four dogs at a time in f64; a network group takes two.
pub type InputLanes = [F4; INPUTS];

impl NetworkLanes {
    pub fn new(networks: [&Network; SINGLE_LANES]) -> Self {
        NetworkLanes {
            to_hidden: std::array::from_fn(|i| {
                std::array::from_fn(|h| F32x8::from_fn(|l| networks[l].to_hidden[i][h]))
            }),
            to_output: std::array::from_fn(|h| {
                std::array::from_fn(|o| F32x8::from_fn(|l| networks[l].to_output[h][o]))
            }),
        }
    }

    /// The eight networks' outputs (speeds, then turns, lane by lane) for the inputs of
    /// the dogs of `low` in lanes 0–3 and of `high` in lanes 4–7, each rounded to f32.
    #[inline(always)]
    pub fn forward(&self, low: &InputLanes, high: &InputLanes) -> [F32x8; OUTPUTS] {
        // Loops rather than `from_fn`, whose closure may not be inlined into an AVX2 caller.
        let half = SINGLE_LANES / 2;
        let mut x = [F32x8::splat(0.0); INPUTS];
        for (i, x) in x.iter_mut().enumerate() {
            for l in 0..half {
                x.0[l] = low[i].0[l] as f32;
                x.0[half + l] = high[i].0[l] as f32;
            }
        }
        forward(&self.to_hidden, &self.to_output, &x)
    }
}

/// The forward pass of one network (`f32`) or of eight side by side (`F32x8`): each sum
/// adds its terms in input (or hidden node) order, from 0.
#[inline(always)]
pub(super) fn forward<T: Single>(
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Inputs that tell every position apart.
    const X: [f64; INPUTS] = [1.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];

    fn forward(weights: &Weights, inputs: &[f64; INPUTS]) -> Outputs {
        Network::new(weights).forward(inputs)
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
                    // One term per sum: adding it to 0 leaves the rounded product.
                    let expected = tanh(-0.75 * tanh(0.5 * X[i] as f32)) as f64;
                    let (hit, other) = if o == 0 {
                        (out.speed, out.turn)
                    } else {
                        (out.turn, out.speed)
                    };
                    assert_eq!(hit, expected, "h{h} i{i} o{o}");
                    let exact = (-0.75 * (0.5 * X[i]).tanh()).tanh();
                    assert!((hit - exact).abs() < 1e-6, "h{h} i{i} o{o}");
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
        // In f32, −0.4 · 0.5 is exactly −0.2, so hidden 0 sums to 0 exactly.
        let h3 = tanh(0.8f32);
        let out = forward(&w, &X);
        assert_eq!(out.speed, 0.0);
        assert_eq!(out.turn, tanh(-0.3f32 * h3) as f64);
        assert!((out.turn - (-0.3 * 0.8f64.tanh()).tanh()).abs() < 1e-6);
    }

    #[test]
    fn the_f32_network_is_within_its_rounding_of_the_f64_one() {
        // The bound of docs/MODEL.md §13: each hidden sum within 12·2⁻²⁴·Σ|w||x|, its tanh
        // 3.6e-7 more; each output within Σ|w| times its hidden values' errors, 12·2⁻²⁴·Σ|w|
        // and 3.6e-7.
        let mut rng = crate::sim::rng::Rng::new(5);
        for _ in 0..2_000 {
            let w = random_weights(&mut rng);
            let x: [f64; INPUTS] =
                std::array::from_fn(|i| if i == 0 { 1.0 } else { rng.uniform(-1.0, 1.0) });
            let out = forward(&w, &x);
            let u = 2f64.powi(-24);
            let (mut y, mut dy) = ([0.0; HIDDEN], [0.0; HIDDEN]);
            for h in 0..HIDDEN {
                let terms = (0..INPUTS).map(|i| (w[INPUTS * h + i], x[i]));
                y[h] = terms.clone().map(|(w, x)| w * x).sum::<f64>().tanh();
                dy[h] = 12.0 * u * terms.map(|(w, x)| (w * x).abs()).sum::<f64>() + 3.6e-7;
            }
            for (o, got) in [out.speed, out.turn].into_iter().enumerate() {
                let w2 = |h: usize| w[HIDDEN * INPUTS + HIDDEN * o + h];
                let exact = (0..HIDDEN).map(|h| w2(h) * y[h]).sum::<f64>().tanh();
                let bound = (0..HIDDEN)
                    .map(|h| w2(h).abs() * (dy[h] + 12.0 * u))
                    .sum::<f64>()
                    + 3.6e-7;
                assert!(
                    (got - exact).abs() <= bound,
                    "{got} against {exact}, bound {bound:e}"
                );
            }
        }
    }

    #[test]
    fn eight_lanes_give_exactly_what_each_network_gives_alone() {
        let mut rng = crate::sim::rng::Rng::new(9);
        let networks: Vec<Network> = (0..SINGLE_LANES)
            .map(|_| Network::new(&random_weights(&mut rng)))
            .collect();
        // Inputs over the whole range, with large sums (tanh saturating) and exact zeros.
        let inputs: Vec<[f64; INPUTS]> = (0..SINGLE_LANES)
            .map(|l| {
                std::array::from_fn(|i| match (i, l) {
                    (0, _) => 1.0,
                    (_, 3) => 0.0,
                    _ => rng.uniform(-1.0, 1.0) * if l == 2 || l == 6 { 40.0 } else { 1.0 },
                })
            })
            .collect();
        let lanes = NetworkLanes::new(std::array::from_fn(|l| &networks[l]));
        let half = SINGLE_LANES / 2;
        let low: InputLanes = std::array::from_fn(|i| F4::from_fn(|l| inputs[l][i]));
        let high: InputLanes = std::array::from_fn(|i| F4::from_fn(|l| inputs[half + l][i]));
        let [speed, turn] = lanes.forward(&low, &high);
        for l in 0..SINGLE_LANES {
            let alone = networks[l].forward(&inputs[l]);
            assert_eq!(speed.0[l] as f64, alone.speed, "lane {l}");
            assert_eq!(turn.0[l] as f64, alone.turn, "lane {l}");
        }
    }
}

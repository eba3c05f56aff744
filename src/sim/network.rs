//! The dog's evolved controller (docs/MODEL.md §5): a fully connected 9 → 10 → 2 network with
//! tanh on both layers and no bias but input 0; and four networks side by side in vector
//! lanes (`NetworkLanes`), which run the same forward pass for four dogs at once.

use super::kernels::lanes::{F4, LANES, Real};
use super::kernels::math::tanh;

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
    pub(super) to_hidden: [[f64; HIDDEN]; INPUTS],
    pub(super) to_output: [[f64; OUTPUTS]; HIDDEN],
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
pub(super) fn forward<T: Real>(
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
}

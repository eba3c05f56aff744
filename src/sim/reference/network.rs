//! The dogs' network of docs/MODEL.md §5, the plain way: two sums and two tanh per node.

use crate::sim::network::{GENES, HIDDEN, INPUTS, OUTPUTS};

/// The 9 → 10 → 2 network with tanh on both layers: gene 9h + i weighs input i into
/// hidden node h, gene 90 + 10o + h hidden node h into output o.
pub fn network(weights: &[f64; GENES], inputs: &[f64; INPUTS]) -> [f64; OUTPUTS] {
    let hidden: [f64; HIDDEN] = std::array::from_fn(|h| {
        let sum: f64 = (0..INPUTS)
            .map(|i| weights[INPUTS * h + i] * inputs[i])
            .sum();
        sum.tanh()
    });
    std::array::from_fn(|o| {
        let sum: f64 = (0..HIDDEN)
            .map(|h| weights[HIDDEN * INPUTS + HIDDEN * o + h] * hidden[h])
            .sum();
        sum.tanh()
    })
}

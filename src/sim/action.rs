//! What a dog does in one step (docs/MODEL.md §5), and what may alter what it senses and
//! does from outside the model's rules (a perturbation, §14).

use super::kernels::lanes::LANES;
use super::network::{INPUTS, InputLanes};
use super::simulator::Simulator;

/// What a dog does in one step: a signed speed (px/step) and a turn (radians, clockwise).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DogAction {
    pub speed: f64,
    pub turn: f64,
}

/// What may alter the dogs' inputs and actions from outside the model's rules: a
/// perturbation (docs/MODEL.md §14). `Unaltered` alters nothing, at no cost.
pub trait DogAlteration {
    /// Whether anything is altered in step `step` (asked once a step).
    fn active(&self, step: u32) -> bool;
    /// Dog `dog`'s inputs, as its sensors give them this step.
    fn inputs(&mut self, step: u32, dog: usize, inputs: &mut [f64; INPUTS]);
    /// Dog `dog`'s action, as its actuators carry it out this step.
    fn action(&mut self, step: u32, dog: usize, sim: &Simulator, action: &mut DogAction);

    /// Every dog's inputs this step, four dogs to a group of lanes (dog 4g + l in lane l
    /// of `groups[g]`; `dogs` dogs in all, lanes past the last one left as they are): what
    /// `inputs` does to each dog in index order, which an alteration may do faster.
    #[inline(always)]
    fn all_inputs(&mut self, step: u32, groups: &mut [InputLanes], dogs: usize) {
        for dog in 0..dogs {
            let group = &mut groups[dog / LANES];
            let l = dog % LANES;
            let mut one: [f64; INPUTS] = std::array::from_fn(|k| group[k].0[l]);
            self.inputs(step, dog, &mut one);
            for (lane, x) in group.iter_mut().zip(one) {
                lane.0[l] = x;
            }
        }
    }
}

/// The dogs as the model has them.
pub struct Unaltered;

impl DogAlteration for Unaltered {
    #[inline(always)]
    fn active(&self, _: u32) -> bool {
        false
    }
    #[inline(always)]
    fn inputs(&mut self, _: u32, _: usize, _: &mut [f64; INPUTS]) {}
    #[inline(always)]
    fn action(&mut self, _: u32, _: usize, _: &Simulator, _: &mut DogAction) {}
}

//! Hand-designed shepherds (docs/MODEL.md §16): controllers a person wrote, run beside the
//! evolved networks as yardsticks of what evolution achieved. `herder` reads only the nine
//! inputs a network gets; `strombom` is Strömbom et al.'s collect-and-drive rule (2014),
//! which knows where every sheep is: an oracle. Both obey the dogs' speed and turn limits,
//! and a perturbation alters their inputs and actions as it alters a network's.
//!
//! Their parameters are data (`scenes/baselines.ron`), checked like a scene's numbers.

pub mod herder;
pub mod strombom;

pub use herder::Herder;
pub use strombom::Strombom;

use super::action::{DogAction, DogAlteration};
use super::scene::FieldProblem;
use super::simulator::Simulator;
use super::world::World;
use serde::{Deserialize, Serialize};

/// A hand-designed controller, with its parameters; every dog of the swarm runs it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Baseline {
    Herder(Herder),
    Strombom(Strombom),
}

impl Baseline {
    /// The names by which the command line and the workbench choose a baseline.
    pub const NAMES: [&'static str; 2] = ["herder", "strombom"];

    pub fn name(&self) -> &'static str {
        match self {
            Baseline::Herder(_) => "herder",
            Baseline::Strombom(_) => "strombom",
        }
    }

    /// What the baseline does, in a line.
    pub fn about(&self) -> &'static str {
        match self {
            Baseline::Herder(_) => {
                "a rule on the nine inputs an evolved dog gets: drive on, steer by the sheep's angle against the pen's"
            }
            Baseline::Strombom(_) => {
                "Strömbom et al. (2014): collect strays, drive the flock from behind; an oracle that knows every sheep's position"
            }
        }
    }

    /// Every parameter that cannot drive a dog, with its field's dotted path.
    pub fn problems(&self) -> Vec<FieldProblem> {
        match self {
            Baseline::Herder(h) => h.problems(),
            Baseline::Strombom(s) => s.problems(),
        }
    }
}

impl Simulator {
    /// What every dog of a swarm driven by `baseline` does this step, into `actions`, dog
    /// by dog in index order: its inputs as `alteration` lets it sense them, the rule's
    /// action, and that action as `alteration` lets it be carried out. The Strömbom rule
    /// reads no inputs (it knows the sheep's positions), so alterations of inputs do not
    /// reach it. The evaluator and the workbench both decide baseline dogs here.
    pub fn baseline_actions(
        &self,
        world: &World,
        baseline: &Baseline,
        alteration: &mut impl DogAlteration,
        actions: &mut Vec<DogAction>,
    ) {
        actions.clear();
        let (step, altered) = (world.step, alteration.active(world.step));
        match baseline {
            Baseline::Herder(herder) => {
                for i in 0..world.dogs.len() {
                    let mut inputs = self.dog_inputs(world, i);
                    if altered {
                        alteration.inputs(step, i, &mut inputs);
                    }
                    actions.push(herder.action(self, &inputs));
                }
            }
            Baseline::Strombom(strombom) => {
                let targets = strombom.targets(self, world);
                actions.extend(
                    (0..world.dogs.len()).map(|i| strombom.action(self, world, i, &targets)),
                );
            }
        }
        if altered {
            for (i, action) in actions.iter_mut().enumerate() {
                alteration.action(step, i, self, action);
            }
        }
    }
}

//! Evolution over the simulation (docs/MODEL.md §8–10): genomes and their operators, the
//! grid archive, parallel evaluation, the searches (SSGA, MAP-Elites and the rest) behind one
//! interface and the ask–tell loop that drives any of them, per-generation metrics.
//! The archive only stores, the operators only vary, the loop only asks and tells.

pub mod algorithm;
pub mod archive;
pub mod ask;
pub mod axis_names;
pub mod evaluation;
pub mod evolution;
pub mod genome;
pub mod metrics;
pub mod objective;
pub mod operators;
pub mod resampling;
pub mod search;
pub mod settings;
pub mod setup;
pub mod throughput;
pub mod variant;

pub use algorithm::Algorithm;
pub use archive::{Archive, Elite, Individual};
pub use ask::{Ask, Score};
pub use evaluation::{
    Evaluation, evaluate, evaluate_all, evaluate_all_in, evaluate_all_with, evaluate_on, trial_seed,
};
pub use evolution::{Evolution, evaluate_asked};
pub use genome::{Genome, GenomeKind};
pub use metrics::GenerationMetrics;
pub use objective::Objective;
pub use resampling::Resampling;
pub use search::{Keeps, Search};
pub use settings::Settings;
pub use setup::Setup;
pub use variant::{SearchName, Variant};

//! One run of an experiment in its own directory: started, checkpointed after every
//! generation, resumed, finished. Each kind of file a run is made of has its own module,
//! holding its type, its reading and writing, and its checks (docs/MODEL.md §17); `dir`
//! reads a run directory, every file checked on its own and against the others; `running`
//! runs one; `merge` merges finished runs into a reference archive.
//!
//! ```text
//! experiment.ron   experiment: the experiment, its scene included
//! reference.ron    reference: allocation runs: the reference archive the genomes index
//! checkpoint.ron   checkpoint: the whole state after the last complete generation, and
//!                  the simulation version that computed it
//! metrics.csv      metrics: one row per generation so far
//! archive.ron      archive: when finished: the final archive (SSGA: the final
//!                  population's projection)
//! population.ron   population: when finished: the final population (MAP-Elites: the
//!                  last offspring)
//! ```
//!
//! Below the files: `shape`, what a run's files are held to (its experiment, its
//! reference archive and its trial seeds); `individual`, the checks of the genomes and
//! individuals the archive, population and checkpoint hold; `budget`, how many
//! evaluations a run may have made; `version`, a run of another simulation version.

pub mod archive;
pub mod budget;
pub mod checkpoint;
pub mod dir;
pub mod experiment;
pub mod individual;
pub mod merge;
pub mod metrics;
pub mod population;
pub mod reference;
pub mod running;
pub mod shape;
pub mod version;

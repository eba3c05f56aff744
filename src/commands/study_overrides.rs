//! The options that shrink or split a study without editing its file, shared by `batch`
//! and `slurm`.

use crate::experiment::study::batch::BatchOptions;

#[derive(clap::Args)]
pub struct StudyOverrides {
    /// Runs per experiment [default: the study's].
    #[arg(long)]
    runs: Option<u32>,
    /// Generations of every run [default: the study's].
    #[arg(long)]
    generations: Option<u32>,
    /// Individuals per generation of every run [default: the study's].
    #[arg(long)]
    population: Option<u32>,
    /// Only these experiments, by name (comma-separated) [default: all the study's].
    #[arg(long, value_delimiter = ',')]
    only: Option<Vec<String>>,
}

impl StudyOverrides {
    /// The batch options these overrides make, for every run or only run `run`.
    pub fn options(self, run: Option<u32>) -> BatchOptions {
        BatchOptions {
            runs: self.runs,
            generations: self.generations,
            population: self.population,
            only: self.only,
            run,
        }
    }
}

//! The evolution loop (docs/MODEL.md §9): SSGA or MAP-Elites, one generation at a time. The
//! loop only asks (select and vary) and tells (evaluate and keep); its whole state is plain
//! data, so a checkpoint is the state itself and a resumed run continues bit for bit.

use super::algorithm::{Algorithm, GenomeKind, Search};
use super::archive::{Archive, Individual};
use super::evaluation::{Evaluation, evaluate_all, trial_seed};
use super::genome::{Decoder, Genome, team};
use super::metrics::GenerationMetrics;
use super::operators::{Variation, tournament, vary};
use super::resampling::{
    Resampling, chosen, evaluations_of, fold_evaluation, rebuilt, resample_seed,
};
use super::settings::Settings;
use crate::sim::network::Weights;
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::{Simulator, Team};
use serde::{Deserialize, Serialize};

/// Distinguishes the operators' stream from the trials' streams of a master seed.
const OPERATOR_STREAM: u64 = 0x6f70_6572_6174_6f72; // "operator"

/// Everything a run needs besides its state: what to evolve, how, and where.
pub struct Setup<'a> {
    pub algorithm: Algorithm,
    pub settings: &'a Settings,
    pub seed: u64,
    /// MAP-Elites only: whether and which elites are re-evaluated.
    pub resampling: Resampling,
    pub sim: &'a Simulator,
    /// For allocation algorithms, the reference archive's controllers in cell order.
    pub reference: &'a [Weights],
}

impl Setup<'_> {
    pub fn decoder(&self) -> Decoder<'_> {
        Decoder {
            kind: self.algorithm.genome_kind(),
            dogs: self.sim.scene.dogs.count as usize,
            reference: self.reference,
        }
    }

    /// Why this setup cannot run, if it cannot.
    pub fn problem(&self) -> Option<String> {
        let allocation = self.algorithm.genome_kind() == GenomeKind::Allocation;
        if allocation && self.reference.is_empty() {
            return Some(format!(
                "{} allocates archived controllers: it needs a reference archive with at least one elite",
                self.algorithm
            ));
        }
        if !allocation && !self.reference.is_empty() {
            return Some(format!(
                "{} evolves its own controllers: it takes no reference archive",
                self.algorithm
            ));
        }
        self.resampling.problem_for(self.algorithm)
    }

    fn variation(&self) -> Variation {
        let s = self.settings;
        Variation {
            crossover_probability: s.crossover_probability,
            mutation_probability: s.mutation_probability,
            weight_gene_probability: s.weight_gene_probability,
            weight_sigma: s.weight_sigma,
            allocation_gene_probability: s.allocation_gene_probability,
            reference_size: self.reference.len() as u32,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evolution {
    /// Generations done; generation 1 is the evaluated random population.
    pub generation: u32,
    pub evaluations: u64,
    pub rng: Rng,
    /// SSGA: the population. MAP-Elites: the latest offspring.
    pub population: Vec<Individual>,
    /// MAP-Elites: the archive. SSGA: the population's projection.
    pub archive: Archive,
}

impl Evolution {
    /// Generation 1: a random population, evaluated (and inserted, for MAP-Elites).
    pub fn start(setup: &Setup) -> Self {
        let mut rng = Rng::new(derive_seed(setup.seed, &[OPERATOR_STREAM]));
        let decoder = setup.decoder();
        let genomes: Vec<Genome> = (0..setup.settings.population)
            .map(|_| decoder.random(&mut rng))
            .collect();
        let population = evaluate_genomes(setup, 1, genomes);
        let archive = Archive::projection(setup.settings.bins, &population);
        Evolution {
            generation: 1,
            evaluations: population.len() as u64,
            rng,
            population,
            archive,
        }
    }

    pub fn finished(&self, setup: &Setup) -> bool {
        setup
            .settings
            .finished_after(self.generation, self.evaluations)
    }

    /// One more generation: select parents by tournament, vary, evaluate, keep.
    pub fn advance(&mut self, setup: &Setup) {
        let s = setup.settings;
        let pool: Vec<(&Genome, f64)> = match setup.algorithm.search() {
            Search::Ssga => self
                .population
                .iter()
                .map(|i| (&i.genome, i.fitness))
                .collect(),
            Search::MapElites => self
                .archive
                .elites()
                .iter()
                .map(|e| (&e.genome, e.fitness))
                .collect(),
        };
        let fitness: Vec<f64> = pool.iter().map(|p| p.1).collect();
        let picks = tournament(
            &mut self.rng,
            &fitness,
            s.population as usize,
            s.tournament_size as usize,
        );
        let parents: Vec<&Genome> = picks.iter().map(|&k| pool[k].0).collect();
        let (offspring, _) = vary(&mut self.rng, &parents, &setup.variation());
        self.generation += 1;
        let offspring = evaluate_genomes(setup, self.generation, offspring);
        self.evaluations += offspring.len() as u64;
        match setup.algorithm.search() {
            Search::Ssga => {
                self.archive = Archive::projection(s.bins, &offspring);
            }
            Search::MapElites => {
                self.evaluations += resample(setup, &mut self.archive, &offspring);
                for ind in &offspring {
                    self.archive.insert(ind);
                }
            }
        }
        self.population = offspring;
    }

    pub fn metrics(&self, setup: &Setup) -> GenerationMetrics {
        self.metrics_of(setup.algorithm.search())
    }

    /// The metrics of this state under `search`'s rules (max and mean over the population
    /// or over the archive).
    pub fn metrics_of(&self, search: Search) -> GenerationMetrics {
        let fitness: Vec<f64> = match search {
            Search::Ssga => self.population.iter().map(|i| i.fitness).collect(),
            Search::MapElites => self.archive.elites().iter().map(|e| e.fitness).collect(),
        };
        GenerationMetrics::measure(
            self.generation,
            self.evaluations,
            &fitness,
            &self.archive,
            &self.population,
        )
    }
}

/// Evaluates a generation's genomes, individual i of generation g on the trial seeds
/// (g, i, 0..trials), every trial in parallel.
pub fn evaluate_genomes(setup: &Setup, generation: u32, genomes: Vec<Genome>) -> Vec<Individual> {
    let trials = setup.settings.trials as u64;
    let seeds = |i: usize| {
        (0..trials)
            .map(|t| trial_seed(setup.seed, generation as u64, i as u64, t))
            .collect()
    };
    let evaluations = evaluate_genomes_on(setup, genomes.iter(), seeds);
    genomes
        .into_iter()
        .zip(evaluations)
        .map(|(genome, e)| Individual {
            genome,
            fitness: e.fitness,
            descriptors: e.descriptors,
            seeds: e.seeds(),
        })
        .collect()
}

/// Evaluates the swarms `genomes` decode to, swarm i on the trial seeds `seeds(i)`, every
/// trial in parallel.
fn evaluate_genomes_on<'g>(
    setup: &Setup,
    genomes: impl Iterator<Item = &'g Genome>,
    seeds: impl Fn(usize) -> Vec<u64> + Sync,
) -> Vec<Evaluation> {
    let decoder = setup.decoder();
    let controllers: Vec<Vec<Weights>> = genomes.map(|g| decoder.controllers(g)).collect();
    let teams: Vec<Team> = controllers.iter().map(|c| team(c)).collect();
    evaluate_all(setup.sim, &teams, seeds)
}

/// Re-evaluates the elites `resampling` chooses once each, every trial in parallel, folds
/// each evaluation into its elite and rebuilds the archive. Returns the evaluations spent.
fn resample(setup: &Setup, archive: &mut Archive, offspring: &[Individual]) -> u64 {
    let chosen = chosen(setup.resampling, archive, offspring);
    if chosen.is_empty() {
        return 0;
    }
    let trials = setup.settings.trials as usize;
    let mut elites = archive.elites().to_vec();
    let seeds = |j: usize| {
        let e = &elites[chosen[j]];
        let round = evaluations_of(e, trials) as u64;
        (0..trials as u64)
            .map(|t| resample_seed(setup.seed, e.seeds[0], round, t))
            .collect()
    };
    let genomes = chosen.iter().map(|&k| &elites[k].genome);
    let evaluations = evaluate_genomes_on(setup, genomes, seeds);
    for (&k, e) in chosen.iter().zip(&evaluations) {
        fold_evaluation(
            &mut elites[k],
            trials,
            e.fitness,
            e.descriptors.as_array(),
            &e.seeds(),
        );
    }
    *archive = rebuilt(archive.bins, elites);
    chosen.len() as u64
}

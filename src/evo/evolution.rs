//! The evolution loop (docs/MODEL.md §9): any search, a generation at a time, as ask and
//! tell: `ask` gives the swarms a generation wants evaluated and their trial seeds, `tell`
//! takes their scores. The search chooses the genomes and keeps what they gave; the loop
//! draws the first random population, sets the seeds, re-samples and counts. The evaluation is outside the loop (`advance` runs it here; a
//! Python caller may run its own), and the state between generations is plain data, so a
//! checkpoint is the state itself and a resumed run continues bit for bit.

use super::archive::{Archive, Individual};
use super::ask::{Ask, Score, Stage};
use super::evaluation::{Evaluation, evaluate_all_in, generation_trial_seed};
use super::genome::{Genome, team};
use super::metrics::GenerationMetrics;
use super::resampling::{
    chosen, common_resample_seed, evaluations_of, fold_evaluation, rebuilt, resample_seed,
};
use super::search::{Asked, Held, Keeps, Kept, Memory};
use super::setup::Setup;
use crate::sim::Team;
use crate::sim::network::Weights;
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::streams;
use serde::{Deserialize, Serialize};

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
    /// What the search keeps between generations besides these (docs/MODEL.md §9).
    #[serde(default, skip_serializing_if = "Memory::is_empty")]
    pub memory: Memory,
}

impl Evolution {
    /// Generation 0: nothing evaluated yet. Its first ask is the random population.
    pub fn new(setup: &Setup) -> Self {
        Evolution {
            generation: 0,
            evaluations: 0,
            rng: Rng::new(derive_seed(setup.seed, &[streams::OPERATOR])),
            population: Vec::new(),
            archive: setup.empty_archive(),
            memory: Memory::default(),
        }
    }

    /// Generation 1: a random population, evaluated (and inserted, for MAP-Elites).
    pub fn start(setup: &Setup) -> Self {
        let mut evolution = Evolution::new(setup);
        evolution.advance(setup);
        evolution
    }

    pub fn finished(&self, setup: &Setup) -> bool {
        let s = setup.settings;
        self.generation > 0 && s.finished_after(self.generation, self.evaluations)
    }

    /// One more generation, evaluated here: every ask answered by `evaluate_asked`.
    pub fn advance(&mut self, setup: &Setup) {
        let mut asked = Some(self.ask(setup));
        while let Some(ask) = asked {
            let scores: Vec<Score> = evaluate_asked(setup, &ask).iter().map(Score::of).collect();
            asked = self
                .tell(setup, ask, &scores)
                .expect("an ask's own evaluations fit it");
        }
    }

    /// What the next generation asks to have evaluated: generation 1 its random
    /// population, a later one what the search chooses (for SSGA and MAP-Elites, the
    /// offspring of parents picked by tournament and varied). Asking changes nothing: the
    /// same state asks the same every time, and only the generation's last `tell` moves the
    /// state on.
    pub fn ask(&self, setup: &Setup) -> Ask {
        let mut rng = self.rng.clone();
        let search = setup.algorithm.search();
        let asked = match self.generation {
            0 => search.first(&setup.parts(), &mut rng),
            _ => search.ask(self.held(), &setup.parts(), &mut rng),
        };
        self.offspring_ask(setup, asked, rng)
    }

    /// The state as a search reads it.
    pub fn held(&self) -> Held<'_> {
        Held {
            generation: self.generation,
            population: &self.population,
            archive: &self.archive,
            memory: &self.memory,
        }
    }

    /// An ask of the next generation for genomes chosen outside the loop (another search's,
    /// such as pyribs' emitters), on the generation's own trial seeds: told, they are kept
    /// as `setup`'s search keeps them, so the run records that search's archive.
    pub fn ask_for(&self, setup: &Setup, genomes: Vec<Genome>) -> Ask {
        self.offspring_ask(setup, Asked::genomes(genomes), self.rng.clone())
    }

    /// The next generation's genomes on its trial seeds, `rng` the operators' stream
    /// after making them.
    fn offspring_ask(&self, setup: &Setup, asked: Asked, rng: Rng) -> Ask {
        let Asked { genomes, note } = asked;
        let generation = self.generation + 1;
        let seeds = generation_seeds(setup, generation, genomes.len());
        let training = setup.scenes.training();
        let environments = seeds
            .iter()
            .map(|s| training.evaluation_environment(s))
            .collect();
        Ask {
            generation,
            genomes,
            seeds,
            environments,
            stage: Stage::Offspring { rng, note },
        }
    }

    /// Takes the evaluations of what `ask` asked, `scores[i]` that of `ask.genomes[i]` on
    /// `ask.seeds[i]`. Returns what the generation asks next (re-sampling the elites the
    /// offspring's evaluations call into question), or None once the
    /// generation is done and the state has moved on to it.
    pub fn tell(
        &mut self,
        setup: &Setup,
        ask: Ask,
        scores: &[Score],
    ) -> Result<Option<Ask>, String> {
        if ask.generation != self.generation + 1 {
            return Err(format!(
                "this ask is for generation {}, and the run is at generation {}: ask again",
                ask.generation, self.generation
            ));
        }
        if scores.len() != ask.genomes.len() {
            return Err(format!(
                "{} evaluations told for {} swarms asked",
                scores.len(),
                ask.genomes.len()
            ));
        }
        if let Some((i, problem)) = scores
            .iter()
            .enumerate()
            .find_map(|(i, s)| s.problem().map(|p| (i, p)))
        {
            return Err(format!("evaluation {i}: {problem}"));
        }
        let scored: Vec<Individual> = ask
            .genomes
            .into_iter()
            .zip(ask.seeds)
            .zip(ask.environments)
            .zip(scores)
            .map(|(((genome, seeds), environment), s)| Individual {
                genome,
                fitness: s.fitness,
                descriptors: s.descriptors,
                seeds,
                environment,
            })
            .collect();
        match ask.stage {
            Stage::Offspring { rng, note } => {
                self.rng = rng;
                let chosen = match self.generation > 0 && setup.algorithm.search().resamples() {
                    true => chosen(setup.resampling, &self.archive, &scored),
                    false => Vec::new(),
                };
                if chosen.is_empty() {
                    self.keep(setup, scored, 0, &note);
                    return Ok(None);
                }
                Ok(Some(self.reevaluation(setup, scored, chosen, note)))
            }
            Stage::Reevaluation {
                offspring,
                chosen,
                note,
            } => {
                let trials = setup.settings.trials as usize;
                let mut elites = self.archive.elites().to_vec();
                for (&k, e) in chosen.iter().zip(&scored) {
                    fold_evaluation(
                        &mut elites[k],
                        trials,
                        e.fitness,
                        e.descriptors.as_array(),
                        &e.seeds,
                    );
                }
                self.archive = rebuilt(self.archive.empty_like(), elites);
                self.keep(setup, offspring, chosen.len() as u64, &note);
                Ok(None)
            }
        }
    }

    /// The re-evaluation of the elites `chosen`, once each, on their next round of seeds.
    fn reevaluation(
        &self,
        setup: &Setup,
        offspring: Vec<Individual>,
        chosen: Vec<usize>,
        note: Memory,
    ) -> Ask {
        let trials = setup.settings.trials as usize;
        let generation = self.generation as u64 + 1;
        let common = setup.scenes.training().common_grid();
        let elites = self.archive.elites();
        let (genomes, seeds) = chosen
            .iter()
            .map(|&k| {
                let e = &elites[k];
                let round = evaluations_of(e, trials) as u64;
                let seeds = (0..trials as u64)
                    .map(|t| match common {
                        Some(grid) => {
                            common_resample_seed(setup.seed, grid, generation, e.seeds[0], round, t)
                        }
                        None => resample_seed(setup.seed, e.seeds[0], round, t),
                    })
                    .collect();
                (e.genome.clone(), seeds)
            })
            .unzip();
        // Under QED an elite is re-evaluated in its cell's environment.
        let environments = chosen
            .iter()
            .map(|&k| elites[k].environment.clone())
            .collect();
        Ask {
            generation: self.generation + 1,
            genomes,
            seeds,
            environments,
            stage: Stage::Reevaluation {
                offspring,
                chosen,
                note,
            },
        }
    }

    /// The search keeps the generation's evaluated offspring; they become the population,
    /// and they and the `reevaluated` elites count as evaluations.
    fn keep(&mut self, setup: &Setup, offspring: Vec<Individual>, reevaluated: u64, note: &Memory) {
        let kept = Kept {
            generation: self.generation,
            population: &self.population,
            archive: &mut self.archive,
            memory: &mut self.memory,
            note,
            rng: &mut self.rng,
        };
        setup
            .algorithm
            .search()
            .tell(kept, &setup.parts(), &offspring);
        self.generation += 1;
        self.evaluations += offspring.len() as u64 + reevaluated;
        self.population = offspring;
    }

    pub fn metrics(&self, setup: &Setup) -> GenerationMetrics {
        self.metrics_of(setup.algorithm.keeps())
    }

    /// The metrics of this state of a search that keeps `keeps` (max and mean over the
    /// population or over the archive).
    pub fn metrics_of(&self, keeps: Keeps) -> GenerationMetrics {
        let fitness: Vec<f64> = match keeps {
            Keeps::Population => self.population.iter().map(|i| i.fitness).collect(),
            Keeps::Archive => self.archive.elites().iter().map(|e| e.fitness).collect(),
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

/// The trial seeds of a generation's swarms: swarm i of generation g runs trial t on the
/// seed (g, i, t) (docs/MODEL.md §8); under common environments on the seed of that stream
/// that draws the generation's t-th environment (§19).
fn generation_seeds(setup: &Setup, generation: u32, swarms: usize) -> Vec<Vec<u64>> {
    let trials = setup.settings.trials as u64;
    let training = setup.scenes.training();
    (0..swarms as u64)
        .map(|i| {
            (0..trials)
                .map(|t| generation_trial_seed(setup.seed, training, generation as u64, i, t))
                .collect()
        })
        .collect()
}

/// Evaluates what `ask` asks here, swarm i on the trial seeds `ask.seeds()[i]` in the
/// environment `ask.environments()[i]` (QED), each trial in the scene its training gives
/// it, every trial in parallel; each fitness as the run's objective makes it of the
/// trials' scores.
pub fn evaluate_asked(setup: &Setup, ask: &Ask) -> Vec<Evaluation> {
    let decoder = setup.decoder();
    let controllers: Vec<Vec<Weights>> =
        ask.genomes.iter().map(|g| decoder.controllers(g)).collect();
    let teams: Vec<Team> = controllers.iter().map(|c| team(c)).collect();
    evaluate_all_in(setup.scenes, &teams, |i| {
        (ask.seeds[i].clone(), ask.environments[i].clone())
    })
    .into_iter()
    .map(|e| setup.objective.scored(e))
    .collect()
}

#[cfg(test)]
mod tests;

//! CMA-ME (Fontaine, Togelius, Nikolaidis and Hoover, GECCO 2020; docs/MODEL.md §9,
//! "CMA-ME"): five improvement emitters, each a CMA-ES over one controller's 110 weights,
//! feeding the MAP-Elites grid, as the shipped pyribs example runs it (σ₀ 0.2 from the
//! origin, batches of a fifth of the population, solutions clipped to [−1, 1] to be
//! evaluated). Each emitter ranks its batch by the "2imp" rule (new cells first, then
//! improvements, each by how much) and moves its strategy towards the batch's additions;
//! an emitter that adds nothing, or whose strategy has run its course, restarts from an
//! elite drawn uniformly from the archive.

use super::cma_es::CmaEs;
use super::interface::{Asked, Held, Keeps, Kept, Memory, Parts, Search};
use crate::evo::archive::{Archive, Individual};
use crate::evo::genome::{Genome, GenomeKind};
use crate::evo::settings::Settings;
use crate::sim::rng::Rng;
use serde::{Deserialize, Serialize};

pub struct CmaMe;

pub static CMA_ME: CmaMe = CmaMe;

/// Emitters, as in the pyribs example.
pub const EMITTERS: usize = 5;
/// Every emitter's step size at its start and at each restart.
pub const SIGMA0: f64 = 0.2;

/// What CMA-ME keeps between generations: its emitters, in order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Emitters {
    pub emitters: Vec<Emitter>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Emitter {
    pub strategy: CmaEs,
    /// Times it has restarted.
    pub restarts: u32,
}

/// How an evaluated solution fared against the archive as it stood before its batch: a
/// new cell (2), an improvement (1) or neither (0), and the value ranked within each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Status {
    pub status: u8,
    /// A new cell: the fitness; otherwise the fitness less the cell's elite's.
    pub value: f64,
}

impl Status {
    pub fn of(archive: &Archive, ind: &Individual) -> Status {
        let cell = archive.cell_of(&ind.descriptors, &ind.environment);
        match archive.get(cell) {
            None => Status {
                status: 2,
                value: ind.fitness,
            },
            Some(e) => Status {
                status: u8::from(ind.fitness > e.fitness),
                value: ind.fitness - e.fitness,
            },
        }
    }

    fn pair(self) -> [f64; 2] {
        [self.status as f64, self.value]
    }
}

/// The 2imp ranking of a batch: by status, then by value, both descending; of equals, the
/// later solution first (as pyribs' reversed stable sort).
pub fn ranked(statuses: &[Status]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..statuses.len()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (statuses[a], statuses[b]);
        (y.status, y.value, b)
            .partial_cmp(&(x.status, x.value, a))
            .expect("told values are numbers")
    });
    order
}

impl CmaMe {
    fn batch(settings: &Settings) -> usize {
        settings.population as usize / EMITTERS
    }

    /// The emitters a memory holds; an empty one holds them as they start, at the origin.
    fn emitters(memory: &Memory, genes: usize) -> Result<Vec<Emitter>, String> {
        if memory.is_empty() {
            let start = Emitter {
                strategy: CmaEs::new(&vec![0.0; genes], SIGMA0),
                restarts: 0,
            };
            return Ok(vec![start; EMITTERS]);
        }
        memory.decoded::<Emitters>().map(|e| e.emitters)
    }

    /// Every emitter's batch, in emitter order: the solutions and their genomes.
    fn sample(emitters: &[Emitter], batch: usize, rng: &mut Rng) -> Asked {
        let mut solutions = Vec::with_capacity(emitters.len() * batch);
        for e in emitters {
            let mut strategy = e.strategy.clone();
            strategy.prepare(batch);
            solutions.extend(strategy.ask(batch, rng));
        }
        let genomes = solutions
            .iter()
            .map(|x| Genome::Weights(x.iter().map(|v| v.clamp(-1.0, 1.0)).collect()))
            .collect();
        Asked {
            genomes,
            note: Memory::of(solutions),
        }
    }
}

impl Search for CmaMe {
    fn name(&self) -> &'static str {
        "cma-me"
    }
    fn identifier(&self) -> &'static str {
        "CmaMe"
    }
    fn label(&self) -> &'static str {
        "CMA-ME"
    }
    fn about(&self) -> &'static str {
        "CMA-ME: five CMA-ES improvement emitters over one controller, into the MAP-Elites grid"
    }
    fn genome(&self) -> GenomeKind {
        GenomeKind::Homogeneous
    }
    fn keeps(&self) -> Keeps {
        Keeps::Archive
    }

    fn settings_problem(&self, settings: &Settings) -> Option<String> {
        let p = settings.population as usize;
        (!p.is_multiple_of(EMITTERS) || p < 2 * EMITTERS).then(|| {
            format!(
                "CMA-ME shares each generation among its {EMITTERS} emitters: a population of {p} is not a multiple of {EMITTERS} of at least {}",
                2 * EMITTERS
            )
        })
    }

    fn first(&self, parts: &Parts<'_>, rng: &mut Rng) -> Asked {
        let start = Self::emitters(&Memory::default(), parts.decoder.length())
            .expect("an empty memory holds the starting emitters");
        Self::sample(&start, Self::batch(parts.settings), rng)
    }

    fn ask(&self, held: Held<'_>, parts: &Parts<'_>, rng: &mut Rng) -> Asked {
        let emitters = Self::emitters(held.memory, parts.decoder.length())
            .expect("a run's memory was checked when it was read");
        Self::sample(&emitters, Self::batch(parts.settings), rng)
    }

    fn tell(&self, kept: Kept<'_>, parts: &Parts<'_>, offspring: &[Individual]) {
        let mut emitters = Self::emitters(kept.memory, parts.decoder.length())
            .expect("a run's memory was checked when it was read");
        // What was asked, before it was clipped; genomes told from elsewhere stand for
        // themselves.
        let solutions: Vec<Vec<f64>> = match kept.note.is_empty() {
            true => offspring
                .iter()
                .map(|i| match &i.genome {
                    Genome::Weights(w) => w.clone(),
                    Genome::Allocation(_) => unreachable!("CMA-ME evolves weights"),
                })
                .collect(),
            false => kept
                .note
                .decoded()
                .expect("CMA-ME's ask notes its solutions"),
        };
        let statuses: Vec<Status> = offspring
            .iter()
            .map(|i| Status::of(kept.archive, i))
            .collect();
        for ind in offspring {
            kept.archive.insert(ind);
        }
        let batch = Self::batch(parts.settings);
        for (k, e) in emitters.iter_mut().enumerate() {
            let range = k * batch..(k + 1) * batch;
            let order = ranked(&statuses[range.clone()]);
            let added = statuses[range.clone()]
                .iter()
                .filter(|s| s.status > 0)
                .count();
            let parents: Vec<Vec<f64>> = order[..added]
                .iter()
                .map(|&i| solutions[range.start + i].clone())
                .collect();
            e.strategy.prepare(batch);
            e.strategy.tell(batch, &parents);
            let ends = (
                statuses[range.start + order[0]].pair(),
                statuses[range.start + order[batch - 1]].pair(),
            );
            if added == 0 || e.strategy.stopped(Some(ends)) {
                let elites = kept.archive.elites();
                let pick = &elites[kept.rng.below(elites.len() as u64) as usize];
                let Genome::Weights(x0) = &pick.genome else {
                    unreachable!("CMA-ME's archive holds weights")
                };
                e.strategy = CmaEs::new(x0, SIGMA0);
                e.restarts += 1;
            }
        }
        *kept.memory = Memory::of(Emitters { emitters });
    }

    fn state_problems(
        &self,
        held: Held<'_>,
        _settings: &Settings,
        genes: usize,
    ) -> Vec<(String, String)> {
        let emitters = match held.memory.decoded::<Emitters>() {
            Ok(e) => e.emitters,
            Err(e) => return vec![("memory".into(), format!("not CMA-ME's emitters: {e}"))],
        };
        if emitters.len() != EMITTERS {
            return vec![(
                "memory.emitters".into(),
                format!("{} emitters where CMA-ME has {EMITTERS}", emitters.len()),
            )];
        }
        emitters
            .iter()
            .enumerate()
            .filter_map(|(k, e)| {
                e.strategy
                    .problem(genes)
                    .map(|p| (format!("memory.emitters[{k}].strategy"), p))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(status: u8, value: f64) -> Status {
        Status { status, value }
    }

    #[test]
    fn two_stage_improvement_ranks_new_cells_then_improvements_then_the_rest() {
        let statuses = [
            s(0, -0.1),
            s(2, 0.3),
            s(1, 0.05),
            s(2, 0.6),
            s(1, 0.2),
            s(0, -0.4),
            s(2, 0.3),
        ];
        // New: 0.6 (3), then 0.3 twice (6 before 1, the later first); improved: 0.2 (4),
        // 0.05 (2); the rest: −0.1 (0), −0.4 (5).
        assert_eq!(ranked(&statuses), vec![3, 6, 1, 4, 2, 0, 5]);
    }

    #[test]
    fn a_status_is_against_the_archive_before_the_batch() {
        use crate::sim::Descriptors;
        let ind = |f: f64| Individual {
            genome: Genome::Weights(vec![0.0]),
            fitness: f,
            descriptors: Descriptors {
                dog_dog: 0.5,
                dog_sheep: 0.5,
                dog_pen: 0.5,
            },
            seeds: vec![1],
            environment: Vec::new(),
        };
        let mut archive = Archive::new(9);
        assert_eq!(Status::of(&archive, &ind(0.4)), s(2, 0.4));
        archive.insert(&ind(0.4));
        let better = Status::of(&archive, &ind(0.7));
        assert_eq!(better.status, 1);
        assert!((better.value - 0.3).abs() < 1e-15);
        let worse = Status::of(&archive, &ind(0.1));
        assert_eq!(worse.status, 0);
        assert!((worse.value + 0.3).abs() < 1e-15);
        // Equal fitness does not improve: the incumbent stays.
        assert_eq!(Status::of(&archive, &ind(0.4)), s(0, 0.0));
    }
}

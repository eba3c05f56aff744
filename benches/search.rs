//! What a search costs per generation besides the evaluations (`cargo bench --bench
//! search`): CMA-ME's ask and tell at the study's size (5 emitters × 20 over 110 weights,
//! every emitter's strategy decomposed), Deep-Grid's with its cells nearly full (200
//! generations of made-up scores spread over all 729 cells: about 27 individuals each),
//! each memory written as a checkpoint holds it, and MAP-Elites' ask and tell beside them,
//! each on the same made-up scores.

use criterion::{Criterion, criterion_group, criterion_main};
use sheepdog::evo::archive::{Archive, Individual};
use sheepdog::evo::genome::{Decoder, GenomeKind};
use sheepdog::evo::operators::Variation;
use sheepdog::evo::search::cma_me::CMA_ME;
use sheepdog::evo::search::deep_grid::DEEP_GRID;
use sheepdog::evo::search::map_elites::MHOM;
use sheepdog::evo::search::{Held, Kept, Memory, Parts, Search};
use sheepdog::experiment::experiment_file::default_settings;
use sheepdog::sim::Descriptors;
use sheepdog::sim::environment::Training;
use sheepdog::sim::rng::Rng;
use std::hint::black_box;

/// Made-up scores of `asked`: fitness and descriptors drawn from `rng`.
fn scored(asked: &[sheepdog::evo::Genome], rng: &mut Rng) -> Vec<Individual> {
    asked
        .iter()
        .map(|g| Individual {
            genome: g.clone(),
            fitness: rng.unit(),
            descriptors: Descriptors {
                dog_dog: rng.unit(),
                dog_sheep: rng.unit(),
                dog_pen: rng.unit(),
            },
            seeds: vec![rng.next_u64(); 3],
            environment: Vec::new(),
        })
        .collect()
}

/// A state after `generations` generations of `search` on made-up scores.
fn state(search: &dyn Search, parts: &Parts<'_>, generations: u32) -> (Archive, Memory, Rng) {
    let mut rng = Rng::new(1);
    let mut archive = parts.empty_archive();
    let mut memory = Memory::default();
    let mut population = Vec::new();
    for g in 0..generations {
        let held = Held {
            generation: g,
            population: &population,
            archive: &archive,
            memory: &memory,
        };
        let asked = if g == 0 {
            search.first(parts, &mut rng)
        } else {
            search.ask(held, parts, &mut rng)
        };
        let offspring = scored(&asked.genomes, &mut rng);
        let kept = Kept {
            generation: g,
            population: &population,
            archive: &mut archive,
            memory: &mut memory,
            note: &asked.note,
            rng: &mut rng,
        };
        search.tell(kept, parts, &offspring);
        population = offspring;
    }
    (archive, memory, rng)
}

fn generation(c: &mut Criterion) {
    let settings = default_settings();
    let training = Training::Fixed;
    let parts = Parts {
        settings: &settings,
        decoder: Decoder {
            kind: GenomeKind::Homogeneous,
            dogs: 3,
            reference: &[],
        },
        variation: Variation {
            crossover_probability: settings.crossover_probability,
            mutation_probability: settings.mutation_probability,
            weight_gene_probability: settings.weight_gene_probability,
            weight_sigma: settings.weight_sigma,
            allocation_gene_probability: settings.allocation_gene_probability,
            reference_size: 0,
        },
        training: &training,
    };
    // CMA-ME past its first eigendecompositions, so that each emitter has its own.
    let searches = [
        ("cma-me", &CMA_ME as &dyn Search, 30),
        ("deep-grid", &DEEP_GRID, 200),
        ("mhom", &MHOM, 30),
    ];
    for (name, search, generations) in searches {
        let (archive, memory, rng) = state(search, &parts, generations);
        c.bench_function(&format!("generation/{name}"), |b| {
            b.iter(|| {
                let mut rng = rng.clone();
                let mut archive = archive.clone();
                let mut memory = memory.clone();
                let held = Held {
                    generation: generations,
                    population: &[],
                    archive: &archive,
                    memory: &memory,
                };
                let asked = search.ask(held, &parts, &mut rng);
                let offspring = scored(&asked.genomes, &mut rng);
                let kept = Kept {
                    generation: generations,
                    population: &[],
                    archive: &mut archive,
                    memory: &mut memory,
                    note: &asked.note,
                    rng: &mut rng,
                };
                search.tell(kept, &parts, &offspring);
                black_box(memory)
            })
        });
        // As a checkpoint writes it: its strings whole, not escaped.
        let config = ron::ser::PrettyConfig::default()
            .compact_arrays(true)
            .escape_strings(false);
        c.bench_function(&format!("memory written/{name}"), |b| {
            b.iter(|| black_box(ron::ser::to_string_pretty(&memory, config.clone()).unwrap()))
        });
    }
}

criterion_group!(benches, generation);
criterion_main!(benches);

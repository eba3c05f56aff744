//! The checks of what a run's archive, population and checkpoint files all hold: genomes,
//! and individuals and elites with their fitness, descriptors and trial seeds. Genomes the
//! length the swarm needs, weights in [−1, 1], allocation indices inside the reference
//! archive, fitness and descriptors finite in [0, 1], and seeds the trial seeds the run
//! derived.

use super::shape::{RunShape, SeedIndex};
use crate::evo::Genome;
use crate::evo::evaluation::generation_trial_seed;
use crate::evo::genome::GenomeKind;
use crate::evo::resampling::{is_common_resample_seed, resample_seed};
use crate::experiment::checks::{Found, join, shown};
use crate::sim::Descriptors;
use crate::sim::network::GENES;

/// Where the seeds of an individual must come from.
#[derive(Clone, Copy)]
pub enum SeedRule<'a> {
    /// Any seeds, as long as there are some (an archive of another run's elites).
    Any,
    /// Individual `index` of `generation`: its trials' seeds are derived from those.
    Exactly { generation: u32, index: u32 },
    /// Any individual of generations 1 to the index's last.
    Some(&'a SeedIndex),
}

/// Problems with a genome: its kind and length for the run's swarm (when the run is known),
/// each weight finite in [−1, 1], each allocation index inside the reference archive.
pub fn genome_problems(genome: &Genome, field: &str, shape: Option<&RunShape>) -> Vec<Found> {
    let mut found = Vec::new();
    match genome {
        Genome::Weights(w) => {
            match shape {
                Some(s) => {
                    let wanted = match s.kind() {
                        GenomeKind::Homogeneous => Some(GENES),
                        GenomeKind::Heterogeneous => Some(GENES * s.dogs()),
                        GenomeKind::Allocation => None,
                    };
                    match wanted {
                        None => found.push((
                            field.to_string(),
                            format!(
                                "holds weights, but a {} run's genomes are Allocation indices",
                                s.experiment.algorithm
                            ),
                        )),
                        Some(n) if w.len() != n => found.push((
                            field.to_string(),
                            format!(
                                "has {} weights; a {} genome for {} dogs has {n}",
                                w.len(),
                                s.experiment.algorithm,
                                s.dogs()
                            ),
                        )),
                        Some(_) => {}
                    }
                }
                None if w.is_empty() || !w.len().is_multiple_of(GENES) => found.push((
                    field.to_string(),
                    format!(
                        "has {} weights; a genome has {GENES} per controller",
                        w.len()
                    ),
                )),
                None => {}
            }
            for (k, v) in w.iter().enumerate() {
                if !(-1.0..=1.0).contains(v) {
                    found.push((
                        format!("{field}[{k}]"),
                        format!(
                            "{} is not a weight: weights are numbers in [-1, 1]",
                            shown(*v)
                        ),
                    ));
                }
            }
        }
        Genome::Allocation(a) => match shape {
            Some(s) if s.kind() != GenomeKind::Allocation => found.push((
                field.to_string(),
                format!(
                    "is an allocation, but a {} run's genomes are Weights",
                    s.experiment.algorithm
                ),
            )),
            Some(s) => {
                if a.len() != s.dogs() {
                    found.push((
                        field.to_string(),
                        format!(
                            "allocates {} controllers; the scene has {} dogs, one index each",
                            a.len(),
                            s.dogs()
                        ),
                    ));
                }
                for (k, &i) in a.iter().enumerate() {
                    if i as usize >= s.reference_size() {
                        found.push((
                            format!("{field}[{k}]"),
                            format!(
                                "index {i} is past the reference archive, whose {} elites are numbered from 0",
                                s.reference_size()
                            ),
                        ));
                    }
                }
            }
            None if a.is_empty() => {
                found.push((field.to_string(), "allocates no controllers".to_string()))
            }
            None => {}
        },
    }
    found
}

/// Problems with a fitness, descriptors, seeds and genome kept together (an individual
/// or an elite) at `field`.
pub fn scored_problems(
    field: &str,
    genome: &Genome,
    fitness: f64,
    descriptors: &Descriptors,
    seeds: &[u64],
    shape: Option<&RunShape>,
    rule: SeedRule,
) -> Vec<Found> {
    let mut found = genome_problems(genome, &join(field, "genome"), shape);
    if !(0.0..=1.0).contains(&fitness) {
        found.push((
            join(field, "fitness"),
            format!(
                "{} is not a fitness: a fitness is a number in [0, 1]",
                shown(fitness)
            ),
        ));
    }
    for (name, v) in [
        ("dog_dog", descriptors.dog_dog),
        ("dog_sheep", descriptors.dog_sheep),
        ("dog_pen", descriptors.dog_pen),
    ] {
        if !(0.0..=1.0).contains(&v) {
            found.push((
                join(field, &format!("descriptors.{name}")),
                format!(
                    "{} is not a descriptor: descriptors are numbers in [0, 1]",
                    shown(v)
                ),
            ));
        }
    }
    let seeds_field = join(field, "seeds");
    let Some(s) = shape else {
        if seeds.is_empty() {
            found.push((seeds_field, "no trial seeds: nothing to replay".into()));
        }
        return found;
    };
    let trials = s.experiment.settings.trials as usize;
    // An archive's elite in a run that re-samples holds every evaluation's seeds.
    let resampled = matches!(rule, SeedRule::Some(_)) && !s.experiment.resampling.is_never();
    let evaluations_ok = if resampled {
        !seeds.is_empty() && seeds.len().is_multiple_of(trials)
    } else {
        seeds.len() == trials
    };
    if !evaluations_ok {
        let expected = if resampled {
            format!("a re-sampled elite has {trials} per evaluation")
        } else {
            format!("the run evaluates every swarm on {trials}")
        };
        found.push((
            seeds_field,
            format!("{} trial seeds; {expected}", seeds.len()),
        ));
        return found;
    }
    let owner = match rule {
        SeedRule::Any => return found,
        SeedRule::Exactly { generation, index } => Some((generation, index)),
        SeedRule::Some(index) => index.owner(seeds[0]),
    };
    let master = s.experiment.seed;
    let training = &s.experiment.training;
    let ok = owner.is_some_and(|(g, i)| {
        (0..trials).all(|t| {
            seeds[t] == generation_trial_seed(master, training, g as u64, i as u64, t as u64)
        })
    });
    if !ok {
        let whose = match rule {
            SeedRule::Exactly { generation, index } => {
                format!("individual {index} of generation {generation}")
            }
            _ => "any individual the run has evaluated".to_string(),
        };
        found.push((
            seeds_field,
            format!("these are not the trial seeds of {whose} (seed {master})"),
        ));
        return found;
    }
    if let (SeedRule::Some(index), Some((born, _))) = (rule, owner) {
        let rounds = seeds.len() / trials - 1;
        let generations = index.last() - born;
        if rounds > generations as usize {
            found.push((
                seeds_field,
                format!(
                    "{rounds} re-evaluations of an elite of generation {born}: at most one a generation, {generations} by generation {}",
                    index.last()
                ),
            ));
            return found;
        }
        let first = seeds[0];
        for round in 1..=rounds {
            let block = &seeds[round * trials..(round + 1) * trials];
            let (r, first) = (round as u64, first);
            let right = match training.common_grid() {
                Some(grid) => block.iter().enumerate().all(|(t, &seed)| {
                    is_common_resample_seed(master, grid, first, r, t as u64, seed)
                }),
                None => block
                    .iter()
                    .enumerate()
                    .all(|(t, &seed)| seed == resample_seed(master, first, r, t as u64)),
            };
            if !right {
                found.push((
                    seeds_field.clone(),
                    format!(
                        "seeds {}–{} are not those of re-evaluation {round} (seed {master})",
                        round * trials,
                        (round + 1) * trials - 1
                    ),
                ));
                break;
            }
        }
    }
    found
}

/// Problems with the environment an individual or elite at `field` records (docs/MODEL.md
/// §19): under a run's QED training, the levels its first trial seed draws; in any other
/// run, none. Without a run, only the archive's grid can check it.
pub fn environment_problems(
    field: &str,
    environment: &[u32],
    seeds: &[u64],
    shape: Option<&RunShape>,
) -> Vec<Found> {
    let Some(s) = shape else {
        return Vec::new();
    };
    let at = join(field, "environment");
    let expected = s.experiment.training.evaluation_environment(seeds);
    if environment == expected.as_slice() {
        return Vec::new();
    }
    let message = if expected.is_empty() {
        "the run is not QED: its evaluations record no environment".to_string()
    } else {
        format!("{environment:?} is not the environment its first trial seed draws, {expected:?}")
    };
    vec![(at, message)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(found: &[Found]) -> Vec<&str> {
        found.iter().map(|(f, _)| f.as_str()).collect()
    }

    #[test]
    fn weights_fitness_and_descriptors_out_of_range_are_each_named() {
        let mut w = vec![0.0; GENES];
        w[3] = 7.5;
        w[9] = f64::NAN;
        let genome = Genome::Weights(w);
        let d = Descriptors {
            dog_dog: 0.2,
            dog_sheep: f64::INFINITY,
            dog_pen: -0.1,
        };
        let found = scored_problems("p", &genome, f64::NAN, &d, &[], None, SeedRule::Any);
        assert_eq!(
            fields(&found),
            [
                "p.genome[3]",
                "p.genome[9]",
                "p.fitness",
                "p.descriptors.dog_sheep",
                "p.descriptors.dog_pen",
                "p.seeds"
            ]
        );
        assert_eq!(shown(1e300), "1e300");
        assert_eq!(shown(-0.25), "-0.25");
        assert_eq!(shown(4294967296.0), "4294967296");
        let short = Genome::Weights(vec![0.0; GENES - 1]);
        assert_eq!(fields(&genome_problems(&short, "g", None)), ["g"]);
    }
}

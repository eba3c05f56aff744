//! What the files of a run must hold beyond what parsing them guarantees: one check per
//! kind of file, used when the file is written (a problem there is a bug) and when it is
//! read back (a problem there is damage). Each check lists every problem it finds as a
//! dotted field and a message; `located` places them in the file's text.
//!
//! The checks hold a file to the run it belongs to: genomes the length the swarm needs,
//! weights in [−1, 1], allocation indices inside the reference archive, fitness and
//! descriptors finite in [0, 1], cells inside the grid, unique, in order and where their
//! descriptors put them, seeds the trial seeds the run derived, and counts of generations
//! and evaluations that follow from the settings.

use super::experiment_file::{Experiment, name_problem};
use super::metrics_file::MetricsRecord;
use super::ron_file::{FileError, Problem};
use super::run_dir::{Checkpoint, MetricsRow};
use crate::evo::algorithm::{GenomeKind, Search};
use crate::evo::resampling::resample_seed;
use crate::evo::{Archive, Genome, Individual, trial_seed};
use crate::sim::Descriptors;
use crate::sim::network::GENES;
use crate::sim::rng::mix;
use std::collections::HashMap;
use std::path::Path;

/// A problem found: the dotted field it is in ("" for the file as a whole) and what is wrong.
pub type Found = (String, String);

/// At most this many problems are reported of one file; the rest are counted.
const REPORTED: usize = 25;

/// The problems as a `FileError` of `path`, each placed where `text` writes its field.
pub fn located<T>(path: &Path, text: &str, found: Vec<Found>, value: T) -> Result<T, FileError> {
    let total = found.len();
    let mut problems: Vec<Problem> = found
        .into_iter()
        .take(REPORTED)
        .map(|(field, message)| {
            if field.is_empty() {
                Problem {
                    line: 0,
                    column: 0,
                    field: None,
                    message,
                }
            } else {
                Problem::located(text, field, message)
            }
        })
        .collect();
    if total > REPORTED {
        problems.push(Problem {
            line: 0,
            column: 0,
            field: None,
            message: format!("… and {} more problems", total - REPORTED),
        });
    }
    FileError::unless(path, problems, value)
}

/// What a run's genomes and results must fit: its experiment and, for allocation runs, its
/// reference archive.
#[derive(Clone, Copy, Debug)]
pub struct RunShape<'a> {
    pub experiment: &'a Experiment,
    pub reference: Option<&'a Archive>,
}

impl RunShape<'_> {
    /// The elites an allocation may index.
    pub fn reference_size(&self) -> usize {
        self.reference.map_or(0, Archive::size)
    }

    fn kind(&self) -> GenomeKind {
        self.experiment.algorithm.genome_kind()
    }

    fn dogs(&self) -> usize {
        self.experiment.scene.dogs.count as usize
    }
}

/// Where the seeds of an individual must come from.
#[derive(Clone, Copy)]
enum SeedRule<'a> {
    /// Any seeds, as long as there are some (an archive of another run's elites).
    Any,
    /// Individual `index` of `generation`: its trials' seeds are derived from those.
    Exactly { generation: u32, index: u32 },
    /// Any individual of generations 1 to the index's last.
    Some(&'a SeedIndex),
}

/// The first trial seed of every individual a run has evaluated, and whose it is.
pub struct SeedIndex {
    first: HashMap<u64, (u32, u32)>,
    /// The last generation indexed.
    last: u32,
}

impl SeedIndex {
    /// The individuals of generations 1 to `generations` of a run of `experiment`.
    pub fn new(experiment: &Experiment, generations: u32) -> Self {
        let population = experiment.settings.population;
        let mut first = HashMap::with_capacity((generations * population) as usize);
        for g in 1..=generations {
            for i in 0..population {
                first.insert(trial_seed(experiment.seed, g as u64, i as u64, 0), (g, i));
            }
        }
        SeedIndex {
            first,
            last: generations,
        }
    }
}

/// A number as a message shows it: as written, unless so large or small that it would run
/// to hundreds of digits (1e300 is shown so, not in full).
pub fn shown(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-6..1e15).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

fn join(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else if name.starts_with('[') {
        format!("{prefix}{name}")
    } else {
        format!("{prefix}.{name}")
    }
}

/// Problems with an experiment as a run directory stores it, its scene included.
pub fn experiment_problems(e: &Experiment) -> Vec<Found> {
    let mut found: Vec<Found> = Vec::new();
    if let Some(message) = name_problem(&e.name) {
        found.push(("name".into(), message));
    }
    if let Some(message) = e.resampling.problem_for(e.algorithm) {
        found.push(("resampling".into(), message));
    }
    for (field, message) in e.settings.problems() {
        found.push((join("settings", &field), message));
    }
    for p in e.scene.problems() {
        found.push((join("scene", &p.field), p.message));
    }
    found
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
fn scored_problems(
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
        SeedRule::Some(index) => index.first.get(&seeds[0]).copied(),
    };
    let master = s.experiment.seed;
    let ok = owner.is_some_and(|(g, i)| {
        (0..trials).all(|t| seeds[t] == trial_seed(master, g as u64, i as u64, t as u64))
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
        let generations = index.last - born;
        if rounds > generations as usize {
            found.push((
                seeds_field,
                format!(
                    "{rounds} re-evaluations of an elite of generation {born}: at most one a generation, {generations} by generation {}",
                    index.last
                ),
            ));
            return found;
        }
        let first = seeds[0];
        for round in 1..=rounds {
            let block = &seeds[round * trials..(round + 1) * trials];
            let expected =
                (0..trials).map(|t| resample_seed(master, first, round as u64, t as u64));
            if !block.iter().copied().eq(expected) {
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

/// Problems with an archive at `field`: its grid, its cells, its elites. With a run's
/// shape, the grid must be the run's and the elites' seeds must be of its first
/// `generations` generations.
pub fn archive_problems(
    archive: &Archive,
    field: &str,
    run: Option<(&RunShape, &SeedIndex)>,
) -> Vec<Found> {
    let mut found = Vec::new();
    let bins = archive.bins;
    let bins_field = join(field, "bins");
    if let Some((s, _)) = run
        && bins != s.experiment.settings.bins
    {
        found.push((
            bins_field,
            format!(
                "{bins} bins per axis, but the run's settings have {}",
                s.experiment.settings.bins
            ),
        ));
        return found;
    }
    if !(1..=1000).contains(&bins) {
        found.push((bins_field, format!("{bins} bins per axis: from 1 to 1000")));
        return found;
    }
    let elites = archive.elites();
    for (k, e) in elites.iter().enumerate() {
        let at = join(field, &format!("elites[{k}]"));
        if e.cell.iter().any(|&c| c >= bins) {
            found.push((
                join(&at, "cell"),
                format!("cell {:?} is outside a grid of {bins} bins", e.cell),
            ));
        } else if e.descriptors.as_array().iter().all(|v| v.is_finite())
            && archive.cell_of(&e.descriptors) != e.cell
        {
            found.push((
                join(&at, "cell"),
                format!(
                    "the elite's descriptors belong in cell {:?}, not {:?}",
                    archive.cell_of(&e.descriptors),
                    e.cell
                ),
            ));
        }
        if k > 0 && elites[k - 1].cell >= e.cell {
            found.push((
                join(&at, "cell"),
                format!(
                    "cell {:?} after {:?}: cells are unique and in order",
                    e.cell,
                    elites[k - 1].cell
                ),
            ));
        }
        let (shape, rule) = match run {
            Some((s, index)) => (Some(s), SeedRule::Some(index)),
            None => (None, SeedRule::Any),
        };
        found.extend(scored_problems(
            &at,
            &e.genome,
            e.fitness,
            &e.descriptors,
            &e.seeds,
            shape,
            rule,
        ));
    }
    found
}

/// Problems with a reference archive: an archive whose elites are each one controller.
pub fn reference_problems(archive: &Archive) -> Vec<Found> {
    let mut found = archive_problems(archive, "", None);
    if archive.size() == 0 && found.is_empty() {
        found.push((
            "elites".into(),
            "no elites: a reference archive needs at least one controller".into(),
        ));
    }
    for (k, e) in archive.elites().iter().enumerate() {
        let field = format!("elites[{k}].genome");
        match &e.genome {
            Genome::Weights(w) if w.len() == GENES => {}
            Genome::Weights(w) => found.push((
                field,
                format!(
                    "has {} weights; a reference archive holds single controllers of {GENES} (from SHOM or MHOM runs)",
                    w.len()
                ),
            )),
            Genome::Allocation(_) => found.push((
                field,
                "is an allocation; a reference archive holds controllers (from SHOM or MHOM runs)"
                    .into(),
            )),
        }
    }
    found
}

/// Problems with the population of generation `generation` of a run, at `field`.
pub fn population_problems(
    population: &[Individual],
    field: &str,
    shape: &RunShape,
    generation: u32,
) -> Vec<Found> {
    let mut found = Vec::new();
    let wanted = shape.experiment.settings.population as usize;
    if population.len() != wanted {
        found.push((
            field.to_string(),
            format!(
                "{} individuals; the run's population is {wanted}",
                population.len()
            ),
        ));
    }
    for (i, ind) in population.iter().enumerate() {
        found.extend(scored_problems(
            &join(field, &format!("[{i}]")),
            &ind.genome,
            ind.fitness,
            &ind.descriptors,
            &ind.seeds,
            Some(shape),
            SeedRule::Exactly {
                generation,
                index: i as u32,
            },
        ));
    }
    found
}

/// Problems with a population that may belong to no run: each individual on its own.
pub fn loose_population_problems(population: &[Individual]) -> Vec<Found> {
    let mut found = Vec::new();
    for (i, ind) in population.iter().enumerate() {
        found.extend(scored_problems(
            &format!("[{i}]"),
            &ind.genome,
            ind.fitness,
            &ind.descriptors,
            &ind.seeds,
            None,
            SeedRule::Any,
        ));
    }
    found
}

/// Problems with a checkpoint of a run: its state against the settings, and its history
/// against its state.
pub fn checkpoint_problems(c: &Checkpoint, shape: &RunShape) -> Vec<Found> {
    let mut found = Vec::new();
    let settings = &shape.experiment.settings;
    let evolution = &c.evolution;
    let g = evolution.generation;
    if !(1..=settings.generations).contains(&g) {
        found.push((
            "evolution.generation".into(),
            format!(
                "generation {g} of a run of {} generations",
                settings.generations
            ),
        ));
        // Nothing else can be held to a generation the run never reaches.
        return found;
    }
    let budget = EvaluationBudget::of(shape.experiment);
    if let Some(message) = budget.problem(g, evolution.evaluations) {
        found.push(("evolution.evaluations".into(), message));
    }
    if evolution.rng.is_degenerate() {
        found.push((
            "evolution.rng".into(),
            "the generator's state is all zeros, which it never reaches".into(),
        ));
    }
    found.extend(population_problems(
        &evolution.population,
        "evolution.population",
        shape,
        g,
    ));
    let index = SeedIndex::new(shape.experiment, g);
    let archive = archive_problems(
        &evolution.archive,
        "evolution.archive",
        Some((shape, &index)),
    );
    let archive_ok = archive.is_empty();
    found.extend(archive);
    let search = shape.experiment.algorithm.search();
    if archive_ok
        && search == Search::Ssga
        && evolution.archive != Archive::projection(settings.bins, &evolution.population)
    {
        found.push((
            "evolution.archive".into(),
            "an SSGA run's archive is its population's projection, and this is not".into(),
        ));
    }
    found.extend(history_problems(&c.history, g, &budget));
    if found.is_empty()
        && let Some(last) = c.history.last()
        && last.metrics != evolution.metrics_of(search)
    {
        found.push((
            format!("history[{}].metrics", c.history.len() - 1),
            "the last generation's metrics are not those of the state the checkpoint holds".into(),
        ));
    }
    found
}

/// A digest of everything an archive holds, from the numbers' bits (not from any file
/// format): two archives with the same digest hold the same elites, as sure as 64 bits
/// make it.
pub fn archive_digest(archive: &Archive) -> u64 {
    let mut h = mix(archive.bins as u64);
    let mut add = |word: u64| h = mix(h ^ word);
    for e in archive.elites() {
        e.cell.iter().for_each(|&c| add(c as u64));
        match &e.genome {
            Genome::Weights(w) => {
                add(0);
                w.iter().for_each(|g| add(g.to_bits()));
            }
            Genome::Allocation(a) => {
                add(1);
                a.iter().for_each(|&i| add(i as u64));
            }
        }
        add(e.fitness.to_bits());
        e.descriptors
            .as_array()
            .iter()
            .for_each(|d| add(d.to_bits()));
        e.seeds.iter().for_each(|&s| add(s));
    }
    h
}

/// What a run's evaluations after each generation may be (docs/MODEL.md §9–10).
pub struct EvaluationBudget {
    population: u64,
    /// At most this many re-evaluations a generation: none, or one per cell.
    resamples: u64,
    budget: Option<u64>,
}

impl EvaluationBudget {
    pub fn of(e: &Experiment) -> Self {
        let s = &e.settings;
        EvaluationBudget {
            population: s.population as u64,
            resamples: if e.resampling.is_never() {
                0
            } else {
                (s.bins as u64).pow(3)
            },
            budget: s.evaluations,
        }
    }

    /// Why `evaluations` cannot be the count after generation `g`, if it cannot: each
    /// generation evaluates `population` and re-evaluates at most one elite per cell from
    /// generation 2.
    pub fn problem(&self, g: u32, evaluations: u64) -> Option<String> {
        let least = g as u64 * self.population;
        let most = least + (g as u64 - 1) * self.resamples;
        if self.resamples == 0 && evaluations != least {
            Some(format!(
                "{evaluations} evaluations after {g} generations of {}: there are {least}",
                self.population
            ))
        } else if !(least..=most).contains(&evaluations) {
            Some(format!(
                "{evaluations} evaluations after {g} generations of {} with re-sampling: from {least} to {most}",
                self.population
            ))
        } else {
            None
        }
    }

    /// Why a generation cannot take a run from `before` to `after` evaluations, if it
    /// cannot.
    fn step_problem(&self, before: u64, after: u64) -> Option<String> {
        let (least, most) = (
            before + self.population,
            before + self.population + self.resamples,
        );
        (!(least..=most).contains(&after)).then(|| {
            format!(
                "{after} evaluations after {before}: a generation spends from {} to {}",
                self.population,
                self.population + self.resamples
            )
        })
    }

    /// Why a run at `evaluations` could not have gone on past this generation, if it could
    /// not: a budget reached ends the run.
    fn exhausted(&self, evaluations: u64) -> Option<String> {
        let b = self.budget?;
        (evaluations >= b)
            .then(|| format!("{evaluations} evaluations reach the budget of {b}, which ends the run, yet it went on"))
    }
}

/// Problems with a run's history of `generations` generations.
fn history_problems(
    history: &[MetricsRow],
    generations: u32,
    budget: &EvaluationBudget,
) -> Vec<Found> {
    let mut found = Vec::new();
    if history.len() != generations as usize {
        found.push((
            "history".into(),
            format!(
                "{} generations of metrics for a state after {generations}",
                history.len()
            ),
        ));
    }
    let mut elapsed = 0.0;
    let mut before = 0;
    for (k, row) in history.iter().enumerate() {
        let at = format!("history[{k}]");
        let m = &row.metrics;
        let g = k as u32 + 1;
        if m.generation != g {
            found.push((
                format!("{at}.metrics.generation"),
                format!("generation {} where generation {g} belongs", m.generation),
            ));
        }
        let problem = budget.problem(g, m.evaluations).or_else(|| {
            (k > 0)
                .then(|| {
                    budget
                        .step_problem(before, m.evaluations)
                        .or(budget.exhausted(before))
                })
                .flatten()
        });
        if let Some(message) = problem {
            found.push((format!("{at}.metrics.evaluations"), message));
        }
        before = m.evaluations;
        for (name, v) in [
            ("max_fitness", m.max_fitness),
            ("mean_fitness", m.mean_fitness),
        ] {
            if !(0.0..=1.0).contains(&v) {
                found.push((
                    format!("{at}.metrics.{name}"),
                    format!("{} is not a fitness in [0, 1]", shown(v)),
                ));
            }
        }
        if !(m.qd_score.is_finite() && m.qd_score >= 0.0 && m.qd_score <= m.archive_size as f64) {
            found.push((
                format!("{at}.metrics.qd_score"),
                format!(
                    "{} is not a QD score of {} cells",
                    m.qd_score, m.archive_size
                ),
            ));
        }
        if !(row.elapsed_s.is_finite() && row.elapsed_s >= elapsed) {
            found.push((
                format!("{at}.elapsed_s"),
                format!(
                    "{} s is not a time since the start that follows {elapsed} s",
                    row.elapsed_s
                ),
            ));
        } else {
            elapsed = row.elapsed_s;
        }
    }
    found
}

/// Problems with a run's `metrics.csv` against its checkpoint's history. The two are
/// written one after the other (the checkpoint first), so a run stopped between them has a
/// file one generation behind, and a run read while it runs may have moved on between the
/// reads, one generation ahead; their common rows must agree. A finished run's
/// (`complete`) file holds the history exactly.
pub fn metrics_agreement(
    rows: &[MetricsRecord],
    history: &[MetricsRow],
    complete: bool,
) -> Vec<Problem> {
    let mut problems = Vec::new();
    let slack = usize::from(!complete);
    if rows.len() > history.len() + slack || rows.len() + slack < history.len() {
        problems.push(Problem {
            line: 0,
            column: 0,
            field: None,
            message: format!(
                "{} generations, but the checkpoint holds {}",
                rows.len(),
                history.len()
            ),
        });
    }
    for (k, (row, kept)) in rows.iter().zip(history).enumerate() {
        if *row != MetricsRecord::of(kept) {
            problems.push(Problem {
                line: k + 2,
                column: 1,
                field: None,
                message: format!(
                    "generation {} is not as the checkpoint records it",
                    row.generation
                ),
            });
            if problems.len() >= REPORTED {
                break;
            }
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    fn archive(text: &str) -> Archive {
        ron::from_str(text).unwrap()
    }

    fn fields(found: &[Found]) -> Vec<&str> {
        found.iter().map(|(f, _)| f.as_str()).collect()
    }

    #[test]
    fn an_elite_out_of_its_cell_or_out_of_order_is_named() {
        let elite = |cell: &str, d: f64| {
            format!(
                "(cell: ({cell}), genome: Weights([{}]), fitness: 0.5, descriptors: (dog_dog: {d}, dog_sheep: 0.1, dog_pen: 0.1), seeds: [1])",
                vec!["0.0"; GENES].join(", ")
            )
        };
        let good = archive(&format!("(bins: 9, elites: [{}])", elite("0, 0, 0", 0.05)));
        assert!(archive_problems(&good, "", None).is_empty());
        let misplaced = archive(&format!("(bins: 9, elites: [{}])", elite("5, 0, 0", 0.05)));
        let found = archive_problems(&misplaced, "", None);
        assert_eq!(fields(&found), ["elites[0].cell"]);
        assert!(found[0].1.contains("belong in cell [0, 0, 0]"), "{found:?}");
        let outside = archive(&format!("(bins: 9, elites: [{}])", elite("99, 0, 0", 0.05)));
        assert!(
            archive_problems(&outside, "x", None)[0]
                .1
                .contains("outside a grid of 9")
        );
        let twice = archive(&format!(
            "(bins: 9, elites: [{}, {}])",
            elite("0, 0, 0", 0.05),
            elite("0, 0, 0", 0.06)
        ));
        assert_eq!(
            fields(&archive_problems(&twice, "", None)),
            ["elites[1].cell"]
        );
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

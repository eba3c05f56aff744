//! Reading what `sheepdog batch` wrote, as the report compares it: every experiment and run
//! under a directory (found by `runs`), whatever subset exists, each run's metrics, final
//! archive and corrected metrics, with what is missing said rather than guessed; and the
//! metrics the study compares.

use crate::analysis::measure::corrected::CorrectedMetrics;
use crate::analysis::runs::{Scope, difficulty_rank, layout};
use crate::evo::{Algorithm, Archive, Resampling, SearchName, Variant};
use crate::experiment::run::archive::ARCHIVE;
use crate::experiment::run::dir::RunDir;
use crate::experiment::run::experiment::EXPERIMENT;
use crate::experiment::run::metrics::METRICS;
use crate::sim::Scene;
use crate::sim::environment::Training;
use anyhow::{Result, bail};
use std::path::{Path, PathBuf};

pub use crate::experiment::run::metrics::{MetricsRecord, read_metrics};

#[derive(Clone, Debug)]
pub struct RunResults {
    pub dir: PathBuf,
    pub metrics: Vec<MetricsRecord>,
    /// The final archive, for finished runs.
    pub archive: Option<Archive>,
    /// The corrected metrics (docs/MODEL.md §18), once measured.
    pub corrected: Option<CorrectedMetrics>,
}

impl RunResults {
    pub fn last(&self) -> &MetricsRecord {
        self.metrics
            .last()
            .expect("runs are read with at least one generation")
    }
}

#[derive(Clone, Debug)]
pub struct ExperimentResults {
    pub name: String,
    pub algorithm: Algorithm,
    pub resampling: Resampling,
    /// A search run elsewhere that the experiment's runs record (docs/MODEL.md §17).
    pub search: Option<SearchName>,
    /// How its runs were trained: in one scene, randomised, QED (docs/MODEL.md §19).
    pub training: Training,
    pub difficulty: String,
    /// The scene its runs evolved in (named `difficulty`).
    pub scene: Scene,
    /// Generations the experiment asks for.
    pub generations: u32,
    /// The budget of evaluations that may end its runs sooner.
    pub budget: Option<u64>,
    pub runs: Vec<RunResults>,
}

impl ExperimentResults {
    pub fn variant(&self) -> Variant {
        Variant {
            algorithm: self.algorithm,
            resampling: self.resampling,
            search: self.search,
            training: self.training.kind(),
        }
    }

    /// Runs with a final archive (which only a finished run writes).
    pub fn finished_runs(&self) -> usize {
        self.runs.iter().filter(|r| r.archive.is_some()).count()
    }

    /// Each run's value of a metric at its last generation (a corrected metric: of each
    /// run that has it).
    pub fn finals(&self, metric: Metric) -> Vec<f64> {
        self.runs
            .iter()
            .filter_map(|r| match &r.corrected {
                Some(c) if metric.is_corrected() => metric.of_corrected(c),
                _ => metric.of(r.last()),
            })
            .collect()
    }

    /// The runs' final archives merged cell by cell, the best kept.
    pub fn merged_archive(&self) -> Option<Archive> {
        let mut archives = self.runs.iter().filter_map(|r| r.archive.as_ref());
        let mut merged = archives.next()?.clone();
        for a in archives {
            merged.merge(a).ok()?;
        }
        Some(merged)
    }
}

/// The metrics the study compares: the four of a run's metrics.csv, and the three that
/// `sheepdog robustness` measures (docs/MODEL.md §15), which metrics.csv does not hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    ArchiveSize,
    MaxFitness,
    QdScore,
    UniqueBehaviours,
    /// The champion's fitness on fresh unperturbed trials.
    ReevaluatedFitness,
    /// Per run, the median over perturbations of nominal − perturbed fitness.
    FaultImpact,
    /// Per run, the median over perturbations of the recovered fitness.
    RecoveredFitness,
    /// Per run, the median perturbed fitness over the perturbations some run of its
    /// difficulty was trained in (docs/MODEL.md §19).
    HeldInFitness,
    /// Per run, the median perturbed fitness over the perturbations no run of its
    /// difficulty was trained in.
    HeldOutFitness,
    /// Per run, the median recovered fitness over those held-out perturbations.
    HeldOutRecovered,
    /// Per run, the median over perturbations of oracle − perturbed fitness: what its
    /// archive or population holds beyond its champion (docs/MODEL.md §15).
    HeldByArchive,
    /// Per run, the mean over its perturbations whose oracle gain is at least 0.1 of
    /// (recovered − perturbed) / (oracle − perturbed): what its recovery search realised.
    RealisedFraction,
    /// The three archive metrics of the final candidates re-evaluated on fresh trials and
    /// re-inserted into an empty grid (docs/MODEL.md §18), from corrected.ron.
    CorrectedArchiveSize,
    CorrectedMaxFitness,
    CorrectedQdScore,
}

impl Metric {
    pub const ALL: [Metric; 4] = [
        Metric::ArchiveSize,
        Metric::MaxFitness,
        Metric::QdScore,
        Metric::UniqueBehaviours,
    ];

    pub fn of(self, r: &MetricsRecord) -> Option<f64> {
        match self {
            Metric::ArchiveSize => Some(r.archive_size as f64),
            Metric::MaxFitness => Some(r.max_fitness),
            Metric::QdScore => Some(r.qd_score),
            Metric::UniqueBehaviours => r.unique_behaviours,
            _ => None,
        }
    }

    /// The corrected counterpart of an archive metric.
    pub fn corrected(self) -> Option<Metric> {
        match self {
            Metric::ArchiveSize => Some(Metric::CorrectedArchiveSize),
            Metric::MaxFitness => Some(Metric::CorrectedMaxFitness),
            Metric::QdScore => Some(Metric::CorrectedQdScore),
            _ => None,
        }
    }

    pub fn is_corrected(self) -> bool {
        matches!(
            self,
            Metric::CorrectedArchiveSize | Metric::CorrectedMaxFitness | Metric::CorrectedQdScore
        )
    }

    pub fn of_corrected(self, c: &CorrectedMetrics) -> Option<f64> {
        match self {
            Metric::CorrectedArchiveSize => Some(c.archive_size as f64),
            Metric::CorrectedMaxFitness => Some(c.max_fitness),
            Metric::CorrectedQdScore => Some(c.qd_score),
            _ => None,
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Metric::ArchiveSize => "Archive size",
            Metric::MaxFitness => "Max fitness",
            Metric::QdScore => "QD score",
            Metric::UniqueBehaviours => "Unique behaviours",
            Metric::ReevaluatedFitness => "Re-evaluated max fitness",
            Metric::FaultImpact => "Fault impact (median)",
            Metric::RecoveredFitness => "Recovered fitness (median)",
            Metric::HeldInFitness => "Held-in perturbed fitness (median)",
            Metric::HeldOutFitness => "Held-out perturbed fitness (median)",
            Metric::HeldOutRecovered => "Held-out recovered fitness (median)",
            Metric::HeldByArchive => "Held by the archive (median)",
            Metric::RealisedFraction => "Realised fraction (mean)",
            Metric::CorrectedArchiveSize => "Corrected archive size",
            Metric::CorrectedMaxFitness => "Corrected max fitness",
            Metric::CorrectedQdScore => "Corrected QD score",
        }
    }

    /// The axis label, with its unit.
    pub fn axis(self) -> &'static str {
        match self {
            Metric::ArchiveSize => "archive size (filled cells)",
            Metric::MaxFitness => "max fitness (fraction of sheep penned)",
            Metric::QdScore => "QD score (sum of elite fitness)",
            Metric::UniqueBehaviours => "unique behaviours (controllers per swarm)",
            Metric::ReevaluatedFitness => "champion's fitness on fresh trials",
            Metric::FaultImpact => "fault impact (nominal − perturbed fitness)",
            Metric::RecoveredFitness => "recovered fitness (fraction of sheep penned)",
            Metric::HeldInFitness => "perturbed fitness, changes trained in",
            Metric::HeldOutFitness => "perturbed fitness, changes never trained in",
            Metric::HeldOutRecovered => "recovered fitness, changes never trained in",
            Metric::HeldByArchive => "oracle − perturbed fitness",
            Metric::RealisedFraction => "(recovered − perturbed) / (oracle − perturbed)",
            Metric::CorrectedArchiveSize => "corrected archive size (filled cells)",
            Metric::CorrectedMaxFitness => "corrected max fitness (fresh trials)",
            Metric::CorrectedQdScore => "corrected QD score (fresh trials)",
        }
    }

    pub fn key(self) -> &'static str {
        match self {
            Metric::ArchiveSize => "archive_size",
            Metric::MaxFitness => "max_fitness",
            Metric::QdScore => "qd_score",
            Metric::UniqueBehaviours => "unique_behaviours",
            Metric::ReevaluatedFitness => "reevaluated_fitness",
            Metric::FaultImpact => "fault_impact",
            Metric::RecoveredFitness => "recovered_fitness",
            Metric::HeldInFitness => "held_in_fitness",
            Metric::HeldOutFitness => "held_out_fitness",
            Metric::HeldOutRecovered => "held_out_recovered",
            Metric::HeldByArchive => "held_by_archive",
            Metric::RealisedFraction => "realised_fraction",
            Metric::CorrectedArchiveSize => "corrected_archive_size",
            Metric::CorrectedMaxFitness => "corrected_max_fitness",
            Metric::CorrectedQdScore => "corrected_qd_score",
        }
    }
}

/// The distinct difficulties among `names`, in the study's order (`difficulty_rank`).
pub fn ordered_difficulties<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut found: Vec<String> = names.map(str::to_string).collect();
    found.sort_by_key(|d| difficulty_rank(d));
    found.dedup();
    found
}

/// The distinct variants among `variants`, in the report's order (`Variant::rank`).
pub fn ordered_variants(variants: impl Iterator<Item = Variant>) -> Vec<Variant> {
    let mut found: Vec<Variant> = variants.collect();
    found.sort_by_key(|v| v.rank());
    found.dedup();
    found
}

#[derive(Clone, Debug)]
pub struct BatchResults {
    /// What the directory read was.
    pub scope: Scope,
    pub experiments: Vec<ExperimentResults>,
    /// Directories that looked like runs but held nothing readable yet.
    pub empty_runs: Vec<PathBuf>,
}

impl BatchResults {
    pub fn get(&self, variant: impl Into<Variant>, difficulty: &str) -> Option<&ExperimentResults> {
        let variant = variant.into();
        self.experiments
            .iter()
            .find(|e| e.variant() == variant && e.difficulty == difficulty)
    }

    /// The algorithms (with their re-sampling) that have runs, in the study's order.
    pub fn variants(&self) -> Vec<Variant> {
        let mut v: Vec<Variant> = self.experiments.iter().map(|e| e.variant()).collect();
        v.sort_by_key(|v| v.rank());
        v.dedup();
        v
    }

    /// One scene per difficulty, in the order of `difficulties`.
    pub fn scenes(&self) -> Vec<&Scene> {
        self.difficulties()
            .iter()
            .filter_map(|d| self.experiments.iter().find(|e| &e.difficulty == d))
            .map(|e| &e.scene)
            .collect()
    }

    pub fn difficulties(&self) -> Vec<String> {
        let mut d: Vec<String> = self
            .experiments
            .iter()
            .map(|e| e.difficulty.clone())
            .collect();
        d.sort_by_key(|n| difficulty_rank(n));
        d.dedup();
        d
    }
}

/// Reads every run under `dir` (`runs::run_dirs`), grouped into experiments by name: one run
/// from `evolve`, one experiment's `run-<k>/` directories, or a study from `batch`.
pub fn read_batch(dir: &Path) -> Result<BatchResults> {
    let mut experiments: Vec<ExperimentResults> = Vec::new();
    let mut empty_runs = Vec::new();
    let (scope, runs) = layout(dir)?;
    for rdir in runs {
        if !rdir.join(EXPERIMENT).exists() || !rdir.join(METRICS).exists() {
            empty_runs.push(rdir);
            continue;
        }
        let run = RunDir::new(&rdir);
        // Every file checked on its own and against the others before any is used.
        run.status()?;
        let e = run.experiment()?;
        let metrics = read_metrics(&rdir.join(METRICS))?;
        if metrics.is_empty() {
            empty_runs.push(rdir);
            continue;
        }
        let archive = if rdir.join(ARCHIVE).exists() {
            Some(run.archive()?)
        } else {
            None
        };
        let k = match experiments.iter().position(|x| x.name == e.name) {
            Some(k) => k,
            None => {
                experiments.push(ExperimentResults {
                    name: e.name.clone(),
                    algorithm: e.algorithm,
                    resampling: e.resampling,
                    search: e.search,
                    training: e.training.clone(),
                    difficulty: e.scene.name.clone(),
                    scene: e.scene.clone(),
                    generations: e.settings.generations,
                    budget: e.settings.evaluations,
                    runs: Vec::new(),
                });
                experiments.len() - 1
            }
        };
        let results = &mut experiments[k];
        let variant = e.variant();
        if results.variant() != variant || results.difficulty != e.scene.name {
            bail!(
                "{}: experiment `{}` is {} on {} here but {} on {} in {}",
                rdir.display(),
                e.name,
                variant,
                e.scene.name,
                results.variant(),
                results.difficulty,
                results.runs[0].dir.display()
            );
        }
        let corrected = if archive.is_some() {
            crate::analysis::measure::corrected::read(&rdir)?
        } else {
            None
        };
        results.runs.push(RunResults {
            dir: rdir,
            metrics,
            archive,
            corrected,
        });
    }
    experiments.sort_by_key(|e| (difficulty_rank(&e.difficulty), e.variant().rank()));
    Ok(BatchResults {
        scope,
        experiments,
        empty_runs,
    })
}

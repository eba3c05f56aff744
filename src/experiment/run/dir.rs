//! A run directory as it is read: every file checked on its own and against the others
//! before any is used, and what the run is at.

use super::archive::{ARCHIVE, load_run_archive};
use super::checkpoint::{CHECKPOINT, Checkpoint, read_checkpoint};
use super::experiment::{EXPERIMENT, difference, load_run_experiment};
use super::metrics::{METRICS, metrics_agreement, read_metrics};
use super::population::{POPULATION, load_run_population};
use super::reference::{REFERENCE, archive_digest, load_reference};
use super::shape::RunShape;
use crate::evo::genome::GenomeKind;
use crate::evo::{Archive, Individual};
use crate::experiment::experiment_file::Experiment;
use crate::experiment::ron_file::FileError;
use std::path::{Path, PathBuf};

/// What a run in a directory is at.
#[derive(Clone, Debug, PartialEq)]
pub enum RunStatus {
    Empty,
    InProgress { generation: u32, generations: u32 },
    Finished,
}

pub struct RunDir {
    pub path: PathBuf,
}

/// What a run directory holds, every file checked on its own and against the others.
pub(super) struct Stored {
    pub(super) experiment: Experiment,
    pub(super) reference: Option<Archive>,
    pub(super) checkpoint: Checkpoint,
    /// Rows of `metrics.csv`: the checkpoint's generations, one fewer where a run stopped
    /// between writing the two, one more where another process is running the run.
    pub(super) metrics_rows: usize,
    /// `archive.ron` is written (and agrees with the checkpoint).
    pub(super) finished: bool,
}

impl RunDir {
    pub fn new(path: &Path) -> Self {
        RunDir {
            path: path.to_path_buf(),
        }
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// What the run is at. Every file is checked on its own and against the others: a
    /// damaged file is an error, not a status.
    pub fn status(&self) -> Result<RunStatus, FileError> {
        Ok(match self.stored()? {
            None => RunStatus::Empty,
            Some(s) if s.finished => RunStatus::Finished,
            Some(s) => RunStatus::InProgress {
                generation: s.checkpoint.evolution.generation,
                generations: s.experiment.settings.generations,
            },
        })
    }

    /// Everything the directory holds, every file checked; None when it holds no
    /// checkpoint (no run, or one killed before its first generation was saved).
    pub(super) fn stored(&self) -> Result<Option<Stored>, FileError> {
        if !self.file(CHECKPOINT).exists() {
            return Ok(None);
        }
        let experiment = self.experiment()?;
        let reference = match experiment.algorithm.genome_kind() {
            GenomeKind::Allocation => Some(self.reference()?),
            _ => None,
        };
        let shape = RunShape {
            experiment: &experiment,
            reference: reference.as_ref(),
        };
        let checkpoint = read_checkpoint(&self.file(CHECKPOINT), &shape)?;
        if let Some(started) = &checkpoint.started {
            if let Some(parts) = difference(&started.experiment, &experiment) {
                return Err(FileError::whole(
                    &self.file(EXPERIMENT),
                    format!(
                        "is not the experiment the run was started on ({parts} differ from what checkpoint.ron records): it was edited since"
                    ),
                ));
            }
            if started.reference_digest != reference.as_ref().map(archive_digest) {
                return Err(FileError::whole(
                    &self.file(REFERENCE),
                    "is not the reference archive the run was started on (its digest differs from what checkpoint.ron records): it was edited since",
                ));
            }
        }
        let evolution = &checkpoint.evolution;
        let at_end = experiment
            .settings
            .finished_after(evolution.generation, evolution.evaluations);
        let finished = self.file(ARCHIVE).exists();
        let written_by = checkpoint.simulation_version;
        let of_other_version =
            |path: &Path, version: Option<u32>| one_version(path, version, written_by);
        if finished {
            let (archive, version) = self.checked_archive(&shape)?;
            let path = self.file(ARCHIVE);
            of_other_version(&path, version)?;
            if !at_end {
                return Err(FileError::whole(
                    &path,
                    format!(
                        "a finished run's archive, but the checkpoint is at generation {} of {} ({} evaluations)",
                        evolution.generation,
                        experiment.settings.generations,
                        evolution.evaluations
                    ),
                ));
            }
            if archive != evolution.archive {
                return Err(FileError::whole(
                    &path,
                    "is not the final archive that checkpoint.ron holds",
                ));
            }
            let path = self.file(POPULATION);
            if !path.exists() {
                return Err(FileError::whole(
                    &path,
                    "is missing: a finished run writes it before archive.ron",
                ));
            }
            let (population, version) = self.checked_population(&shape)?;
            of_other_version(&path, version)?;
            if population != evolution.population {
                return Err(FileError::whole(
                    &path,
                    "is not the final population that checkpoint.ron holds",
                ));
            }
        }
        let path = self.file(METRICS);
        let rows = if path.exists() {
            read_metrics(&path)?
        } else {
            Vec::new()
        };
        let problems = metrics_agreement(&rows, &checkpoint.history, finished);
        if !problems.is_empty() {
            return Err(FileError { path, problems });
        }
        let metrics_rows = rows.len();
        Ok(Some(Stored {
            experiment,
            reference,
            checkpoint,
            metrics_rows,
            finished,
        }))
    }

    pub fn experiment(&self) -> Result<Experiment, FileError> {
        load_run_experiment(&self.file(EXPERIMENT))
    }

    /// The checkpoint, checked against the run's experiment and reference archive.
    pub fn checkpoint(&self) -> Result<Checkpoint, FileError> {
        self.with_shape(|shape| read_checkpoint(&self.file(CHECKPOINT), shape))
    }

    /// The final archive, checked against the run's experiment and reference archive.
    pub fn archive(&self) -> Result<Archive, FileError> {
        self.with_shape(|shape| self.checked_archive(shape).map(|(a, _)| a))
    }

    /// The final population, checked against the run's experiment and reference archive.
    pub fn population(&self) -> Result<Vec<Individual>, FileError> {
        self.with_shape(|shape| self.checked_population(shape).map(|(p, _)| p))
    }

    /// The final archive, as `archive`, and the simulation version of the build that wrote
    /// the finished run: its checkpoint's, which the archive must match where it records
    /// one.
    pub fn archive_written_by(&self) -> Result<(Archive, u32), FileError> {
        let (archive, recorded) = self.with_shape(|shape| self.checked_archive(shape))?;
        let written_by = self.checkpoint()?.simulation_version;
        one_version(&self.file(ARCHIVE), recorded, written_by)?;
        Ok((archive, written_by))
    }

    /// The simulation version of the build that wrote the finished run, as
    /// `archive_written_by` checks it.
    pub fn simulation_version(&self) -> Result<u32, FileError> {
        self.archive_written_by().map(|(_, v)| v)
    }

    /// `read` given what the run's files must fit: its experiment, and the size of its
    /// reference archive (allocation runs).
    fn with_shape<T>(
        &self,
        read: impl FnOnce(&RunShape) -> Result<T, FileError>,
    ) -> Result<T, FileError> {
        let experiment = self.experiment()?;
        let reference = match experiment.algorithm.genome_kind() {
            GenomeKind::Allocation => Some(self.reference()?),
            _ => None,
        };
        read(&RunShape {
            experiment: &experiment,
            reference: reference.as_ref(),
        })
    }

    pub fn reference(&self) -> Result<Archive, FileError> {
        load_reference(&self.file(REFERENCE))
    }

    fn checked_archive(&self, shape: &RunShape) -> Result<(Archive, Option<u32>), FileError> {
        load_run_archive(&self.file(ARCHIVE), shape)
    }

    fn checked_population(
        &self,
        shape: &RunShape,
    ) -> Result<(Vec<Individual>, Option<u32>), FileError> {
        load_run_population(&self.file(POPULATION), shape)
    }
}

/// A final file that records another simulation version than the run's checkpoint is not
/// of the run.
fn one_version(path: &Path, recorded: Option<u32>, written_by: u32) -> Result<(), FileError> {
    match recorded {
        Some(v) if v != written_by => Err(FileError::whole(
            path,
            format!(
                "records simulation version {v}, but checkpoint.ron was written by version {written_by}: they are not of one run"
            ),
        )),
        _ => Ok(()),
    }
}

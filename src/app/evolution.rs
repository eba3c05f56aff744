//! Evolution in the background: a thread runs (or watches) a run and sends a snapshot
//! after every generation; the app polls the channel each frame and never waits for it.

use crate::evo::genome::GenomeKind;
use crate::evo::{Archive, Elite};
use crate::experiment::run::checkpoint::CHECKPOINT;
use crate::experiment::run::dir::RunDir;
use crate::experiment::run::metrics::MetricsRow;
use crate::experiment::run::reference::reference_controllers;
use crate::experiment::run::running::RunControl;
use crate::experiment::{Experiment, RunOptions, RunOutcome};
use crate::sim::network::Weights;
use bevy::prelude::*;
use crossbeam_channel::{Receiver, Sender, unbounded};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, SystemTime};

/// What a background run tells the app.
pub enum EvolutionMessage {
    /// The run's experiment and reference controllers, before its first generation.
    Started {
        experiment: Box<Experiment>,
        reference: Arc<Vec<Weights>>,
        dir: PathBuf,
    },
    /// Metrics so far (all rows when watching a directory, one when running) and the archive.
    Generation {
        rows: Vec<MetricsRow>,
        archive: Arc<Archive>,
    },
    Finished,
    Stopped,
    Failed(String),
}

/// The link to the background thread.
#[derive(Resource)]
pub struct EvolutionLink {
    pub receiver: Receiver<EvolutionMessage>,
    pub control: Arc<RunControl>,
    /// Watching a directory rather than running.
    pub watching: bool,
}

impl EvolutionLink {
    pub fn pause(&self, paused: bool) {
        self.control.paused.store(paused, Ordering::Relaxed);
    }

    pub fn stop(&self) {
        self.control.stopped.store(true, Ordering::Relaxed);
    }
}

impl Drop for EvolutionLink {
    fn drop(&mut self) {
        self.stop();
    }
}

/// Everything the app knows of the run it shows.
#[derive(Resource, Default)]
pub struct EvolutionView {
    pub experiment: Option<Experiment>,
    pub reference: Arc<Vec<Weights>>,
    pub dir: Option<PathBuf>,
    pub history: Vec<MetricsRow>,
    pub archive: Option<Arc<Archive>>,
    pub status: String,
    /// What went wrong with the run shown (a file that cannot be read, a run that failed),
    /// shown in the controls until another run starts.
    pub error: Option<String>,
    pub running: bool,
    pub paused: bool,
}

impl EvolutionView {
    pub fn best(&self) -> Option<&Elite> {
        self.archive.as_ref()?.best()
    }

    pub fn is_allocation(&self) -> bool {
        self.experiment
            .as_ref()
            .is_some_and(|e| e.algorithm.genome_kind() == GenomeKind::Allocation)
    }
}

/// Where the workbench's own runs go.
pub fn new_run_dir(e: &Experiment) -> PathBuf {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    PathBuf::from("runs").join(format!("{}-seed{}-{stamp}", e.name, e.seed))
}

/// Starts a run of `experiment` in `dir` on a background thread.
pub fn start_run(
    experiment: Experiment,
    reference: Option<Archive>,
    dir: PathBuf,
) -> EvolutionLink {
    let (tx, rx) = unbounded();
    let control = Arc::new(RunControl::default());
    let options = RunOptions {
        force: true,
        control: Some(control.clone()),
        ..Default::default()
    };
    std::thread::spawn(move || {
        let controllers = match &reference {
            Some(r) => match reference_controllers(r) {
                Ok(c) => c,
                Err(e) => {
                    let _ = tx.send(EvolutionMessage::Failed(format!("{e:#}")));
                    return;
                }
            },
            None => Vec::new(),
        };
        let _ = tx.send(EvolutionMessage::Started {
            experiment: Box::new(experiment.clone()),
            reference: Arc::new(controllers),
            dir: dir.clone(),
        });
        let result = RunDir::new(&dir).run(
            Some(&experiment),
            reference.as_ref(),
            &options,
            |row, evolution| {
                let _ = tx.send(EvolutionMessage::Generation {
                    rows: vec![row.clone()],
                    archive: Arc::new(evolution.archive.clone()),
                });
            },
        );
        let _ = tx.send(match result {
            Ok(RunOutcome::Finished) => EvolutionMessage::Finished,
            Ok(RunOutcome::Stopped { .. }) => EvolutionMessage::Stopped,
            Err(e) => EvolutionMessage::Failed(format!("{e:#}")),
        });
    });
    EvolutionLink {
        receiver: rx,
        control,
        watching: false,
    }
}

/// Watches a run directory written by `sheepdog evolve` or `batch`, finished or running:
/// sends its state now and again whenever its checkpoint changes.
pub fn watch_run(dir: PathBuf) -> EvolutionLink {
    let (tx, rx) = unbounded();
    let control = Arc::new(RunControl::default());
    let stop = control.clone();
    std::thread::spawn(move || {
        let run = RunDir::new(&dir);
        let opened = (|| -> anyhow::Result<(Experiment, Vec<Weights>)> {
            let e = run.experiment()?;
            let reference = match e.algorithm.genome_kind() {
                GenomeKind::Allocation => reference_controllers(&run.reference()?)?,
                _ => Vec::new(),
            };
            Ok((e, reference))
        })();
        let (experiment, reference) = match opened {
            Ok(v) => v,
            Err(e) => {
                let _ = tx.send(EvolutionMessage::Failed(format!(
                    "cannot open {}: {e:#}",
                    dir.display()
                )));
                return;
            }
        };
        let _ = tx.send(EvolutionMessage::Started {
            experiment: Box::new(experiment.clone()),
            reference: Arc::new(reference),
            dir: dir.clone(),
        });
        let mut seen: Option<SystemTime> = None;
        while !stop.stopped.load(Ordering::Relaxed) {
            let modified = modified(&dir.join(CHECKPOINT));
            if modified.is_some() && modified != seen {
                seen = modified;
                match run.checkpoint() {
                    Ok(c) => {
                        let done = experiment
                            .settings
                            .finished_after(c.evolution.generation, c.evolution.evaluations);
                        let sent = tx.send(EvolutionMessage::Generation {
                            rows: c.history,
                            archive: Arc::new(c.evolution.archive),
                        });
                        if sent.is_err() {
                            return;
                        }
                        if done {
                            let _ = tx.send(EvolutionMessage::Finished);
                            return;
                        }
                    }
                    // A checkpoint is replaced atomically, so a failed read is a real problem.
                    Err(e) => {
                        let _ = tx.send(EvolutionMessage::Failed(format!("{e}")));
                        return;
                    }
                }
            }
            std::thread::sleep(Duration::from_millis(500));
        }
    });
    EvolutionLink {
        receiver: rx,
        control,
        watching: true,
    }
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).ok()?.modified().ok()
}

/// A channel whose sending end is kept nowhere: for an app that shows a single elite.
pub fn idle_link() -> (EvolutionLink, Sender<EvolutionMessage>) {
    let (tx, rx) = unbounded();
    (
        EvolutionLink {
            receiver: rx,
            control: Arc::new(RunControl::default()),
            watching: true,
        },
        tx,
    )
}

/// Moves what the thread sent into the view, without ever blocking.
pub fn poll_evolution(link: Option<Res<EvolutionLink>>, mut view: ResMut<EvolutionView>) {
    let Some(link) = link else { return };
    while let Ok(message) = link.receiver.try_recv() {
        match message {
            EvolutionMessage::Started {
                experiment,
                reference,
                dir,
            } => {
                view.status = format!(
                    "{} on {}: starting",
                    experiment.algorithm, experiment.scene.name
                );
                view.experiment = Some(*experiment);
                view.error = None;
                view.reference = reference;
                view.dir = Some(dir);
                view.history.clear();
                view.archive = None;
                view.running = !link.watching;
            }
            EvolutionMessage::Generation { rows, archive } => {
                if link.watching {
                    view.history = rows;
                } else {
                    view.history.extend(rows);
                }
                view.archive = Some(archive);
                if let (Some(e), Some(last)) = (&view.experiment, view.history.last()) {
                    view.status = format!(
                        "{} on {}: generation {} of {}",
                        e.variant(),
                        e.scene.name,
                        last.metrics.generation,
                        e.settings.generations
                    );
                }
            }
            EvolutionMessage::Finished => {
                view.running = false;
                view.status = format!("{} (finished)", view.status.trim_end_matches(" (finished)"));
            }
            EvolutionMessage::Stopped => {
                view.running = false;
                view.status = format!("{} (stopped)", view.status);
            }
            EvolutionMessage::Failed(e) => {
                view.running = false;
                view.status = "error: see the controls".into();
                warn!("{e}");
                view.error = Some(e);
            }
        }
    }
}

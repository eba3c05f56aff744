//! The record button: the trial shown (and the compared one beside it) written as an
//! animated GIF, drawn as `sheepdog replay --animation` draws it, in a background thread
//! so that the window keeps running.

use super::compare::Comparison;
use super::simulation::Trial;
use crate::animation::{Animation, Style};
use crate::experiment::animation_file::{WrittenAnimation, write_animation};
use bevy::prelude::*;
use crossbeam_channel::{Receiver, TryRecvError};
use std::path::PathBuf;

#[derive(Resource)]
pub struct Recorder {
    /// Where animations are written.
    pub dir: PathBuf,
    job: Option<Receiver<Result<WrittenAnimation, String>>>,
    /// What the last recording did.
    pub message: Option<String>,
}

impl Default for Recorder {
    fn default() -> Self {
        Recorder {
            dir: PathBuf::from("animations"),
            job: None,
            message: None,
        }
    }
}

impl Recorder {
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// The file a trial's animation goes to: its seed, its perturbation, and whether it
    /// is compared.
    pub fn path_for(&self, trial: &Trial, compared: bool) -> PathBuf {
        let mut name = format!("trial-{}", trial.seed);
        if !trial.perturbed.perturbation.changes.is_empty() {
            name += &format!("-{}", trial.perturbed.perturbation.name);
        }
        if compared {
            name += "-compared";
        }
        self.dir.join(format!("{name}.gif"))
    }

    /// Starts writing the trial shown (from its start) and the compared one, if any.
    pub fn start(&mut self, trial: &Trial, comparison: &Comparison, trails: bool) {
        if self.busy() {
            return;
        }
        let mut panels = vec![trial.recording()];
        panels.extend(comparison.recording.clone());
        let path = self.path_for(trial, panels.len() > 1);
        let path = std::path::absolute(&path).unwrap_or(path);
        let animation = Animation {
            panels,
            style: Style {
                trail: if trails { Style::DEFAULT_TRAIL } else { 0 },
                ..Style::default()
            },
            every: Animation::DEFAULT_EVERY,
        };
        let (send, receive) = crossbeam_channel::bounded(1);
        std::thread::spawn(move || {
            let written = write_animation(&path, &animation).map_err(|e| format!("{e:#}"));
            let _ = send.send(written);
        });
        self.job = Some(receive);
        self.message = Some("recording…".into());
    }

    /// Takes the finished job's result, if it has finished.
    pub fn poll(&mut self) {
        let Some(job) = &self.job else { return };
        let outcome = match job.try_recv() {
            Ok(outcome) => outcome,
            Err(TryRecvError::Empty) => return,
            Err(TryRecvError::Disconnected) => Err("the recording thread stopped".into()),
        };
        self.job = None;
        self.message = Some(match outcome {
            Ok(w) => format!(
                "wrote {} ({} frames, {:.2} MB) and its sidecar {}",
                w.gif.display(),
                w.frames,
                w.bytes as f64 / 1e6,
                w.sidecar.display()
            ),
            Err(e) => format!("could not record: {e}"),
        });
    }
}

pub fn poll_recorder(mut recorder: ResMut<Recorder>) {
    recorder.poll();
}

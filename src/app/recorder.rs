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
    /// is compared; a number after them where that name is taken, so that no recording
    /// replaces another.
    pub fn path_for(&self, trial: &Trial, compared: bool) -> PathBuf {
        let mut name = format!("trial-{}", trial.seed);
        if !trial.perturbed.perturbation.changes.is_empty() {
            name += &format!("-{}", file_safe(&trial.perturbed.perturbation.name));
        }
        if compared {
            name += "-compared";
        }
        (1..)
            .map(|k| match k {
                1 => self.dir.join(format!("{name}.gif")),
                k => self.dir.join(format!("{name}-{k}.gif")),
            })
            .find(|p| !p.exists())
            .expect("some number is free")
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

/// `name` with anything but letters, digits, `-`, `_` and `.` made `_`.
fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

pub fn poll_recorder(mut recorder: ResMut<Recorder>) {
    recorder.poll();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::network::random_weights;
    use crate::sim::rng::Rng;
    use crate::sim::test_support::easy_scene;
    use crate::sim::{Simulator, Swarm};

    #[test]
    fn a_recording_never_takes_the_name_of_another() {
        let dir = tempfile::tempdir().unwrap();
        let recorder = Recorder {
            dir: dir.path().to_path_buf(),
            ..Recorder::default()
        };
        let scene = easy_scene();
        let swarm = Swarm::Networks(vec![random_weights(&mut Rng::new(1))]);
        let trial = Trial::new(
            Simulator::new(&scene),
            &swarm,
            vec![0; 20],
            7,
            String::new(),
        );
        let first = recorder.path_for(&trial, false);
        assert_eq!(first, dir.path().join("trial-7.gif"));
        std::fs::write(&first, b"taken").unwrap();
        assert_eq!(
            recorder.path_for(&trial, false),
            dir.path().join("trial-7-2.gif")
        );
        assert_eq!(
            recorder.path_for(&trial, true),
            dir.path().join("trial-7-compared.gif")
        );
        assert_eq!(file_safe("a/b c.d"), "a_b_c.d");
    }
}

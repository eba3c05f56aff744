//! The Controls panel: the experiment to evolve (scene, algorithm, re-sampling, training,
//! population, generations, seed, reference archive), start, pause and stop, and opening a
//! run directory; and the building of an `Experiment` from what the controls hold.

use crate::app::evolution::{EvolutionLink, EvolutionView, new_run_dir, start_run, watch_run};
use crate::app::showing::{ShowMode, Showing};
use crate::evo::{Algorithm, Keeps, Resampling};
use crate::experiment::Experiment;
use crate::experiment::environment_file::load_environments;
use crate::experiment::experiment_file::default_settings;
use crate::experiment::run::reference::load_reference;
use crate::experiment::scene_file::load_named_scene;
use crate::sim::environment::{Training, TrainingKind};
use bevy::prelude::*;
use bevy_egui::egui;
use std::path::PathBuf;

/// What the controls hold between frames.
#[derive(Resource)]
pub struct Controls {
    /// One of the shipped scenes…
    pub scene: String,
    /// …or a scene file, which wins when given.
    pub scene_file: String,
    pub algorithm: Algorithm,
    pub resampling: Resampling,
    /// One scene, randomised training or QED (docs/MODEL.md §19): in the shipped
    /// environments, or in the environment file given.
    pub training: TrainingKind,
    pub environments: String,
    pub population: u32,
    pub generations: u32,
    pub seed: u64,
    pub reference: String,
    pub open: String,
    pub message: Option<String>,
    /// The heatmap cell picked (plane, x bin, y bin).
    pub picked: Option<(usize, usize, usize)>,
}

impl Controls {
    /// Controls showing the experiment the workbench opened on.
    pub fn new(e: &Experiment) -> Self {
        let shipped = ["easy", "medium", "difficult"].contains(&e.scene.name.as_str());
        Controls {
            scene: if shipped {
                e.scene.name.clone()
            } else {
                "easy".into()
            },
            scene_file: String::new(),
            algorithm: e.algorithm,
            resampling: e.resampling,
            training: e.training.kind(),
            environments: String::new(),
            population: e.settings.population,
            generations: e.settings.generations,
            seed: e.seed,
            reference: String::new(),
            open: String::new(),
            message: None,
            picked: None,
        }
    }

    /// The experiment the controls describe.
    pub fn experiment(&self) -> anyhow::Result<Experiment> {
        let file = self.scene_file.trim();
        let scene = load_named_scene(if file.is_empty() { &self.scene } else { file })?;
        let mut settings = default_settings();
        settings.population = self.population;
        settings.generations = self.generations;
        if let Some((field, message)) = settings.problems().first() {
            anyhow::bail!("{field}: {message}");
        }
        let resampling = match self.algorithm.search().resamples() {
            true => self.resampling,
            false => Resampling::Never,
        };
        if let Some(message) = self.algorithm.settings_problem(&settings) {
            anyhow::bail!("{message}");
        }
        let mut e = Experiment::named(self.algorithm, resampling, self.seed, settings, scene);
        if self.training != TrainingKind::OneScene {
            let file = self.environments.trim();
            let path = (!file.is_empty()).then(|| std::path::Path::new(file));
            let grid = load_environments(path, &[&e.scene])?;
            e.training = match self.training {
                TrainingKind::Qed => Training::Qed(grid),
                TrainingKind::RandomisedPerTrial => Training::RandomisedPerTrial(grid),
                _ => Training::RandomisedCommon(grid),
            };
            if let Some(message) = e.algorithm.training_problem(&e.training) {
                anyhow::bail!("{message}");
            }
            e = e.named_by_training();
        }
        Ok(e)
    }
}

/// How the Training choice names a kind of training.
fn training_label(t: TrainingKind) -> &'static str {
    match t {
        TrainingKind::OneScene => "one scene",
        TrainingKind::Randomised => "randomised",
        TrainingKind::RandomisedPerTrial => "randomised per trial",
        TrainingKind::Qed => "QED",
    }
}

/// Starts a run from the controls, replacing whatever the workbench was running.
pub fn start_from_controls(
    commands: &mut Commands,
    controls: &mut Controls,
    showing: &mut Showing,
) {
    let result = (|| -> anyhow::Result<()> {
        let e = controls.experiment()?;
        let reference = match e.algorithm.reference_source() {
            Some(_) if controls.reference.trim().is_empty() => anyhow::bail!(
                "{} needs a reference archive (made by `sheepdog reference`)",
                e.algorithm
            ),
            Some(_) => Some(load_reference(std::path::Path::new(
                controls.reference.trim(),
            ))?),
            None => None,
        };
        let dir = new_run_dir(&e);
        commands.insert_resource(start_run(e, reference, dir));
        Ok(())
    })();
    controls.message = result.err().map(|e| format!("{e:#}"));
    if controls.message.is_none() {
        showing.mode = ShowMode::FollowBest;
        showing.restart = true;
        controls.picked = None;
    }
}

pub fn evolution_controls(
    ui: &mut egui::Ui,
    commands: &mut Commands,
    controls: &mut Controls,
    view: &mut EvolutionView,
    link: Option<&EvolutionLink>,
    showing: &mut Showing,
) {
    ui.heading("Evolution");
    egui::Grid::new("evolution-settings")
        .num_columns(2)
        .show(ui, |ui| {
            ui.label("Scene").on_hover_text("One of the study's three difficulties (docs/MODEL.md §2)");
            egui::ComboBox::from_id_salt("scene")
                .selected_text(controls.scene.clone())
                .show_ui(ui, |ui| {
                    for s in ["easy", "medium", "difficult"] {
                        ui.selectable_value(&mut controls.scene, s.to_string(), s);
                    }
                });
            ui.end_row();
            ui.label("or scene file");
            ui.add(
                egui::TextEdit::singleline(&mut controls.scene_file)
                    .desired_width(150.0)
                    .hint_text("path/to/scene.ron"),
            )
            .on_hover_text("A scene file (RON) to evolve on instead; it wins when given");
            ui.end_row();
            ui.label("Algorithm");
            egui::ComboBox::from_id_salt("algorithm")
                .selected_text(controls.algorithm.to_string())
                .show_ui(ui, |ui| {
                    for a in Algorithm::all() {
                        ui.selectable_value(&mut controls.algorithm, a, a.to_string())
                            .on_hover_text(a.search().about());
                    }
                })
                .response
                .on_hover_text(format!(
                    "{}. Every search registered (docs/MODEL.md §9–11)",
                    controls.algorithm.search().about()
                ));
            ui.end_row();
            if controls.algorithm.search().resamples() {
                ui.label("Re-sampling");
                egui::ComboBox::from_id_salt("resampling")
                    .selected_text(controls.resampling.to_string())
                    .show_ui(ui, |ui| {
                        for r in Resampling::ALL {
                            ui.selectable_value(&mut controls.resampling, r, r.to_string());
                        }
                    })
                    .response
                    .on_hover_text("Never: the thesis' MAP-Elites, an elite is evaluated once. Archive: every elite re-evaluated each generation. Adaptive: an elite re-evaluated when an offspring challenges it (docs/MODEL.md §9)");
                ui.end_row();
            }
            ui.label("Training");
            let map_elites = controls.algorithm.keeps() == Keeps::Archive;
            if !map_elites && controls.training == TrainingKind::Qed {
                controls.training = TrainingKind::OneScene;
            }
            egui::ComboBox::from_id_salt("training")
                .selected_text(training_label(controls.training))
                .show_ui(ui, |ui| {
                    for t in TrainingKind::ALL {
                        if t != TrainingKind::Qed || map_elites {
                            ui.selectable_value(&mut controls.training, t, training_label(t));
                        }
                    }
                })
                .response
                .on_hover_text("One scene: every trial in the scene as it is, as the thesis. Randomised: every trial of every evaluation in an environment drawn from a grid of changes (stopped dogs, sensor noise, slower dogs: scenes/environments.ron, or the environment file below). QED (searches that keep an archive): each evaluation in one drawn environment, the archive's cells the environments (docs/MODEL.md §19)");
            ui.end_row();
            if controls.training != TrainingKind::OneScene {
                ui.label("environment file");
                ui.add(
                    egui::TextEdit::singleline(&mut controls.environments)
                        .desired_width(150.0)
                        .hint_text("the shipped environments"),
                )
                .on_hover_text("An environment file (RON) to train in instead of scenes/environments.ron");
                ui.end_row();
            }
            ui.label("Population");
            ui.add(egui::DragValue::new(&mut controls.population).range(2..=10_000))
                .on_hover_text("Individuals evaluated per generation (the initial population too); drag or type");
            ui.end_row();
            ui.label("Generations");
            ui.add(egui::DragValue::new(&mut controls.generations).range(1..=100_000))
                .on_hover_text("Generations the run evolves for");
            ui.end_row();
            ui.label("Seed");
            ui.add(egui::DragValue::new(&mut controls.seed))
                .on_hover_text("The run's master seed: every random draw derives from it, so a seed gives the same run on any machine");
            ui.end_row();
            if controls.algorithm.reference_source().is_some() {
                ui.label("Reference");
                ui.add(
                    egui::TextEdit::singleline(&mut controls.reference)
                        .desired_width(150.0)
                        .hint_text("reference.ron"),
                )
                .on_hover_text("The reference archive whose controllers are allocated to dogs (written by `sheepdog reference`)");
                ui.end_row();
            }
        });
    ui.horizontal(|ui| {
        if ui
            .button("▶ Start")
            .on_hover_text("Start a new run with these settings")
            .clicked()
        {
            start_from_controls(commands, controls, showing);
        }
        let running = view.running && link.is_some_and(|l| !l.watching);
        if let Some(link) = link.filter(|_| running) {
            if view.paused {
                if ui.button("Resume").on_hover_text("Resume the evolution").clicked() {
                    link.pause(false);
                    view.paused = false;
                }
            } else if ui
                .button("Pause")
                .on_hover_text("Pause the evolution after the generation it is evaluating")
                .clicked()
            {
                link.pause(true);
                view.paused = true;
            }
            if ui
                .button("■ Stop")
                .on_hover_text("Stop the run; its last checkpoint stays, and `sheepdog evolve --resume` continues it")
                .clicked()
            {
                link.stop();
            }
        }
    });
    ui.horizontal(|ui| {
        ui.add(
            egui::TextEdit::singleline(&mut controls.open)
                .desired_width(170.0)
                .hint_text("run directory"),
        )
        .on_hover_text(
            "A directory holding experiment.ron, written by `sheepdog evolve` or `batch`",
        );
        if ui
            .button("Open")
            .on_hover_text("Show a run written by `sheepdog evolve` or `batch`")
            .clicked()
        {
            let dir = PathBuf::from(controls.open.trim());
            if dir.join("experiment.ron").exists() {
                commands.insert_resource(watch_run(dir));
                showing.mode = ShowMode::FollowBest;
                showing.restart = true;
                controls.message = None;
                controls.picked = None;
            } else {
                controls.message = Some(format!(
                    "{} holds no run (no experiment.ron)",
                    dir.display()
                ));
            }
        }
    });
    for m in [&controls.message, &view.error].into_iter().flatten() {
        ui.colored_label(egui::Color32::from_rgb(240, 120, 100), m);
    }
}

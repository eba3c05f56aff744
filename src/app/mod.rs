//! The workbench (Bevy + egui): the arena replaying the running evolution's best swarm or
//! a picked elite, evolution in a background thread, live curves and archive heatmaps.
//! `SimulationPlugin` also runs headless (MinimalPlugins) for tests and replays.
//! Exports `run`, which opens the window on a `Start` (with `WorkbenchOptions`), and its
//! parts: `simulation` (the trial as ECS systems), `headless`, `arena` (drawing it),
//! `showing` (which swarm it replays), `compare` (a second swarm beside it on the same
//! trial), `recorder` (the shown trial written as an animation), `robustness` (the opened
//! run's measurement, whose cases it replays), `evolution` (the run in the background),
//! `panels` (the egui panels) and `screenshot`.

pub mod arena;
pub mod compare;
pub mod evolution;
pub mod headless;
pub mod panels;
pub mod recorder;
pub mod robustness;
pub mod screenshot;
pub mod showing;
pub mod simulation;

use crate::evo::{Algorithm, Elite};
use crate::experiment::Experiment;
use crate::experiment::replay::ReplaySource;
use anyhow::Context;
use arena::{ArenaRect, ArenaStyle};
use bevy::prelude::*;
use bevy::window::WindowResolution;
use bevy_egui::{EguiPlugin, EguiPrimaryContextPass};
use compare::{Comparison, keep_comparing};
use evolution::{EvolutionView, poll_evolution};
use panels::controls::Controls;
use recorder::{Recorder, poll_recorder};
use screenshot::ScreenshotPlan;
use showing::{ShowMode, Showing};
use simulation::SimulationPlugin;
use std::path::PathBuf;
use std::sync::Arc;

/// What the workbench opens on.
pub enum Start {
    /// Start evolving this experiment at once (with its reference archive, for allocations).
    Evolve {
        experiment: Box<Experiment>,
        reference: Option<crate::evo::Archive>,
    },
    /// Show a run directory written by `evolve` or `batch`, following it while it runs.
    Open(PathBuf),
    /// Open on this experiment's controls without running it, showing why (a reference
    /// archive that cannot be used, say).
    Idle {
        experiment: Box<Experiment>,
        message: String,
        /// The reference archive asked for, filled into its field to edit.
        reference: Option<PathBuf>,
    },
    /// Replay an archived elite, with its archive in the heatmaps.
    Replay {
        source: Box<ReplaySource>,
        elite: Box<Elite>,
    },
}

pub struct WorkbenchOptions {
    pub start: Start,
    /// Open in compare mode beside this hand-designed baseline (by name).
    pub compare: Option<String>,
    /// Open on the opened run's robustness case under this perturbation (by name): its
    /// champion beside the recovered choice.
    pub case: Option<String>,
    pub screenshot: Option<PathBuf>,
    pub exit_after_frames: Option<u32>,
}

/// The study's easy scene with the default settings: what the window shows when what it
/// was asked to show cannot be read.
fn placeholder_experiment() -> Experiment {
    Experiment {
        name: "none".into(),
        algorithm: Algorithm::MHOM,
        resampling: Default::default(),
        search: None,
        training: Default::default(),
        objective: Default::default(),
        seed: 1,
        settings: crate::experiment::experiment_file::default_settings(),
        scene: crate::experiment::scene_file::shipped_scene("easy"),
    }
}

pub fn run(options: WorkbenchOptions) -> anyhow::Result<()> {
    let mut view = EvolutionView::default();
    let mut reference_field = None;
    // The run a measurement may be beside: the one opened, or the replayed archive's.
    let run_dir = match &options.start {
        Start::Open(dir) => Some(dir.clone()),
        Start::Replay { source, .. } => source.archive_path.parent().map(PathBuf::from),
        _ => None,
    };
    let robustness = run_dir
        .as_deref()
        .map(robustness::Robustness::open)
        .unwrap_or_default();
    let (experiment, link, mode) = match options.start {
        Start::Evolve {
            experiment,
            reference,
        } => {
            let dir = evolution::new_run_dir(&experiment);
            let e = (*experiment).clone();
            (
                e,
                Some(evolution::start_run(*experiment, reference, dir)),
                ShowMode::FollowBest,
            )
        }
        Start::Open(dir) => {
            // A run that cannot be opened is said so in the window (the watcher reports
            // why); meanwhile the window shows the easy scene.
            let e = crate::experiment::RunDir::new(&dir)
                .experiment()
                .unwrap_or_else(|_| placeholder_experiment());
            (e, Some(evolution::watch_run(dir)), ShowMode::FollowBest)
        }
        Start::Idle {
            experiment,
            message,
            reference,
        } => {
            view.status = "not running: see the controls".into();
            view.error = Some(message);
            reference_field = reference.map(|p| p.display().to_string());
            (*experiment, None, ShowMode::FollowBest)
        }
        Start::Replay { source, elite } => {
            view.status = format!("archive {}", source.archive_path.display());
            view.reference = Arc::new(source.reference.clone());
            view.archive = Some(Arc::new(source.archive.clone()));
            let e = Experiment {
                name: "replay".into(),
                algorithm: Algorithm::MHOM,
                resampling: Default::default(),
                search: None,
                training: source.training.clone(),
                objective: source.objective,
                seed: 1,
                settings: crate::experiment::experiment_file::default_settings(),
                scene: source.scene.clone(),
            };
            (e, None, ShowMode::Elite(elite))
        }
    };
    let mut controls = Controls::new(&experiment);
    if let Some(path) = reference_field {
        controls.reference = path;
    }
    let scene = experiment.scene.clone();
    let mut showing = Showing::new(scene, mode);
    showing.training = experiment.training.clone();
    let mut comparison = Comparison::default();
    if let Some(name) = &options.case {
        let view = robustness.view.as_ref().with_context(|| match &robustness.error {
            Some(e) => format!("--case {name}: {e}"),
            None => format!("--case {name}: the run opened has no robustness.csv (`sheepdog robustness` measures it)"),
        })?;
        let k = view
            .perturbed_rows()
            .iter()
            .position(|r| &r.perturbation == name)
            .with_context(|| {
                format!("--case: the run's robustness.csv has no perturbation `{name}`")
            })?;
        view.choose(robustness::Bar::Recovered(k), &mut showing, &mut comparison)?;
    }
    if let Some(name) = &options.compare {
        let k = showing
            .baselines
            .iter()
            .position(|b| b.name() == name)
            .with_context(|| format!("no baseline named `{name}` to compare with"))?;
        comparison.with = compare::CompareWith::Baseline(k);
    }
    let mut app = App::new();
    app.insert_resource(ClearColor(arena::background()))
        .add_plugins(DefaultPlugins.set(WindowPlugin {
            primary_window: Some(Window {
                title: "sheepdog: evolving herding swarms".into(),
                resolution: WindowResolution::new(1280, 800),
                ..default()
            }),
            ..default()
        }))
        // Software renderers (lavapipe) lack texture binding arrays: don't ask for them.
        .add_plugins(EguiPlugin {
            bindless_mode_array_size: None,
        })
        .add_plugins(SimulationPlugin)
        .insert_resource(view)
        .init_resource::<ArenaRect>()
        .init_resource::<ArenaStyle>()
        .insert_resource(controls)
        .insert_resource(showing)
        .add_systems(Startup, arena::setup_cameras)
        .insert_resource(comparison)
        .insert_resource(robustness)
        .init_resource::<Recorder>()
        .add_systems(
            Update,
            (poll_evolution, showing::keep_showing, keep_comparing).chain(),
        )
        .add_systems(Update, poll_recorder)
        .add_systems(Update, (arena::place_arena, arena::draw_arena))
        .add_systems(EguiPrimaryContextPass, panels::panels);
    if let Some(link) = link {
        app.insert_resource(link);
    }
    if options.screenshot.is_some() || options.exit_after_frames.is_some() {
        app.insert_resource(ScreenshotPlan {
            path: options.screenshot,
            frames: options.exit_after_frames.unwrap_or(120).max(1),
        })
        .add_systems(Update, screenshot::screenshot_after_frames);
    }
    match app.run() {
        AppExit::Success => Ok(()),
        AppExit::Error(code) => anyhow::bail!("the workbench exited with error code {code}"),
    }
}

//! The workbench's panels (egui): controls on the left, curves and the archive's heatmaps
//! on the right, a status line at the bottom; the arena takes the space left in the middle.

use super::arena::{ArenaRect, ArenaStyle, DOG, FAULT, PEN, SHEEP, WALL};
use super::evolution::{EvolutionLink, EvolutionView, start_run, watch_run};
use super::showing::{ShowMode, Showing};
use super::simulation::{Pace, Playback, Trial};
use crate::evo::algorithm::Search;
use crate::evo::archive::PLANES;
use crate::evo::{Algorithm, Archive, Resampling};
use crate::experiment::Experiment;
use crate::experiment::experiment_file::default_settings;
use crate::experiment::run::reference::load_reference;
use crate::experiment::scene_file::load_named_scene;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};
use egui_plot::{Legend, Line, Plot};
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
        let resampling = match self.algorithm.search() {
            Search::MapElites => self.resampling,
            Search::Ssga => Resampling::Never,
        };
        Ok(Experiment::named(
            self.algorithm,
            resampling,
            self.seed,
            settings,
            scene,
        ))
    }
}

/// Where the workbench's own runs go.
fn new_run_dir(e: &Experiment) -> PathBuf {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    PathBuf::from("runs").join(format!("{}-seed{}-{stamp}", e.name, e.seed))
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

#[allow(clippy::too_many_arguments)]
pub fn panels(
    mut contexts: EguiContexts,
    mut commands: Commands,
    mut controls: ResMut<Controls>,
    mut view: ResMut<EvolutionView>,
    link: Option<Res<EvolutionLink>>,
    mut showing: ResMut<Showing>,
    mut playback: ResMut<Playback>,
    mut style: ResMut<ArenaStyle>,
    mut arena: ResMut<ArenaRect>,
    trial: Option<Res<Trial>>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    keyboard(ctx, &mut playback, &mut showing);
    let mut root = egui::Ui::new(
        ctx.clone(),
        "workbench".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    egui::Panel::bottom("status")
        .exact_size(26.0)
        .show(&mut root, |ui| status_line(ui, &view));
    egui::Panel::left("controls")
        .exact_size(290.0)
        .show(&mut root, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                evolution_controls(
                    ui,
                    &mut commands,
                    &mut controls,
                    &mut view,
                    link.as_deref(),
                    &mut showing,
                );
                ui.separator();
                arena_controls(
                    ui,
                    &mut playback,
                    &mut style,
                    &mut showing,
                    trial.as_deref(),
                );
                hidden_axis(ui, &view, &controls, &mut showing);
            });
        });
    egui::Panel::right("results")
        .exact_size(400.0)
        .show(&mut root, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                curves(ui, &view);
                ui.separator();
                heatmaps(ui, &view, &mut controls, &mut showing);
            });
        });
    let free = root.available_rect_before_wrap();
    arena.0 = Some(Rect::new(free.min.x, free.min.y, free.max.x, free.max.y));
    Ok(())
}

fn evolution_controls(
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
                    for a in Algorithm::ALL {
                        ui.selectable_value(&mut controls.algorithm, a, a.to_string());
                    }
                })
                .response
                .on_hover_text("SSGA or MAP-Elites, homogeneous or heterogeneous swarms, or allocations of a reference archive's controllers to dogs (docs/MODEL.md §9–11)");
            ui.end_row();
            if controls.algorithm.search() == Search::MapElites {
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

fn arena_controls(
    ui: &mut egui::Ui,
    playback: &mut Playback,
    style: &mut ArenaStyle,
    showing: &mut Showing,
    trial: Option<&Trial>,
) {
    ui.heading("Arena");
    ui.horizontal(|ui| {
        let label = if playback.playing {
            "⏸ Pause"
        } else {
            "▶ Play"
        };
        if ui
            .button(label)
            .on_hover_text("Play or pause the trial (key: space)")
            .clicked()
        {
            playback.playing = !playback.playing;
        }
        if ui
            .button("Step")
            .on_hover_text("One simulation step (key: →)")
            .clicked()
        {
            playback.pending += 1;
        }
        if ui
            .button("⟲ Restart")
            .on_hover_text("Start the next trial now (key: R)")
            .clicked()
        {
            showing.restart = true;
        }
    });
    speed_control(ui, playback);
    ui.checkbox(&mut style.show_rays, "Show the dogs' radar rays")
        .on_hover_text(
            "Draw each dog's radar rays faintly, and its nearest wall, dog and sheep hits brightly",
        );
    legend(ui, style);
    swarm_choice(ui, showing);
    let names: Vec<String> = showing
        .perturbations
        .iter()
        .map(|p| p.name.clone())
        .collect();
    let current = showing
        .perturbation
        .map_or("none (the scene as evolved)".to_string(), |k| {
            names[k].clone()
        });
    let mut chosen = showing.perturbation;
    egui::ComboBox::from_label("perturbation")
        .selected_text(current)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut chosen, None, "none (the scene as evolved)");
            for (k, p) in showing.perturbations.iter().enumerate() {
                ui.selectable_value(&mut chosen, Some(k), &p.name)
                    .on_hover_text(&p.about);
            }
        })
        .response
        .on_hover_text("Replay the shown swarm under a change of its environment (docs/MODEL.md §14); faulty dogs are ringed in red");
    if chosen != showing.perturbation {
        showing.perturbation = chosen;
        showing.restart = true;
    }
    if let Some(problem) = &showing.perturbation_problem {
        ui.colored_label(egui::Color32::from_rgb(240, 120, 100), problem);
    }
    if matches!(showing.mode, ShowMode::Elite(_))
        && ui
            .button("Follow the best swarm")
            .on_hover_text(
                "Show the running evolution's best swarm again, and each fitter one as it appears",
            )
            .clicked()
    {
        showing.mode = ShowMode::FollowBest;
        showing.restart = true;
    }
    if let Some(t) = trial {
        ui.add(egui::Label::new(egui::RichText::new(&t.label).small()).wrap());
        let scene = &t.sim.scene;
        ui.label(format!("step {} / {}", t.step, scene.steps_per_trial));
        ui.label(format!(
            "captured {} / {} sheep (score {:.2})",
            t.captured,
            t.total_sheep(),
            t.score()
        ));
        for c in &t.perturbed.perturbation.changes {
            let state = if t.step >= c.from_step {
                "in effect".to_string()
            } else {
                format!("from step {}", c.from_step)
            };
            ui.label(
                egui::RichText::new(format!("{:?}: {state}", c.change))
                    .small()
                    .color(egui::Color32::from_rgb(240, 120, 100)),
            );
        }
        let d = t.descriptors();
        ui.label(format!(
            "so far: D {:.3}  S {:.3}  P {:.3}",
            d.dog_dog, d.dog_sheep, d.dog_pen
        ));
    }
}

/// Which swarm the arena shows: the evolution's best, a picked elite (picked in a
/// heatmap), or a hand-designed baseline.
fn swarm_choice(ui: &mut egui::Ui, showing: &mut Showing) {
    let best = "the evolution's best swarm";
    let shown = match &showing.mode {
        ShowMode::FollowBest => best.to_string(),
        ShowMode::Elite(e) => format!(
            "elite of cell ({}, {}, {})",
            e.cell[0], e.cell[1], e.cell[2]
        ),
        ShowMode::Baseline(k) => format!("baseline {}", showing.baselines[*k].name()),
    };
    let mut chosen: Option<Option<usize>> = None;
    egui::ComboBox::from_label("swarm")
        .selected_text(shown)
        .show_ui(ui, |ui| {
            let following = matches!(showing.mode, ShowMode::FollowBest);
            if ui.selectable_label(following, best).clicked() {
                chosen = Some(None);
            }
            for (k, b) in showing.baselines.iter().enumerate() {
                let on = matches!(showing.mode, ShowMode::Baseline(j) if j == k);
                if ui
                    .selectable_label(on, format!("baseline {}", b.name()))
                    .on_hover_text(b.about())
                    .clicked()
                {
                    chosen = Some(Some(k));
                }
            }
        })
        .response
        .on_hover_text("What the arena shows: the evolution's best swarm, an elite picked in a heatmap, or a hand-designed baseline (docs/MODEL.md §16) as a yardstick");
    if let Some(choice) = chosen {
        showing.mode = match choice {
            None => ShowMode::FollowBest,
            Some(k) => ShowMode::Baseline(k),
        };
        showing.restart = true;
    }
}

/// The elites along the hidden axis of the picked heatmap cell, to replay any of them.
fn hidden_axis(
    ui: &mut egui::Ui,
    view: &EvolutionView,
    controls: &Controls,
    showing: &mut Showing,
) {
    let (Some((plane, x, y)), Some(archive)) = (controls.picked, view.archive.as_deref()) else {
        return;
    };
    let axes = PLANES[plane].1;
    let column: Vec<_> = archive
        .elites()
        .iter()
        .filter(|e| e.cell[axes[0]] as usize == x && e.cell[axes[1]] as usize == y)
        .collect();
    if column.len() < 2 {
        return;
    }
    ui.separator();
    let hidden = 3 - axes[0] - axes[1];
    ui.label(format!(
        "Along {} in this {} cell:",
        AXES[hidden], PLANES[plane].0
    ));
    for e in column {
        let current = matches!(&showing.mode, ShowMode::Elite(shown) if shown.cell == e.cell);
        let text = format!(
            "cell ({}, {}, {})  fitness {:.3}",
            e.cell[0], e.cell[1], e.cell[2], e.fitness
        );
        if ui.selectable_label(current, text).clicked() {
            showing.mode = ShowMode::Elite(Box::new(e.clone()));
            showing.restart = true;
        }
    }
}

fn status_line(ui: &mut egui::Ui, view: &EvolutionView) {
    ui.horizontal_centered(|ui| {
        ui.label(&view.status);
        if let Some(last) = view.history.last() {
            let m = &last.metrics;
            let rate = match view.history.len() {
                n if n >= 2 => {
                    let prev = &view.history[n - 2];
                    let dt = last.elapsed_s - prev.elapsed_s;
                    if dt > 0.0 {
                        (m.evaluations - prev.metrics.evaluations) as f64 / dt
                    } else {
                        0.0
                    }
                }
                _ => 0.0,
            };
            ui.separator();
            ui.label(format!("{rate:.0} evaluations/s"));
            ui.separator();
            ui.label(format!("elapsed {:.0} s", last.elapsed_s));
            ui.separator();
            ui.label(format!(
                "best {:.3}, archive {} cells, QD {:.2}",
                m.max_fitness, m.archive_size, m.qd_score
            ));
        }
        if view.paused {
            ui.separator();
            ui.label("paused");
        }
        if let Some(d) = &view.dir {
            ui.separator();
            ui.label(egui::RichText::new(d.display().to_string()).weak());
        }
    });
}

fn curves(ui: &mut egui::Ui, view: &EvolutionView) {
    ui.heading("Curves");
    let series = |f: fn(&crate::evo::GenerationMetrics) -> Option<f64>| -> Vec<[f64; 2]> {
        view.history
            .iter()
            .filter_map(|r| Some([r.metrics.generation as f64, f(&r.metrics)?]))
            .collect()
    };
    // The x axis spans the whole run from the start, so the curves grow into it and its
    // generation ticks are readable from the first generation on.
    let planned = view
        .experiment
        .as_ref()
        .map_or(1, |e| e.settings.expected_generations().max(1));
    let plot = |id: &str, y: &str| {
        Plot::new(id.to_string())
            .height(110.0)
            .x_axis_label("generation")
            .y_axis_label(y.to_string())
            .include_x(0.0)
            .include_x(planned as f64)
            .x_axis_formatter(|mark, _| {
                if mark.value.fract() == 0.0 && mark.value >= 0.0 {
                    format!("{}", mark.value)
                } else {
                    String::new()
                }
            })
            .legend(Legend::default())
            .allow_scroll(false)
    };
    plot("fitness", "fitness")
        .include_y(0.0)
        .include_y(1.0)
        .show(ui, |p| {
            p.line(Line::new("max", series(|m| Some(m.max_fitness))));
            p.line(Line::new("mean", series(|m| Some(m.mean_fitness))));
        });
    plot("archive-size", "cells").include_y(0.0).show(ui, |p| {
        p.line(Line::new(
            "archive size",
            series(|m| Some(m.archive_size as f64)),
        ));
    });
    plot("qd-score", "Σ fitness").include_y(0.0).show(ui, |p| {
        p.line(Line::new("QD score", series(|m| Some(m.qd_score))));
    });
    if view.is_allocation() {
        plot("unique", "controllers").include_y(0.0).show(ui, |p| {
            p.line(Line::new(
                "unique behaviours per swarm",
                series(|m| m.unique_behaviours),
            ));
        });
    }
}

/// Viridis, sampled at nine stops: the colour scale of the report's heatmaps too.
fn viridis(v: f64) -> egui::Color32 {
    const STOPS: [[u8; 3]; 9] = [
        [68, 1, 84],
        [71, 44, 122],
        [59, 81, 139],
        [44, 113, 142],
        [33, 144, 141],
        [39, 173, 129],
        [92, 200, 99],
        [170, 220, 50],
        [253, 231, 37],
    ];
    let x = v.clamp(0.0, 1.0) * 8.0;
    let (k, t) = ((x.floor() as usize).min(7), x - x.floor().min(7.0));
    let c =
        |i: usize| (STOPS[k][i] as f64 + t * (STOPS[k + 1][i] as f64 - STOPS[k][i] as f64)) as u8;
    egui::Color32::from_rgb(c(0), c(1), c(2))
}

const AXES: [&str; 3] = ["D", "S", "P"];

fn heatmaps(
    ui: &mut egui::Ui,
    view: &EvolutionView,
    controls: &mut Controls,
    showing: &mut Showing,
) {
    ui.heading("Archive");
    let Some(archive) = view.archive.as_deref() else {
        ui.label("No archive yet.");
        return;
    };
    ui.label(format!(
        "{} of {} cells filled. Best along the hidden axis; click a cell to replay its elite.",
        archive.size(),
        archive.bins.pow(3)
    ));
    ui.horizontal(|ui| {
        for (k, (name, axes)) in PLANES.iter().enumerate() {
            ui.vertical(|ui| {
                ui.label(format!(
                    "{name}  (x {}, y {})",
                    AXES[axes[0]], AXES[axes[1]]
                ));
                heatmap(ui, archive, k, *axes, controls, showing);
            });
        }
    });
    // The colour scale.
    let (rect, _) = ui.allocate_exact_size(egui::vec2(360.0, 12.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    for i in 0..60 {
        let x0 = rect.min.x + rect.width() * i as f32 / 60.0;
        let r = egui::Rect::from_min_max(
            egui::pos2(x0, rect.min.y),
            egui::pos2(x0 + rect.width() / 60.0 + 0.5, rect.max.y),
        );
        painter.rect_filled(r, 0.0, viridis(i as f64 / 59.0));
    }
    ui.horizontal(|ui| {
        ui.label("fitness 0");
        ui.add_space(280.0);
        ui.label("1");
    });
}

fn heatmap(
    ui: &mut egui::Ui,
    archive: &Archive,
    plane: usize,
    axes: [usize; 2],
    controls: &mut Controls,
    showing: &mut Showing,
) {
    let bins = archive.bins as usize;
    let size = 120.0;
    let cell = size / bins as f32;
    let (response, painter) = ui.allocate_painter(egui::vec2(size, size), egui::Sense::click());
    let grid = archive.plane(axes[0], axes[1]);
    let origin = response.rect.min;
    // y grows upwards, as on the report's axes.
    let cell_rect = |x: usize, y: usize| {
        egui::Rect::from_min_size(
            origin + egui::vec2(x as f32 * cell, (bins - 1 - y) as f32 * cell),
            egui::vec2(cell - 1.0, cell - 1.0),
        )
    };
    for (x, column) in grid.iter().enumerate() {
        for (y, elite) in column.iter().enumerate() {
            let colour = elite.map_or(egui::Color32::from_gray(55), |e| viridis(e.fitness));
            painter.rect_filled(cell_rect(x, y), 0.0, colour);
        }
    }
    if let Some((p, x, y)) = controls.picked
        && p == plane
    {
        painter.rect_stroke(
            cell_rect(x, y),
            0.0,
            egui::Stroke::new(2.0, egui::Color32::WHITE),
            egui::StrokeKind::Inside,
        );
    }
    let at = |pos: egui::Pos2| {
        let d = (pos - origin) / cell;
        (
            (d.x.max(0.0) as usize).min(bins - 1),
            bins - 1 - (d.y.max(0.0) as usize).min(bins - 1),
        )
    };
    if let Some(pos) = response.hover_pos() {
        let (x, y) = at(pos);
        let text = match grid[x][y] {
            Some(e) => format!(
                "{} bin {x}, {} bin {y}\nbest: cell ({}, {}, {}), fitness {:.3}\nD {:.3}  S {:.3}  P {:.3}",
                AXES[axes[0]],
                AXES[axes[1]],
                e.cell[0],
                e.cell[1],
                e.cell[2],
                e.fitness,
                e.descriptors.dog_dog,
                e.descriptors.dog_sheep,
                e.descriptors.dog_pen
            ),
            None => format!(
                "{} bin {x}, {} bin {y}: empty",
                AXES[axes[0]], AXES[axes[1]]
            ),
        };
        response.clone().on_hover_text_at_pointer(text);
    }
    if response.clicked()
        && let Some(pos) = response.interact_pointer_pos()
    {
        let (x, y) = at(pos);
        if let Some(e) = grid[x][y] {
            showing.mode = ShowMode::Elite(Box::new(e.clone()));
            showing.restart = true;
            controls.picked = Some((plane, x, y));
        }
    }
}

/// The pace of the arena, in simulation steps per second of wall time.
fn speed_control(ui: &mut egui::Ui, playback: &mut Playback) {
    if let Pace::StepsPerSecond(rate) = &mut playback.pace {
        ui.add(
            egui::Slider::new(rate, Playback::SPEEDS)
                .logarithmic(true)
                .integer()
                .suffix(" steps/s")
                .text("speed"),
        )
        .on_hover_text(
            "Simulation steps per second of wall time (keys: + and −). A trial of the \
             shipped scenes is 800 steps: 8 s at 100 steps/s. The choice is kept from trial \
             to trial.",
        );
    }
}

/// What the arena's marks mean, drawn as the arena draws them.
fn legend(ui: &mut egui::Ui, style: &ArenaStyle) {
    #[derive(Clone, Copy)]
    enum Mark {
        /// A body with a heading line.
        Agent,
        Ring,
        Ray,
    }
    let row = |ui: &mut egui::Ui, colour: Color, mark: Mark, text: &str| {
        ui.horizontal(|ui| {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(16.0, 14.0), egui::Sense::hover());
            let c = colour.to_srgba();
            let colour = egui::Color32::from_rgb(
                (c.red * 255.0) as u8,
                (c.green * 255.0) as u8,
                (c.blue * 255.0) as u8,
            );
            let stroke = egui::Stroke::new(1.5, colour);
            let p = ui.painter();
            let centre = rect.center();
            match mark {
                Mark::Agent => {
                    p.circle_stroke(centre - egui::vec2(2.0, 0.0), 3.5, stroke);
                    p.line_segment([centre, centre + egui::vec2(7.0, 0.0)], stroke);
                }
                Mark::Ring => {
                    p.circle_stroke(centre, 6.0, stroke);
                }
                Mark::Ray => {
                    p.line_segment(
                        [
                            centre - egui::vec2(7.0, -4.0),
                            centre + egui::vec2(7.0, -4.0),
                        ],
                        stroke,
                    );
                }
            }
            ui.add(egui::Label::new(egui::RichText::new(text).small()).wrap());
        });
    };
    egui::CollapsingHeader::new("Legend")
        .default_open(true)
        .show(ui, |ui| {
            row(
                ui,
                DOG,
                Mark::Agent,
                "dog and its heading (a colour per controller when they differ)",
            );
            row(ui, SHEEP, Mark::Agent, "sheep; a captured sheep vanishes");
            row(ui, PEN, Mark::Ring, "pen: a sheep inside it is captured");
            row(ui, WALL, Mark::Ring, "walls");
            row(
                ui,
                FAULT,
                Mark::Ring,
                "faulty dog: grey stopped, magenta at random, blue blind",
            );
            if style.show_rays {
                row(
                    ui,
                    SHEEP,
                    Mark::Ray,
                    "a ray to the nearest wall, dog or sheep it sees",
                );
            }
        });
}

/// Space plays or pauses, → steps, + and − change the speed, R restarts the trial; not
/// while a text field has the keyboard.
fn keyboard(ctx: &egui::Context, playback: &mut Playback, showing: &mut Showing) {
    if ctx.egui_wants_keyboard_input() {
        return;
    }
    ctx.input(|i| {
        if i.key_pressed(egui::Key::Space) {
            playback.playing = !playback.playing;
        }
        if i.key_pressed(egui::Key::ArrowRight) {
            playback.pending += 1;
        }
        if i.key_pressed(egui::Key::Plus) || i.key_pressed(egui::Key::Equals) {
            playback.change_speed(2.0);
        }
        if i.key_pressed(egui::Key::Minus) {
            playback.change_speed(0.5);
        }
        if i.key_pressed(egui::Key::R) {
            showing.restart = true;
        }
    });
}

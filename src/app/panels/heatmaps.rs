//! The archive's heatmaps: one per plane of the descriptor space (under QED, of the
//! environments first, labelled by dimension and level), best along the hidden axis, a
//! cell's elite on hover, a click to replay it; and the elites along the hidden axis of the
//! picked cell.

use super::controls::Controls;
use crate::app::evolution::EvolutionView;
use crate::app::showing::{ShowMode, Showing};
use crate::evo::Archive;
use crate::evo::archive::PLANES;
use crate::evo::axis_names::AxisNames;
use crate::sim::environment::Training;
use bevy_egui::egui;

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

/// The side of a heatmap, in points.
const HEATMAP_SIZE: f32 = 120.0;

/// How the archive shown was evolved: the run's training, or the replayed archive's.
fn training_of(view: &EvolutionView, showing: &Showing) -> Training {
    view.experiment
        .as_ref()
        .map_or(&showing.training, |e| &e.training)
        .clone()
}

pub fn heatmaps(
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
    let training = training_of(view, showing);
    let names = AxisNames::new(archive, &training);
    let qed = if archive.levels.is_empty() {
        ""
    } else {
        " Under QED a cell is an environment: its elite replays in it."
    };
    ui.label(format!(
        "{} of {} cells filled. Best along the hidden axis; click a cell to replay its elite.{qed}",
        archive.size(),
        archive.cells()
    ));
    ui.horizontal(|ui| {
        for (k, (name, axes)) in names.planes().iter().enumerate() {
            ui.vertical(|ui| {
                // As wide as its heatmap, however long the dimensions' names.
                ui.set_max_width(HEATMAP_SIZE);
                if archive.levels.is_empty() {
                    ui.label(format!(
                        "{name}  (x {}, y {})",
                        names.short(axes[0]),
                        names.short(axes[1])
                    ));
                } else {
                    ui.label(format!("x {}", names.short(axes[0])));
                    ui.label(format!("y {}", names.short(axes[1])));
                }
                heatmap(ui, archive, &names, k, *axes, controls, showing);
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
    names: &AxisNames,
    plane: usize,
    axes: [usize; 2],
    controls: &mut Controls,
    showing: &mut Showing,
) {
    let (xs, ys) = (
        archive.axis_bins(axes[0]) as usize,
        archive.axis_bins(axes[1]) as usize,
    );
    let size = HEATMAP_SIZE;
    let cell = egui::vec2(size / xs as f32, size / ys as f32);
    let (response, painter) = ui.allocate_painter(egui::vec2(size, size), egui::Sense::click());
    let grid = archive.plane(axes[0], axes[1]);
    let origin = response.rect.min;
    // y grows upwards, as on the report's axes.
    let cell_rect = |x: usize, y: usize| {
        egui::Rect::from_min_size(
            origin + egui::vec2(x as f32 * cell.x, (ys - 1 - y) as f32 * cell.y),
            cell - egui::vec2(1.0, 1.0),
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
        let d = pos - origin;
        (
            ((d.x / cell.x).max(0.0) as usize).min(xs - 1),
            ys - 1 - ((d.y / cell.y).max(0.0) as usize).min(ys - 1),
        )
    };
    if let Some(pos) = response.hover_pos() {
        let (x, y) = at(pos);
        let place = format!(
            "{} {}, {} {}",
            names.short(axes[0]),
            names.bin(axes[0], x),
            names.short(axes[1]),
            names.bin(axes[1], y)
        );
        let text = match grid[x][y] {
            Some(e) => {
                let mut text = format!(
                    "{place}\nbest: cell ({}, {}, {}), fitness {:.3}\nD {:.3}  S {:.3}  P {:.3}",
                    e.cell[0],
                    e.cell[1],
                    e.cell[2],
                    e.fitness,
                    e.descriptors.dog_dog,
                    e.descriptors.dog_sheep,
                    e.descriptors.dog_pen
                );
                if let Some(environment) = names.environment_of(e) {
                    text.push_str(&format!("\nevaluated in {environment}"));
                }
                text
            }
            None => format!("{place}: empty"),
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

/// The elites along the hidden axis of the picked heatmap cell, to replay any of them.
pub fn hidden_axis(
    ui: &mut egui::Ui,
    view: &EvolutionView,
    controls: &Controls,
    showing: &mut Showing,
) {
    let (Some((plane, x, y)), Some(archive)) = (controls.picked, view.archive.as_deref()) else {
        return;
    };
    let axes = PLANES[plane].1;
    let training = training_of(view, showing);
    let names = AxisNames::new(archive, &training);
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
        names.short(hidden),
        names.planes()[plane].0
    ));
    for e in column {
        let current = matches!(&showing.mode, ShowMode::Elite(shown) if shown.cell == e.cell);
        let text = format!(
            "cell ({}, {}, {}) {}  fitness {:.3}",
            e.cell[0],
            e.cell[1],
            e.cell[2],
            names.bin(hidden, e.cell[hidden] as usize),
            e.fitness
        );
        if ui.selectable_label(current, text).clicked() {
            showing.mode = ShowMode::Elite(Box::new(e.clone()));
            showing.restart = true;
        }
    }
}

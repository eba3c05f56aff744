//! The workbench's panels (egui): controls on the left, curves and the archive's heatmaps
//! on the right, a status line at the bottom; the arena takes the space left in the middle.
//! Exports `panels`, the system that lays them out each frame, and `controls`, whose
//! `Controls` resource holds what the controls show between frames. One file a panel:
//! `controls`, `arena_controls` (with the keyboard), `compare` (compare mode, trails and
//! recording), `curves`, `heatmaps`, `robustness` (the opened run's, when measured),
//! `status`.

mod arena_controls;
mod compare;
pub mod controls;
mod curves;
mod heatmaps;
mod robustness;
mod status;

use crate::app::arena::{ArenaRect, ArenaStyle};
use crate::app::compare::Comparison;
use crate::app::evolution::{EvolutionLink, EvolutionView};
use crate::app::recorder::Recorder;
use crate::app::robustness::Robustness;
use crate::app::showing::Showing;
use crate::app::simulation::{Playback, Trial};
use arena_controls::{arena_controls, keyboard};
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};
use compare::{arena_captions, compare_controls};
use controls::{Controls, evolution_controls};
use curves::curves;
use heatmaps::{heatmaps, hidden_axis};
use robustness::robustness_panel;
use status::status_line;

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
    mut comparison: ResMut<Comparison>,
    mut recorder: ResMut<Recorder>,
    mut robustness: ResMut<Robustness>,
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
                ui.separator();
                ui.heading("Compare and record");
                compare_controls(
                    ui,
                    &mut comparison,
                    &mut recorder,
                    &mut style,
                    &showing,
                    trial.as_deref(),
                );
                hidden_axis(ui, &view, &controls, &mut showing);
            });
        });
    egui::Panel::right("results")
        .exact_size(400.0)
        .show(&mut root, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                // A measured run's robustness comes before its curves, which fold away.
                let measured = robustness.view.is_some() || robustness.error.is_some();
                if measured {
                    robustness_panel(ui, &mut robustness, &mut showing, &mut comparison);
                    ui.separator();
                }
                egui::CollapsingHeader::new(egui::RichText::new("Curves").heading())
                    .default_open(!measured)
                    .show(ui, |ui| curves(ui, &view));
                ui.separator();
                heatmaps(ui, &view, &mut controls, &mut showing);
            });
        });
    let free = root.available_rect_before_wrap();
    arena.0 = Some(Rect::new(free.min.x, free.min.y, free.max.x, free.max.y));
    if let Some(t) = &trial {
        arena_captions(&root, free, t, &comparison);
    }
    Ok(())
}

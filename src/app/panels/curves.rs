//! The curves of the running evolution, generation by generation: fitness, archive size,
//! QD score, and unique behaviours per swarm for the allocations.

use crate::app::evolution::EvolutionView;
use bevy_egui::egui;
use egui_plot::{Legend, Line, Plot};

pub fn curves(ui: &mut egui::Ui, view: &EvolutionView) {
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

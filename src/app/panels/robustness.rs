//! The Robustness panel, when the opened run has been measured: the champion's nominal
//! fitness, and its perturbed and recovered fitness under each perturbation, as bars;
//! clicking a bar replays that case on the measurement's test trials.

use crate::app::compare::Comparison;
use crate::app::robustness::{Bar, Robustness, RobustnessView};
use crate::app::showing::Showing;
use bevy_egui::egui;
use egui_plot::{AxisHints, Bar as PlotBar, BarChart, Corner, Legend, Plot};

const NOMINAL: egui::Color32 = egui::Color32::from_rgb(150, 150, 160);
const PERTURBED: egui::Color32 = egui::Color32::from_rgb(230, 90, 80);
const RECOVERED: egui::Color32 = egui::Color32::from_rgb(80, 190, 110);

/// Rows of the chart a perturbation takes: its two bars and a gap.
const PITCH: f64 = 3.0;
/// Px per row, so that two dozen perturbations fit beside the arena.
const ROW_PX: f32 = 5.5;

pub fn robustness_panel(
    ui: &mut egui::Ui,
    robustness: &mut Robustness,
    showing: &mut Showing,
    comparison: &mut Comparison,
) {
    if let Some(e) = &robustness.error {
        ui.heading("Robustness");
        ui.colored_label(egui::Color32::from_rgb(240, 120, 100), e);
        return;
    }
    let Some(view) = &robustness.view else {
        return;
    };
    let view: &RobustnessView = view;
    ui.heading("Robustness");
    ui.add(
        egui::Label::new(
            egui::RichText::new(format!(
                "The champion on {} test trials: unperturbed, under each perturbation, and what the recovery search chose. Click a bar to replay it; a recovered bar shows the champion beside the choice.",
                view.seeds.len()
            ))
            .small(),
        )
        .wrap(),
    );
    let rows = view.perturbed_rows();
    let names: Vec<String> = rows.iter().map(|r| r.perturbation.clone()).collect();
    // The nominal bar on top (y = 0), then each perturbation's two below it.
    let y = |k: usize, which: f64| -((k + 1) as f64 * PITCH) - which;
    let nominal = view.nominal().unwrap_or(0.0);
    let nominal_bars = vec![PlotBar::new(0.0, nominal).name("nominal").fill(NOMINAL)];
    let perturbed: Vec<PlotBar> = rows
        .iter()
        .enumerate()
        .map(|(k, r)| {
            PlotBar::new(y(k, 0.0), r.perturbed)
                .name(&r.perturbation)
                .fill(PERTURBED)
        })
        .collect();
    let recovered: Vec<PlotBar> = rows
        .iter()
        .enumerate()
        .map(|(k, r)| {
            PlotBar::new(y(k, 1.0), r.recovered)
                .name(format!("{} ({})", r.perturbation, r.recovered_choice))
                .fill(RECOVERED)
        })
        .collect();
    let labels = names.clone();
    let names_count = names.len();
    let response = Plot::new("robustness")
        .height(40.0 + ROW_PX * PITCH as f32 * (rows.len() + 1) as f32)
        .legend(Legend::default().position(Corner::RightBottom))
        .include_x(0.0)
        .include_x(1.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_axis_label("fitness")
        // A tick per perturbation, between its two bars, named; and one for the nominal.
        .y_axis_min_width(96.0)
        .custom_y_axes(vec![
            AxisHints::new_y()
                .label_spacing(10.0..=12.0)
                .formatter(move |mark, _| {
                    let depth = -mark.value;
                    if depth.abs() < 1e-9 {
                        return "nominal".into();
                    }
                    let k = ((depth - 0.5) / PITCH).round();
                    match labels.get((k as usize).wrapping_sub(1)) {
                        Some(name) if (depth - (k * PITCH + 0.5)).abs() < 1e-6 => name.clone(),
                        _ => String::new(),
                    }
                }),
        ])
        .y_grid_spacer(move |_| {
            (0..=names_count)
                .map(|k| egui_plot::GridMark {
                    value: if k == 0 {
                        0.0
                    } else {
                        -(k as f64 * PITCH + 0.5)
                    },
                    step_size: PITCH,
                })
                .collect()
        })
        .show(ui, |plot| {
            for (name, bars, colour) in [
                ("nominal", nominal_bars, NOMINAL),
                ("perturbed", perturbed, PERTURBED),
                ("recovered", recovered, RECOVERED),
            ] {
                plot.bar_chart(
                    BarChart::new(name, bars)
                        .horizontal()
                        .width(0.9)
                        .color(colour),
                );
            }
        });
    if response.response.clicked()
        && let Some(pos) = response.response.interact_pointer_pos()
    {
        let at = response.transform.value_from_position(pos);
        if let Some(bar) = bar_at(-at.y, names.len()) {
            robustness.problem = view
                .choose(bar, showing, comparison)
                .err()
                .map(|e| format!("{e:#}"));
        }
    }
    if let Some(p) = &robustness.problem {
        ui.colored_label(egui::Color32::from_rgb(240, 120, 100), p);
    }
}

/// The bar at `depth` below the top of the chart (bars are 0.9 thick about their rows).
fn bar_at(depth: f64, perturbations: usize) -> Option<Bar> {
    let row = depth.round();
    if (depth - row).abs() > 0.45 || row < 0.0 {
        return None;
    }
    let row = row as usize;
    if row == 0 {
        return Some(Bar::Nominal);
    }
    let (k, which) = (row / PITCH as usize, row % PITCH as usize);
    match which {
        0 if k >= 1 && k <= perturbations => Some(Bar::Perturbed(k - 1)),
        1 if k >= 1 && k <= perturbations => Some(Bar::Recovered(k - 1)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_click_finds_its_bar() {
        // Rows: 0 nominal; 3, 4 the first perturbation; 6, 7 the second; 5 a gap.
        assert_eq!(bar_at(0.2, 2), Some(Bar::Nominal));
        assert_eq!(bar_at(3.1, 2), Some(Bar::Perturbed(0)));
        assert_eq!(bar_at(3.9, 2), Some(Bar::Recovered(0)));
        assert_eq!(bar_at(6.0, 2), Some(Bar::Perturbed(1)));
        assert_eq!(bar_at(7.3, 2), Some(Bar::Recovered(1)));
        assert_eq!(bar_at(5.0, 2), None);
        assert_eq!(bar_at(3.5, 2), None, "between two bars");
        assert_eq!(bar_at(9.0, 2), None, "below the last");
        assert_eq!(bar_at(-1.0, 2), None);
    }
}

//! The status line at the bottom of the window: what runs, its pace, its best so far.

use crate::app::evolution::EvolutionView;
use bevy_egui::egui;

pub fn status_line(ui: &mut egui::Ui, view: &EvolutionView) {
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

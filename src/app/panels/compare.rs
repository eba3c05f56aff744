//! The Compare and record panel: the trails, a second arena beside the first on the same
//! trial (a baseline, a pinned swarm, or a robustness case's recovered choice), and the
//! record button; and, while comparing, each arena's caption above it.

use crate::animation::colours;
use crate::app::arena::{ArenaStyle, arena_centre, world_to_window};
use crate::app::compare::{CompareWith, Comparison, Pinned};
use crate::app::recorder::Recorder;
use crate::app::showing::Showing;
use crate::app::simulation::Trial;
use bevy::prelude::*;
use bevy_egui::egui;

pub fn compare_controls(
    ui: &mut egui::Ui,
    comparison: &mut Comparison,
    recorder: &mut Recorder,
    style: &mut ArenaStyle,
    showing: &Showing,
    trial: Option<&Trial>,
) {
    ui.checkbox(&mut style.show_trails, "Show trails")
        .on_hover_text("Draw each agent's path over the last 200 steps (2 s at 100 steps/s)");
    let shown = match &comparison.with {
        CompareWith::Nothing => "nothing".to_string(),
        CompareWith::Baseline(k) => format!("baseline {}", showing.baselines[*k].name()),
        CompareWith::Swarm(p) => p.label.clone(),
    };
    let mut chosen = None;
    egui::ComboBox::from_label("compare with")
        .selected_text(shown)
        .show_ui(ui, |ui| {
            if ui
                .selectable_label(comparison.with == CompareWith::Nothing, "nothing")
                .clicked()
            {
                chosen = Some(CompareWith::Nothing);
            }
            for (k, b) in showing.baselines.iter().enumerate() {
                let on = comparison.with == CompareWith::Baseline(k);
                if ui
                    .selectable_label(on, format!("baseline {}", b.name()))
                    .clicked()
                {
                    chosen = Some(CompareWith::Baseline(k));
                }
            }
            if let CompareWith::Swarm(p) = &comparison.with {
                let _ = ui.selectable_label(true, &p.label);
            }
        })
        .response
        .on_hover_text(
            "A second arena beside the first, in lockstep on the same trial (scene, perturbation and seed), with another swarm",
        );
    if let Some(with) = chosen {
        comparison.with = with;
    }
    if let Some(t) = trial
        && ui
            .button("Pin the shown swarm for comparison")
            .on_hover_text(
                "Compare the swarm shown now with whatever you show next: pick another cell in a heatmap, a baseline, or a perturbation",
            )
            .clicked()
    {
        comparison.with = CompareWith::Swarm(Box::new(Pinned {
            swarm: t.swarm.clone(),
            controller_of_dog: t.controller_of_dog.clone(),
            label: format!("pinned: {}", short(&t.label)),
        }));
    }
    if let Some(problem) = &comparison.problem {
        ui.colored_label(egui::Color32::from_rgb(240, 120, 100), problem);
    }
    let compared = comparison.active();
    let what = if compared {
        "Record both as GIF"
    } else {
        "Record GIF"
    };
    if let Some(t) = trial {
        let path = recorder.path_for(t, compared);
        let button = ui
            .add_enabled(!recorder.busy(), egui::Button::new(what))
            .on_hover_text(format!(
                "Write the trial shown, from its start, as an animated GIF (drawn as `sheepdog replay --animation` draws it) to {}",
                path.display()
            ));
        if button.clicked() {
            recorder.start(t, comparison, style.show_trails);
        }
    }
    if let Some(m) = &recorder.message {
        ui.add(egui::Label::new(egui::RichText::new(m).small()).wrap());
    }
}

/// A trial's label up to its seed, for a caption.
fn short(label: &str) -> &str {
    label.split(": ").next().unwrap_or(label)
}

/// While comparing, each arena's caption above it: what it captured, and what it shows,
/// cut to the arena's width.
pub fn arena_captions(ui: &egui::Ui, rect: egui::Rect, trial: &Trial, comparison: &Comparison) {
    let Some(other) = &comparison.recording else {
        return;
    };
    let rect = Rect::new(rect.min.x, rect.min.y, rect.max.x, rect.max.y);
    let m = other.at(trial.step);
    let scene = &trial.sim.scene;
    let captions = [
        (
            trial.captured,
            trial.total_sheep(),
            short(&trial.label).to_string(),
            [scene.arena.width, scene.arena.height],
        ),
        (
            m.captured,
            other.total_sheep,
            short(&other.title).to_string(),
            other.arena,
        ),
    ];
    let [r, g, b] = colours::TEXT.0;
    let text_colour = egui::Color32::from_rgb(r, g, b);
    for (k, (captured, total, what, [w, h])) in captions.into_iter().enumerate() {
        let centre = arena_centre(true, k);
        let half = Vec2::new(w as f32 / 2.0, h as f32 / 2.0);
        let top_left = world_to_window(rect, true, centre + Vec2::new(-half.x, half.y));
        let top_right = world_to_window(rect, true, centre + half);
        let clip = egui::Rect::from_min_max(
            egui::pos2(top_left.x, rect.min.y),
            egui::pos2(top_right.x, top_left.y),
        );
        let painter = ui.painter().with_clip_rect(clip);
        let at = egui::pos2(top_left.x, top_left.y - 4.0);
        painter.text(
            at - egui::vec2(0.0, 15.0),
            egui::Align2::LEFT_BOTTOM,
            format!("captured {captured}/{total}"),
            egui::FontId::proportional(14.0),
            text_colour,
        );
        painter.text(
            at,
            egui::Align2::LEFT_BOTTOM,
            what,
            egui::FontId::proportional(11.0),
            text_colour.gamma_multiply(0.8),
        );
    }
}

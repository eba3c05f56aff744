//! The Arena panel: play, pause, step and restart (and their keys), the speed, the radar
//! rays, the legend, which swarm and which perturbation the arena shows, and the trial's
//! progress.

use crate::animation::colours::{DOG, FAULT, PEN, SHEEP, WALL};
use crate::app::arena::{ArenaStyle, colour};
use crate::app::showing::{ShowMode, Showing};
use crate::app::simulation::{Pace, Playback, Trial};
use bevy::prelude::*;
use bevy_egui::egui;

pub fn arena_controls(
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
        .map_or("none (as the run evaluated it)".to_string(), |k| {
            names[k].clone()
        });
    let mut chosen = showing.perturbation;
    egui::ComboBox::from_label("perturbation")
        .selected_text(current)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut chosen, None, "none (as the run evaluated it)");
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
    if matches!(showing.mode, ShowMode::Elite(_) | ShowMode::Case(_))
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
        ShowMode::Case(c) => c.label.clone(),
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
    let row = |ui: &mut egui::Ui, c: crate::animation::colours::Rgb, mark: Mark, text: &str| {
        ui.horizontal(|ui| {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(16.0, 14.0), egui::Sense::hover());
            let c = colour(c).to_srgba();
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
pub fn keyboard(ctx: &egui::Context, playback: &mut Playback, showing: &mut Showing) {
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

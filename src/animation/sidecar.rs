//! The JSON beside an animation: for every frame, the step, the captured count, the pen
//! and every dog and sheep in the model's coordinates and in px, with the colour each is
//! drawn in; so that a reader (or a test) can find any agent in any frame.

use super::{Animation, colours, draw};
use serde::Serialize;

impl Animation {
    /// Where every agent and the pen are drawn in every frame, in the model's units and
    /// in px, and the colours they are drawn in.
    pub fn sidecar(&self) -> Sidecar {
        let steps = self.frame_steps();
        let panels = self
            .panels
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let layout = draw::Layout::new(self.style.size, r.arena, r.body_radius);
                let offset = (k as u32 * self.style.size) as f32;
                let at = |x: f64, y: f64| {
                    let (px, py) = layout.px(x, y);
                    [
                        round2(x),
                        round2(y),
                        round2((px + offset) as f64),
                        round2(py as f64),
                    ]
                };
                let distinct = r.controllers_distinct();
                let frames = steps
                    .iter()
                    .map(|&s| {
                        let m = r.at(s);
                        SidecarFrame {
                            step: m.step,
                            captured: m.captured,
                            pen: {
                                let [x, y, px, py] = at(m.pen[0], m.pen[1]);
                                SidecarPen {
                                    x,
                                    y,
                                    radius: m.pen[2],
                                    px,
                                    py,
                                    radius_px: round2(m.pen[2] * layout.scale as f64),
                                }
                            },
                            dogs: m
                                .dogs
                                .iter()
                                .enumerate()
                                .map(|(i, p)| {
                                    let [x, y, px, py] = at(p.position.x, p.position.y);
                                    let colour = colours::dog_colour(
                                        r.controller_of_dog[i],
                                        distinct,
                                        &m.effects[i],
                                    );
                                    SidecarAgent {
                                        id: i as u32,
                                        x,
                                        y,
                                        px,
                                        py,
                                        colour: colour.hex(),
                                        struck: colours::fault_colour(&m.effects[i]).is_some(),
                                    }
                                })
                                .collect(),
                            sheep: m
                                .sheep
                                .iter()
                                .map(|(id, p)| {
                                    let [x, y, px, py] = at(p.position.x, p.position.y);
                                    SidecarAgent {
                                        id: *id,
                                        x,
                                        y,
                                        px,
                                        py,
                                        colour: colours::SHEEP.hex(),
                                        struck: false,
                                    }
                                })
                                .collect(),
                        }
                    })
                    .collect();
                SidecarPanel {
                    title: r.title.clone(),
                    seed: r.seed,
                    perturbation: r.perturbation.clone(),
                    left_px: offset,
                    total_sheep: r.total_sheep,
                    captured: r.outcome.captured,
                    score: r.outcome.score,
                    dog_radius_px: layout.dog_radius,
                    fault_ring_px: layout.fault_ring_radius(),
                    sheep_radius_px: layout.sheep_radius,
                    frames,
                }
            })
            .collect();
        Sidecar {
            simulation_version: crate::sim::SIMULATION_VERSION,
            width: self.width(),
            height: self.style.size,
            every: self.every,
            delay_cs: self.delay_cs(),
            frames: steps.len(),
            colours: SidecarColours {
                background: colours::BACKGROUND.hex(),
                pen: colours::PEN.hex(),
                pen_floor: colours::PEN_FLOOR.hex(),
                sheep: colours::SHEEP.hex(),
                dog: colours::DOG.hex(),
                fault_ring: colours::FAULT.hex(),
                wall: colours::WALL.hex(),
            },
            panels,
        }
    }
}

fn round2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// The JSON beside an animation.
#[derive(Serialize, Debug)]
pub struct Sidecar {
    pub simulation_version: u32,
    pub width: u32,
    pub height: u32,
    pub every: u32,
    pub delay_cs: u16,
    pub frames: usize,
    pub colours: SidecarColours,
    pub panels: Vec<SidecarPanel>,
}

#[derive(Serialize, Debug)]
pub struct SidecarColours {
    pub background: String,
    pub pen: String,
    pub pen_floor: String,
    pub sheep: String,
    pub dog: String,
    pub fault_ring: String,
    pub wall: String,
}

#[derive(Serialize, Debug)]
pub struct SidecarPanel {
    pub title: String,
    pub seed: u64,
    pub perturbation: Option<String>,
    /// The panel's left edge in the animation, px.
    pub left_px: f32,
    pub total_sheep: u32,
    /// What the evaluator scored for the trial.
    pub captured: u32,
    pub score: f64,
    pub dog_radius_px: f32,
    /// The radius of the red ring around a struck dog.
    pub fault_ring_px: f32,
    pub sheep_radius_px: f32,
    pub frames: Vec<SidecarFrame>,
}

#[derive(Serialize, Debug)]
pub struct SidecarFrame {
    pub step: u32,
    pub captured: u32,
    pub pen: SidecarPen,
    pub dogs: Vec<SidecarAgent>,
    pub sheep: Vec<SidecarAgent>,
}

#[derive(Serialize, Debug)]
pub struct SidecarPen {
    pub x: f64,
    pub y: f64,
    pub radius: f64,
    pub px: f64,
    pub py: f64,
    pub radius_px: f64,
}

/// An agent in a frame: model coordinates, where its centre is drawn (px, in the whole
/// animation) and the colour its body is drawn in.
#[derive(Serialize, Debug)]
pub struct SidecarAgent {
    /// A dog's index, or a sheep's index at the start of the trial.
    pub id: u32,
    pub x: f64,
    pub y: f64,
    pub px: f64,
    pub py: f64,
    pub colour: String,
    /// Whether a fault strikes the dog now (it is drawn in the fault's colour, ringed).
    pub struck: bool,
}

//! One moment of a recorded trial drawn on the CPU, as the workbench's arena draws it:
//! walls, the pen, trails, sheep and dogs with their headings (dogs in their controllers'
//! colours where the swarm is heterogeneous, struck dogs in their fault's colour and
//! ringed), under a caption with the step, the sheep captured and the perturbation.

use super::colours::{self, Rgb};
use super::recording::{Moment, Recording};
use super::text::{draw_text, text_width};
use crate::sim::world::Pose;
use tiny_skia::{FillRule, LineCap, Paint, Path, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// How an animation is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    /// Each arena's image is this many px square (a caption band on top, the arena below).
    pub size: u32,
    /// Each agent's trail: its path over this many past steps (0: no trails).
    pub trail: u32,
}

impl Style {
    pub const DEFAULT_SIZE: u32 = 400;
    /// 2 s at the workbench's and the animations' pace of 100 steps a second.
    pub const DEFAULT_TRAIL: u32 = 200;
    /// The smallest image that still has room for its caption.
    pub const MIN_SIZE: u32 = 120;
    pub const MAX_SIZE: u32 = 2000;
}

impl Default for Style {
    fn default() -> Self {
        Style {
            size: Self::DEFAULT_SIZE,
            trail: Self::DEFAULT_TRAIL,
        }
    }
}

/// Where the arena sits in a panel of `size` px, and how big its agents are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    pub size: u32,
    /// The caption band's height, px.
    pub band: f32,
    /// Px per model px.
    pub scale: f32,
    /// The arena's top-left corner, px.
    pub left: f32,
    pub top: f32,
    pub sheep_radius: f32,
    pub dog_radius: f32,
}

impl Layout {
    pub fn new(size: u32, arena: [f64; 2], body_radius: f64) -> Layout {
        let s = size as f32;
        let band = (s * 0.085).round().max(22.0);
        // The arena and a margin of 1/30 of it on every side fit below the caption.
        let (w, h) = (arena[0] as f32, arena[1] as f32);
        let scale = (s / (w * 16.0 / 15.0)).min((s - band) / (h * 16.0 / 15.0));
        let r = body_radius as f32;
        Layout {
            size,
            band,
            scale,
            left: (s - w * scale) / 2.0,
            top: band + (s - band - h * scale) / 2.0,
            sheep_radius: (r * scale).max(2.6),
            // A dog is drawn a little larger than its body, to be seen (as in the window).
            dog_radius: ((r + 1.5) * scale).max(3.6),
        }
    }

    /// The radius of the red ring around a struck dog, px.
    pub fn fault_ring_radius(&self) -> f32 {
        self.dog_radius + (4.0 * self.scale).max(2.5)
    }

    /// A point of the model's frame (y down, origin at the arena's top-left corner) in px.
    pub fn px(&self, x: f64, y: f64) -> (f32, f32) {
        (
            self.left + x as f32 * self.scale,
            self.top + y as f32 * self.scale,
        )
    }
}

fn paint(colour: Rgb, opacity: f32) -> Paint<'static> {
    let mut p = Paint::default();
    let [r, g, b] = colour.0;
    p.set_color_rgba8(r, g, b, (opacity * 255.0).round() as u8);
    p.anti_alias = true;
    p
}

/// `path`'s outline, `width` px wide with round ends, in `colour` at `opacity`.
fn outline(pixmap: &mut Pixmap, path: Option<Path>, width: f32, colour: Rgb, opacity: f32) {
    if let Some(path) = path {
        let stroke = Stroke {
            width,
            line_cap: LineCap::Round,
            ..Stroke::default()
        };
        pixmap.stroke_path(
            &path,
            &paint(colour, opacity),
            &stroke,
            Transform::identity(),
            None,
        );
    }
}

fn disc(pixmap: &mut Pixmap, (x, y): (f32, f32), r: f32, colour: Rgb) {
    if let Some(path) = PathBuilder::from_circle(x, y, r) {
        pixmap.fill_path(
            &path,
            &paint(colour, 1.0),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    }
}

fn ring(pixmap: &mut Pixmap, (x, y): (f32, f32), r: f32, width: f32, colour: Rgb) {
    outline(
        pixmap,
        PathBuilder::from_circle(x, y, r),
        width,
        colour,
        1.0,
    );
}

fn segment(pixmap: &mut Pixmap, a: (f32, f32), b: (f32, f32), width: f32, colour: Rgb) {
    let mut pb = PathBuilder::new();
    pb.move_to(a.0, a.1);
    pb.line_to(b.0, b.1);
    outline(pixmap, pb.finish(), width, colour, 1.0);
}

/// A heading tick: from the body's edge outward along its heading.
fn heading(
    pixmap: &mut Pixmap,
    at: (f32, f32),
    pose: &Pose,
    from: f32,
    to: f32,
    width: f32,
    colour: Rgb,
) {
    let (dx, dy) = (pose.direction.x as f32, pose.direction.y as f32);
    segment(
        pixmap,
        (at.0 + dx * from, at.1 + dy * from),
        (at.0 + dx * to, at.1 + dy * to),
        width,
        colour,
    );
}

/// The trail of one agent: its positions at the given moments, as one thin line.
fn trail(
    pixmap: &mut Pixmap,
    layout: &Layout,
    points: impl Iterator<Item = (f64, f64)>,
    colour: Rgb,
    opacity: f32,
) {
    let mut pb = PathBuilder::new();
    let mut any = false;
    for (x, y) in points {
        let (px, py) = layout.px(x, y);
        if any {
            pb.line_to(px, py);
        } else {
            pb.move_to(px, py);
            any = true;
        }
    }
    let width = (layout.scale * 1.2).max(1.0);
    outline(pixmap, pb.finish(), width, colour, opacity);
}

/// The caption's two lines for the moment after `step` steps.
pub fn caption(r: &Recording, m: &Moment) -> [String; 2] {
    let struck = m
        .effects
        .iter()
        .filter(|e| colours::fault_colour(e).is_some())
        .count();
    let mut second = format!(
        "step {}/{}   captured {}/{}",
        m.step, r.steps_per_trial, m.captured, r.total_sheep
    );
    if let Some(p) = &r.perturbation {
        second += &format!("   perturbed: {p}");
    }
    if struck > 0 {
        second += &format!("   struck: {struck}");
    }
    [r.title.clone(), second]
}

/// `text` cut to fit `width` px at `height`, with an ellipsis where it was cut.
fn fitted(text: &str, width: f32, height: f32) -> String {
    if text_width(text, height) <= width {
        return text.to_string();
    }
    let mut chars: Vec<char> = text.chars().collect();
    while !chars.is_empty() {
        chars.pop();
        let cut: String = chars.iter().collect::<String>() + "…";
        if text_width(&cut, height) <= width {
            return cut;
        }
    }
    String::new()
}

/// The moment after `step` steps of `r`, drawn in a panel `style.size` px square.
pub fn draw_moment(r: &Recording, step: u32, style: &Style) -> Pixmap {
    let layout = Layout::new(style.size, r.arena, r.body_radius);
    let mut pixmap = Pixmap::new(style.size, style.size).expect("a panel is at least 1 px");
    let [br, bg, bb] = colours::BACKGROUND.0;
    pixmap.fill(tiny_skia::Color::from_rgba8(br, bg, bb, 255));
    let m = r.at(step);

    // The pen's floor and edge, then the walls.
    let (pen, pen_r) = (
        layout.px(m.pen[0], m.pen[1]),
        m.pen[2] as f32 * layout.scale,
    );
    disc(&mut pixmap, pen, pen_r, colours::PEN_FLOOR);
    let line = (layout.scale * 1.5).max(1.2);
    ring(&mut pixmap, pen, pen_r, line, colours::PEN);
    let (x0, y0) = layout.px(0.0, 0.0);
    let (w, h) = (r.arena[0] as f32, r.arena[1] as f32);
    let walls = Rect::from_xywh(x0, y0, w * layout.scale, h * layout.scale);
    outline(
        &mut pixmap,
        walls.map(PathBuilder::from_rect),
        line,
        colours::WALL,
        1.0,
    );

    let distinct = r.controllers_distinct();
    let dog_colour =
        |m: &Moment, i: usize| colours::dog_colour(r.controller_of_dog[i], distinct, &m.effects[i]);
    if style.trail > 0 {
        let past = r.trail(step, style.trail);
        for &(id, _) in &m.sheep {
            let points = past.iter().filter_map(|p| {
                let pos = p.sheep_with(id)?.position;
                Some((pos.x, pos.y))
            });
            trail(
                &mut pixmap,
                &layout,
                points,
                colours::SHEEP,
                colours::SHEEP_TRAIL_OPACITY,
            );
        }
        for i in 0..m.dogs.len() {
            let points = past
                .iter()
                .map(|p| (p.dogs[i].position.x, p.dogs[i].position.y));
            trail(
                &mut pixmap,
                &layout,
                points,
                dog_colour(m, i),
                colours::DOG_TRAIL_OPACITY,
            );
        }
    }

    let tick = (layout.scale * 1.0).max(1.0);
    for (_, pose) in &m.sheep {
        let at = layout.px(pose.position.x, pose.position.y);
        let rs = layout.sheep_radius;
        disc(&mut pixmap, at, rs, colours::SHEEP);
        heading(
            &mut pixmap,
            at,
            pose,
            rs,
            rs + (3.0 * layout.scale).max(2.0),
            tick,
            colours::SHEEP,
        );
    }
    // Dogs over sheep, so that a dog is never hidden.
    for (i, pose) in m.dogs.iter().enumerate() {
        let at = layout.px(pose.position.x, pose.position.y);
        let rd = layout.dog_radius;
        let colour = dog_colour(m, i);
        if colours::fault_colour(&m.effects[i]).is_some() {
            ring(
                &mut pixmap,
                at,
                layout.fault_ring_radius(),
                tick * 1.5,
                colours::FAULT,
            );
        }
        disc(&mut pixmap, at, rd, colour);
        heading(
            &mut pixmap,
            at,
            pose,
            rd,
            rd + (7.0 * layout.scale).max(4.0),
            tick * 1.5,
            colour,
        );
    }

    let lines = caption(r, m);
    let height = layout.band * 0.36;
    let margin = layout.band * 0.12;
    let width = style.size as f32 - 2.0 * margin;
    for (k, text) in lines.iter().enumerate() {
        let y = margin + k as f32 * layout.band * 0.44;
        draw_text(
            &mut pixmap,
            &fitted(text, width, height),
            margin,
            y,
            height,
            colours::TEXT,
        );
    }
    pixmap
}

/// Several panels side by side, each `style.size` px square: the moment after `step`
/// steps of each recording.
pub fn draw_panels(recordings: &[Recording], step: u32, style: &Style) -> Pixmap {
    let size = style.size as usize;
    let mut canvas =
        Pixmap::new(style.size * recordings.len() as u32, style.size).expect("at least one panel");
    let row = 4 * size * recordings.len();
    for (k, r) in recordings.iter().enumerate() {
        let panel = draw_moment(r, step, style);
        for y in 0..size {
            let from = &panel.data()[4 * size * y..4 * size * (y + 1)];
            let at = row * y + 4 * size * k;
            canvas.data_mut()[at..at + 4 * size].copy_from_slice(from);
        }
    }
    canvas
}

//! The arena: cameras, where the arena sits in the window, and drawing walls, pen, trails,
//! dogs, sheep and (optionally) the dogs' radar rays with gizmos, every frame; in compare
//! mode, the compared trial beside the shown one, at the same step.

use super::compare::Comparison;
use super::simulation::{Body, Dog, RadarView, Sheep, Trails, Trial};
use crate::animation::colours::{self, Rgb};
use crate::sim::geometry::Vec2 as SimVec2;
use crate::sim::world::Pose;
use bevy::camera::visibility::RenderLayers;
use bevy::camera::{CameraOutputMode, ScalingMode, Viewport};
use bevy::prelude::*;
use bevy::render::render_resource::BlendState;
use bevy::window::PrimaryWindow;
use bevy_egui::{EguiGlobalSettings, PrimaryEguiContext};

/// World units that always fit in the arena's part of the window: the 600 px arena and a margin.
pub const VIEW: f32 = 640.0;

#[derive(Component)]
pub struct ArenaCamera;

/// The part of the window (logical px) the panels leave for the arena.
#[derive(Resource, Default, Clone, Copy, Debug)]
pub struct ArenaRect(pub Option<Rect>);

/// Arena display options.
#[derive(Resource, Clone, Debug)]
pub struct ArenaStyle {
    pub show_rays: bool,
    /// Each agent's path over the last `Trails::STEPS` steps.
    pub show_trails: bool,
}

impl Default for ArenaStyle {
    fn default() -> Self {
        ArenaStyle {
            show_rays: false,
            show_trails: true,
        }
    }
}

/// One of the arena's colours (`animation::colours`, which the animations share).
pub fn colour(c: Rgb) -> Color {
    let [r, g, b] = c.0;
    Color::srgb_u8(r, g, b)
}

pub fn background() -> Color {
    colour(colours::BACKGROUND)
}

/// The centre of arena `which` (0: the trial shown, 1: the compared one) in the world:
/// side by side when comparing.
pub fn arena_centre(comparing: bool, which: usize) -> Vec2 {
    match (comparing, which) {
        (false, _) => Vec2::ZERO,
        (true, 0) => Vec2::new(-VIEW / 2.0, 0.0),
        (true, _) => Vec2::new(VIEW / 2.0, 0.0),
    }
}

/// The world's width the arena camera keeps in view.
fn view_width(comparing: bool) -> f32 {
    if comparing { 2.0 * VIEW } else { VIEW }
}

/// Where a world point is drawn in the window (logical px), the arena camera filling
/// `rect` as its `AutoMin` scaling does.
pub fn world_to_window(rect: Rect, comparing: bool, p: Vec2) -> Vec2 {
    let scale = (rect.width() / view_width(comparing)).min(rect.height() / VIEW);
    rect.center() + Vec2::new(p.x, -p.y) * scale
}

/// The model's frame (y down, origin at the top-left corner) to the world's (y up, origin
/// at the arena's centre).
pub fn to_world(p: SimVec2, width: f64, height: f64) -> Vec2 {
    Vec2::new((p.x - width / 2.0) as f32, (height / 2.0 - p.y) as f32)
}

fn direction_to_world(d: SimVec2) -> Vec2 {
    Vec2::new(d.x as f32, -d.y as f32)
}

pub fn setup_cameras(mut commands: Commands, mut egui: ResMut<EguiGlobalSettings>) {
    // Two cameras: the arena's, with a viewport in the space the panels leave, and a
    // full-window one that draws only egui over it.
    egui.auto_create_primary_context = false;
    commands.spawn((
        Camera2d,
        ArenaCamera,
        Projection::Orthographic(OrthographicProjection {
            scaling_mode: ScalingMode::AutoMin {
                min_width: VIEW,
                min_height: VIEW,
            },
            ..OrthographicProjection::default_2d()
        }),
    ));
    commands.spawn((
        PrimaryEguiContext,
        Camera2d,
        RenderLayers::none(),
        Camera {
            order: 1,
            output_mode: CameraOutputMode::Write {
                blend_state: Some(BlendState::ALPHA_BLENDING),
                clear_color: ClearColorConfig::None,
            },
            clear_color: ClearColorConfig::Custom(Color::NONE),
            ..default()
        },
    ));
}

/// The arena camera's viewport in physical px, from the free rect of the last frame.
pub fn arena_viewport(rect: Rect, window: &Window) -> Viewport {
    let sf = window.scale_factor();
    let pos = UVec2::new(
        (rect.min.x * sf).max(0.0) as u32,
        (rect.min.y * sf).max(0.0) as u32,
    );
    let size = UVec2::new((rect.width() * sf) as u32, (rect.height() * sf) as u32)
        .min(window.physical_size().saturating_sub(pos))
        .max(UVec2::ONE);
    Viewport {
        physical_position: pos,
        physical_size: size,
        ..default()
    }
}

pub fn place_arena(
    rect: Res<ArenaRect>,
    comparison: Res<Comparison>,
    window: Single<&Window, With<PrimaryWindow>>,
    mut camera: Single<(&mut Camera, &mut Projection), With<ArenaCamera>>,
) {
    let (camera, projection) = &mut *camera;
    if let Some(r) = rect.0 {
        camera.viewport = Some(arena_viewport(r, &window));
    }
    let width = view_width(comparison.active());
    if let Projection::Orthographic(o) = &mut **projection
        && !matches!(o.scaling_mode, ScalingMode::AutoMin { min_width, .. } if min_width == width)
    {
        o.scaling_mode = ScalingMode::AutoMin {
            min_width: width,
            min_height: VIEW,
        };
    }
}

/// A dog as an arena draws it.
struct DogMark {
    pose: Pose,
    colour: Color,
    struck: bool,
}

/// What both arenas draw the same way: walls, pen, trails, sheep and dogs, about `centre`.
struct ArenaDrawing<'a> {
    centre: Vec2,
    arena: [f64; 2],
    body_radius: f32,
    /// Pen centre (model frame) and radius.
    pen: (SimVec2, f32),
    sheep: Vec<Pose>,
    dogs: Vec<DogMark>,
    /// Each dog's and each sheep's trail, oldest point first.
    trails: Vec<(Color, Box<dyn Iterator<Item = SimVec2> + 'a>)>,
}

impl ArenaDrawing<'_> {
    fn at(&self, p: SimVec2) -> Vec2 {
        self.centre + to_world(p, self.arena[0], self.arena[1])
    }

    fn draw(mut self, gizmos: &mut Gizmos) {
        let [w, h] = self.arena;
        let r = self.body_radius;
        gizmos.rect_2d(
            self.centre,
            Vec2::new(w as f32, h as f32),
            colour(colours::WALL),
        );
        gizmos
            .circle_2d(self.at(self.pen.0), self.pen.1, colour(colours::PEN))
            .resolution(96);
        for (c, points) in std::mem::take(&mut self.trails) {
            let points: Vec<Vec2> = points.map(|p| self.centre + to_world(p, w, h)).collect();
            gizmos.linestrip_2d(points, c);
        }
        let sheep = colour(colours::SHEEP);
        for pose in &self.sheep {
            let p = self.at(pose.position);
            gizmos.circle_2d(p, r, sheep).resolution(12);
            gizmos.line_2d(p, p + direction_to_world(pose.direction) * (r + 4.0), sheep);
        }
        for dog in &self.dogs {
            let p = self.at(dog.pose.position);
            if dog.struck {
                gizmos
                    .circle_2d(p, r + 5.0, colour(colours::FAULT))
                    .resolution(16);
            }
            // A dog is drawn a little larger than its body, with a heading arrow, to be seen.
            gizmos.circle_2d(p, r + 1.5, dog.colour).resolution(16);
            gizmos
                .arrow_2d(
                    p,
                    p + direction_to_world(dog.pose.direction) * (r + 9.0),
                    dog.colour,
                )
                .with_tip_length(4.0);
        }
    }
}

#[allow(clippy::too_many_arguments)]
pub fn draw_arena(
    mut gizmos: Gizmos,
    trial: Option<Res<Trial>>,
    style: Res<ArenaStyle>,
    trails: Res<Trails>,
    comparison: Res<Comparison>,
    dogs: Query<(&Dog, &Body, &RadarView)>,
    sheep: Query<(&Sheep, &Body)>,
) {
    let Some(trial) = trial else { return };
    let scene = &trial.sim.scene;
    let comparing = comparison.active();
    let distinct = trial.controllers_distinct();
    let dog_trail = colours::DOG_TRAIL_OPACITY;
    let sheep_trail = colour(colours::SHEEP).with_alpha(colours::SHEEP_TRAIL_OPACITY);
    let mut shown = ArenaDrawing {
        centre: arena_centre(comparing, 0),
        arena: [scene.arena.width, scene.arena.height],
        body_radius: scene.body_radius as f32,
        pen: (trial.sim.pen_centre, scene.pen.radius as f32),
        sheep: sheep.iter().map(|(_, b)| b.0).collect(),
        dogs: Vec::new(),
        trails: Vec::new(),
    };
    let mut by_index: Vec<(&Dog, &Body, &RadarView)> = dogs.iter().collect();
    by_index.sort_by_key(|(d, _, _)| d.index);
    for (dog, body, radar) in &by_index {
        let effects = trial.effects_on(dog.index);
        let c = colours::dog_colour(trial.controller_of_dog[dog.index], distinct, &effects);
        if style.show_rays {
            draw_rays(&mut gizmos, &trial, body, radar, shown.at(body.0.position));
        }
        if style.show_trails
            && let Some(t) = trails.dogs.get(dog.index)
        {
            let now = std::iter::once(body.0.position);
            shown.trails.push((
                colour(c).with_alpha(dog_trail),
                Box::new(t.iter().copied().chain(now)),
            ));
        }
        shown.dogs.push(DogMark {
            pose: body.0,
            colour: colour(c),
            struck: colours::fault_colour(&effects).is_some(),
        });
    }
    if style.show_trails {
        for (s, body) in &sheep {
            if let Some(t) = trails.sheep.get(&s.id) {
                let now = std::iter::once(body.0.position);
                shown
                    .trails
                    .push((sheep_trail, Box::new(t.iter().copied().chain(now))));
            }
        }
    }
    shown.draw(&mut gizmos);

    // The compared trial, at the same step.
    let Some(other) = &comparison.recording else {
        return;
    };
    let m = other.at(trial.step);
    let distinct = other.controllers_distinct();
    let past = other.trail(trial.step, Trails::STEPS);
    let mut beside = ArenaDrawing {
        centre: arena_centre(true, 1),
        arena: other.arena,
        body_radius: other.body_radius as f32,
        pen: (SimVec2::new(m.pen[0], m.pen[1]), m.pen[2] as f32),
        sheep: m.sheep.iter().map(|(_, p)| *p).collect(),
        dogs: Vec::new(),
        trails: Vec::new(),
    };
    for (i, pose) in m.dogs.iter().enumerate() {
        let c = colours::dog_colour(other.controller_of_dog[i], distinct, &m.effects[i]);
        if style.show_trails {
            let points = past.iter().map(move |p| p.dogs[i].position);
            beside
                .trails
                .push((colour(c).with_alpha(dog_trail), Box::new(points)));
        }
        beside.dogs.push(DogMark {
            pose: *pose,
            colour: colour(c),
            struck: colours::fault_colour(&m.effects[i]).is_some(),
        });
    }
    if style.show_trails {
        for &(id, _) in &m.sheep {
            let points = past
                .iter()
                .filter_map(move |p| Some(p.sheep_with(id)?.position));
            beside.trails.push((sheep_trail, Box::new(points)));
        }
    }
    beside.draw(&mut gizmos);
}

fn draw_rays(gizmos: &mut Gizmos, trial: &Trial, body: &Body, radar: &RadarView, p: Vec2) {
    let range = trial.sim.dog_radar.range() as f32;
    let heading = body.0.heading;
    let ray = |angle: f64| {
        let a = heading + angle;
        Vec2::new(a.cos() as f32, -a.sin() as f32)
    };
    for angle in trial.sim.dog_radar.ray_angles() {
        gizmos.line_2d(p, p + ray(angle) * range, Color::srgba(0.6, 0.7, 1.0, 0.10));
    }
    let reading = radar.0;
    for (sighting, c) in [
        (reading.wall, colours::WALL),
        (reading.dog, colours::DOG),
        (reading.sheep, colours::SHEEP),
    ] {
        if let Some(hit) = sighting.hit() {
            gizmos.line_2d(
                p,
                p + ray(hit.angle) * hit.distance as f32,
                colour(c).with_alpha(0.8),
            );
        }
    }
}

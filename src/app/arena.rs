//! The arena: cameras, where the arena sits in the window, and drawing walls, pen, dogs,
//! sheep and (optionally) the dogs' radar rays with gizmos, every frame.

use super::simulation::{Body, Dog, RadarView, Sheep, Trial};
use crate::sim::geometry::Vec2 as SimVec2;
use crate::sim::perturbation::DogEffect;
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
#[derive(Resource, Clone, Debug, Default)]
pub struct ArenaStyle {
    pub show_rays: bool,
}

pub const DOG: Color = Color::srgb(0.98, 0.55, 0.15);
pub const SHEEP: Color = Color::srgb(0.95, 0.95, 0.92);
pub const PEN: Color = Color::srgb(0.25, 0.8, 0.35);
pub const WALL: Color = Color::srgb(0.6, 0.6, 0.65);
/// Faulty dogs (docs/MODEL.md §14): ringed, and coloured by their fault.
pub const FAULT: Color = Color::srgb(0.95, 0.2, 0.2);
pub const STOPPED: Color = Color::srgb(0.45, 0.45, 0.45);
pub const AT_RANDOM: Color = Color::srgb(0.85, 0.3, 0.9);
pub const BLIND: Color = Color::srgb(0.3, 0.45, 0.95);
pub const BACKGROUND: Color = Color::srgb(0.10, 0.11, 0.13);

/// A distinct colour per controller, for heterogeneous and allocated swarms.
pub fn controller_colour(k: usize) -> Color {
    Color::hsl((k as f32 * 137.508) % 360.0, 0.75, 0.6)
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
    window: Single<&Window, With<PrimaryWindow>>,
    mut camera: Single<&mut Camera, With<ArenaCamera>>,
) {
    if let Some(r) = rect.0 {
        camera.viewport = Some(arena_viewport(r, &window));
    }
}

pub fn draw_arena(
    mut gizmos: Gizmos,
    trial: Option<Res<Trial>>,
    style: Res<ArenaStyle>,
    dogs: Query<(&Dog, &Body, &RadarView)>,
    sheep: Query<&Body, With<Sheep>>,
) {
    let Some(trial) = trial else { return };
    let scene = &trial.sim.scene;
    let (w, h) = (scene.arena.width, scene.arena.height);
    let r = scene.body_radius as f32;
    gizmos.rect_2d(Vec2::ZERO, Vec2::new(w as f32, h as f32), WALL);
    let pen = to_world(trial.sim.pen_centre, w, h);
    gizmos
        .circle_2d(pen, scene.pen.radius as f32, PEN)
        .resolution(96);
    for body in &sheep {
        let p = to_world(body.0.position, w, h);
        gizmos.circle_2d(p, r, SHEEP).resolution(12);
        gizmos.line_2d(
            p,
            p + direction_to_world(body.0.direction) * (r + 4.0),
            SHEEP,
        );
    }
    let multi = trial.controllers_distinct();
    for (dog, body, radar) in &dogs {
        let p = to_world(body.0.position, w, h);
        let colour = if multi {
            controller_colour(trial.controller_of_dog[dog.index])
        } else {
            DOG
        };
        if style.show_rays {
            draw_rays(&mut gizmos, &trial, body, radar, p);
        }
        // A struck dog is drawn in its fault's colour and ringed in red.
        let effects = trial.effects_on(dog.index);
        let fault = effects.iter().find_map(|e| match e {
            DogEffect::Stop => Some(STOPPED),
            DogEffect::MoveAtRandom => Some(AT_RANDOM),
            DogEffect::Blind => Some(BLIND),
            DogEffect::Noise { .. } => None,
        });
        let colour = fault.unwrap_or(colour);
        if fault.is_some() {
            gizmos.circle_2d(p, r + 5.0, FAULT).resolution(16);
        }
        // A dog is drawn a little larger than its body, with a heading arrow, to be seen.
        gizmos.circle_2d(p, r + 1.5, colour).resolution(16);
        gizmos
            .arrow_2d(
                p,
                p + direction_to_world(body.0.direction) * (r + 9.0),
                colour,
            )
            .with_tip_length(4.0);
    }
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
    for (sighting, colour) in [
        (reading.wall, WALL),
        (reading.dog, DOG),
        (reading.sheep, SHEEP),
    ] {
        if let Some(hit) = sighting.hit() {
            gizmos.line_2d(
                p,
                p + ray(hit.angle) * hit.distance as f32,
                colour.with_alpha(0.8),
            );
        }
    }
}

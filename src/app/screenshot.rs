//! `--screenshot FILE --exit-after-frames N`: render N frames, save the whole window as a
//! PNG (with FILE.json beside it: where the arena and every agent were, and in compare
//! mode the compared arena's), then exit. For
//! figures, and to check the workbench on machines without a display (under Xvfb).

use super::arena::ArenaCamera;
use super::compare::Comparison;
use super::evolution::EvolutionView;
use super::simulation::{Body, Dog, Playback, Sheep, Trial};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::window::PrimaryWindow;
use std::path::PathBuf;

#[derive(Resource, Clone, Debug)]
pub struct ScreenshotPlan {
    pub path: Option<PathBuf>,
    pub frames: u32,
}

#[allow(clippy::too_many_arguments)]
pub fn screenshot_after_frames(
    mut commands: Commands,
    plan: Res<ScreenshotPlan>,
    mut frame: Local<u32>,
    mut exit: MessageWriter<AppExit>,
    mut playback: ResMut<Playback>,
    trial: Option<Res<Trial>>,
    view: Res<EvolutionView>,
    window: Single<&Window, With<PrimaryWindow>>,
    camera: Single<&Camera, With<ArenaCamera>>,
    dogs: Query<(&Dog, &Body)>,
    sheep: Query<(&Sheep, &Body)>,
    comparison: Res<Comparison>,
) {
    *frame += 1;
    if *frame == plan.frames {
        let Some(path) = plan.path.clone() else {
            exit.write(AppExit::Success);
            return;
        };
        // Freeze the arena so that the captured frame shows the state written down here.
        playback.playing = false;
        let viewport = camera.viewport.clone().unwrap_or_default();
        let mut d: Vec<_> = dogs
            .iter()
            .map(|(dog, b)| (dog.index, [b.0.position.x, b.0.position.y]))
            .collect();
        d.sort_by_key(|x| x.0);
        let mut s: Vec<_> = sheep
            .iter()
            .map(|(sh, b)| (sh.id, [b.0.position.x, b.0.position.y]))
            .collect();
        s.sort_by_key(|x| x.0);
        // The compared trial, at the shown trial's step, and where its arena is centred.
        let compared = comparison.recording.as_ref().zip(trial.as_ref()).map(|(r, t)| {
            let m = r.at(t.step);
            serde_json::json!({
                "centre": super::arena::arena_centre(true, 1).to_array(),
                "step": m.step,
                "captured": m.captured,
                "dogs": m.dogs.iter().map(|p| [p.position.x, p.position.y]).collect::<Vec<_>>(),
                "sheep": m.sheep.iter().map(|(_, p)| [p.position.x, p.position.y]).collect::<Vec<_>>(),
            })
        });
        let comparing = comparison.active();
        let layout = serde_json::json!({
            "window": [window.physical_width(), window.physical_height()],
            "arena_viewport": {
                "x": viewport.physical_position.x, "y": viewport.physical_position.y,
                "width": viewport.physical_size.x, "height": viewport.physical_size.y,
            },
            "view_size": super::arena::VIEW,
            "view_width": if comparing { 2.0 * super::arena::VIEW } else { super::arena::VIEW },
            "centre": super::arena::arena_centre(comparing, 0).to_array(),
            "compared": compared,
            "arena": trial.as_ref().map(|t| [t.sim.scene.arena.width, t.sim.scene.arena.height]),
            "pen": trial.as_ref().map(|t| [t.sim.scene.pen.x, t.sim.scene.pen.y, t.sim.scene.pen.radius]),
            "step": trial.as_ref().map(|t| t.step),
            "frame": *frame,
            "shown": trial.as_ref().map(|t| t.label.clone()),
            "generation": view.history.last().map(|r| r.metrics.generation),
            "dogs": d.iter().map(|x| x.1).collect::<Vec<_>>(),
            "sheep": s.iter().map(|x| x.1).collect::<Vec<_>>(),
        });
        commands.spawn(Screenshot::primary_window()).observe(
            move |event: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
                let saved = event
                    .image
                    .clone()
                    .try_into_dynamic()
                    .map_err(|e| format!("{e:?}"))
                    .and_then(|img| img.to_rgb8().save(&path).map_err(|e| e.to_string()));
                let sidecar = PathBuf::from(format!("{}.json", path.display()));
                match saved.and_then(|()| {
                    std::fs::write(&sidecar, layout.to_string()).map_err(|e| e.to_string())
                }) {
                    Ok(()) => {
                        info!("screenshot written: {}", path.display());
                        exit.write(AppExit::Success);
                    }
                    Err(e) => {
                        error!("cannot save the screenshot {}: {e}", path.display());
                        exit.write(AppExit::error());
                    }
                }
            },
        );
    }
    // Never hang where no frame is ever captured.
    if *frame > plan.frames + 600 {
        error!("no screenshot was captured within 600 frames");
        exit.write(AppExit::error());
    }
}

//! An animation's files: the GIF, and beside it its sidecar (`<name>.frames.json`) saying
//! where every agent is drawn in every frame; written together, atomically.

use super::atomic::write_all_atomic;
use crate::animation::Animation;
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};

/// What was written.
#[derive(Debug)]
pub struct WrittenAnimation {
    pub gif: PathBuf,
    pub sidecar: PathBuf,
    pub frames: usize,
    pub bytes: u64,
}

/// The sidecar's path for an animation at `gif`: `trial.gif` → `trial.frames.json`.
pub fn sidecar_path(gif: &Path) -> PathBuf {
    gif.with_extension("frames.json")
}

/// Refuses a path that is not a `.gif` before any trial is run for it.
pub fn check_animation_path(path: &Path) -> Result<()> {
    let gif = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"));
    let named = path
        .file_stem()
        .is_some_and(|s| !s.is_empty() && s != ".gif");
    if !gif || !named {
        bail!(
            "{}: an animation is written as GIF, so its name must end in .gif",
            path.display()
        );
    }
    Ok(())
}

pub fn write_animation(path: &Path, animation: &Animation) -> Result<WrittenAnimation> {
    check_animation_path(path)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let bytes = animation
        .gif()
        .with_context(|| format!("cannot encode {}", path.display()))?;
    let sidecar = sidecar_path(path);
    let sidecar_json = serde_json::to_vec(&animation.sidecar())?;
    // Both or neither: an animation never sits beside another one's sidecar.
    write_all_atomic(&[(path, &bytes), (&sidecar, &sidecar_json)])
        .with_context(|| format!("cannot write {} and {}", path.display(), sidecar.display()))?;
    Ok(WrittenAnimation {
        gif: path.to_path_buf(),
        sidecar,
        frames: animation.frame_steps().len(),
        bytes: bytes.len() as u64,
    })
}

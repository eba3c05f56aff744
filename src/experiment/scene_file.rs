//! Scene files (`scenes/*.ron`): read, checked, and refused with every problem named.

use super::ron_file::{FileError, Problem, read_ron};
use crate::sim::Scene;
use std::path::Path;

/// The study's three scenes, as shipped in `scenes/` (and built into the binary).
pub const SHIPPED: [(&str, &str); 3] = [
    ("easy", include_str!("../../scenes/easy.ron")),
    ("medium", include_str!("../../scenes/medium.ron")),
    ("difficult", include_str!("../../scenes/difficult.ron")),
];

/// A scene by name or path: `easy`, `medium` and `difficult` are `scenes/<name>.ron` when
/// that file exists (so that edits to it count) and the built-in copy otherwise, so the
/// binary works from any directory; anything else is a path.
pub fn load_named_scene(choice: &str) -> Result<Scene, FileError> {
    let Some((name, text)) = SHIPPED.iter().find(|(name, _)| *name == choice) else {
        return load_scene(Path::new(choice));
    };
    let path = Path::new("scenes").join(format!("{name}.ron"));
    if path.exists() {
        return load_scene(&path);
    }
    super::ron_file::parse_ron(text)
        .map_err(|p| FileError::single(Path::new(&format!("(built-in) scenes/{name}.ron")), p))
}

/// One of the study's scenes as built into the binary: `easy`, `medium` or `difficult`.
pub fn shipped_scene(name: &str) -> Scene {
    let (_, text) = SHIPPED
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("`{name}` is not a shipped scene"));
    super::ron_file::parse_ron(text).expect("the shipped scenes are valid")
}

/// Reads and checks a scene file.
pub fn load_scene(path: &Path) -> Result<Scene, FileError> {
    let (scene, text): (Scene, String) = read_ron(path)?;
    let problems: Vec<Problem> = scene
        .problems()
        .into_iter()
        .map(|p| Problem::located(&text, p.field, p.message))
        .collect();
    FileError::unless(path, problems, scene)
}

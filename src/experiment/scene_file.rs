//! Scene files (`scenes/*.ron`): read, checked, and refused with every problem named.

use super::ron_file::{FileError, Problem, locate_field, read_ron};
use crate::sim::Scene;
use std::path::Path;

/// Reads and checks a scene file.
pub fn load_scene(path: &Path) -> Result<Scene, FileError> {
    let (scene, text): (Scene, String) = read_ron(path)?;
    let problems: Vec<Problem> = scene
        .problems()
        .into_iter()
        .map(|p| {
            let (line, column) = locate_field(&text, &p.field).unwrap_or((0, 0));
            Problem {
                line,
                column,
                field: Some(p.field),
                message: p.message,
            }
        })
        .collect();
    if problems.is_empty() {
        Ok(scene)
    } else {
        Err(FileError {
            path: path.to_path_buf(),
            problems,
        })
    }
}

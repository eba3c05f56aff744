//! Environment files (`scenes/environments.ron`, docs/MODEL.md §19): a grid of dimensions
//! of change for randomised training and QED, read, checked against the scenes its trials
//! will change, and refused with every problem named.

use super::ron_file::{FileError, Problem, read_ron_or_built_in};
use crate::sim::Scene;
use crate::sim::environment::EnvironmentGrid;
use std::path::Path;

/// The shipped grid, built into the binary for use from any directory.
pub const SHIPPED: &str = include_str!("../../scenes/environments.ron");

/// The grid of `path`, or the shipped one when `path` is None, checked against every
/// scene in `scenes` (the scenes of the runs that will train in it).
pub fn load_environments(
    path: Option<&Path>,
    scenes: &[&Scene],
) -> Result<EnvironmentGrid, FileError> {
    let (grid, text, shown): (EnvironmentGrid, _, _) =
        read_ron_or_built_in(path, SHIPPED, "(built-in) scenes/environments.ron")?;
    let mut problems: Vec<Problem> = Vec::new();
    for scene in scenes {
        for p in grid.problems(scene) {
            let message = if scenes.len() > 1 {
                format!("in scene `{}`: {}", scene.name, p.message)
            } else {
                p.message
            };
            let problem = Problem::located(&text, p.field, message);
            if !problems.contains(&problem) {
                problems.push(problem);
            }
        }
    }
    FileError::unless(&shown, problems, grid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::scene_file::shipped_scene;

    fn write(text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("environments.ron");
        std::fs::write(&path, text).unwrap();
        (dir, path)
    }

    #[test]
    fn the_shipped_grid_round_trips_through_its_text() {
        let easy = shipped_scene("easy");
        let grid = load_environments(None, &[&easy]).unwrap();
        let written = ron::ser::to_string_pretty(&grid, Default::default()).unwrap();
        let (_dir, path) = write(&written);
        assert_eq!(load_environments(Some(&path), &[&easy]).unwrap(), grid);
    }

    #[test]
    fn every_problem_is_named_with_its_place_in_the_file() {
        let (_dir, path) = write(concat!(
            "EnvironmentGrid(dimensions: [\n",
            "  (name: \"stop\", levels: [\n",
            "    (name: \"none\", changes: [(from_step: 0, change: DogsBlind(dogs: 1))]),\n",
            "    (name: \"stop-40\", changes: [(from_step: 200, change: DogsStop(dogs: 40))]),\n",
            "  ]),\n",
            "  (name: \"stop\", levels: []),\n",
            "])\n",
        ));
        let easy = shipped_scene("easy");
        let text = load_environments(Some(&path), &[&easy])
            .unwrap_err()
            .to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{text}");
        assert!(
            lines[0].contains(":3:20: field `dimensions[0].levels[0].changes`: level 0 must be the unperturbed scene"),
            "{text}"
        );
        assert!(
            lines[1]
                .contains(":4:67: field `dimensions[0].levels[1].changes[0].change.dogs`: 40 dogs"),
            "{text}"
        );
        assert!(
            lines[2].contains(":6:4: field `dimensions[1].name`: `stop` names two dimensions"),
            "{text}"
        );
        assert!(
            lines[3].contains("field `dimensions[1].levels`: lists no level"),
            "{text}"
        );
    }

    #[test]
    fn a_grid_is_checked_against_every_scene_it_will_change() {
        let (_dir, path) = write(concat!(
            "EnvironmentGrid(dimensions: [(name: \"stop\", levels: [\n",
            "  (name: \"none\", changes: []),\n",
            "  (name: \"stop-15\", changes: [(from_step: 200, change: DogsStop(dogs: 15))]),\n",
            "])])\n",
        ));
        let (easy, difficult) = (shipped_scene("easy"), shipped_scene("difficult"));
        assert!(
            load_environments(Some(&path), &[&easy]).is_ok(),
            "easy has 20 dogs"
        );
        let text = load_environments(Some(&path), &[&easy, &difficult])
            .unwrap_err()
            .to_string();
        assert!(text.contains("in scene `difficult`: 15 dogs"), "{text}");
    }

    #[test]
    fn unknown_changes_and_fields_are_refused_where_they_are() {
        let (_dir, path) = write(
            "EnvironmentGrid(dimensions: [(name: \"x\", levels: [(name: \"none\", changes: [])], colour: 3)])\n",
        );
        let text = load_environments(Some(&path), &[]).unwrap_err().to_string();
        assert!(
            text.contains("environments.ron:1:") && text.contains("colour"),
            "{text}"
        );
    }
}

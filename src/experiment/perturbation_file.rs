//! Perturbation files (`scenes/perturbations.ron`, docs/MODEL.md §14): read, checked
//! against the scenes they will change, and refused with every problem named.

use super::ron_file::{FileError, Problem, read_ron_or_built_in};
use crate::sim::Scene;
use crate::sim::perturbation::{Perturbation, naming_problems};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file's contents.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "PerturbationSet")]
pub struct PerturbationSet {
    pub perturbations: Vec<Perturbation>,
}

/// The shipped set, built into the binary for use from any directory.
pub const SHIPPED: &str = include_str!("../../scenes/perturbations.ron");

/// The perturbations of `path`, or the shipped set when `path` is None, each checked
/// against every scene in `scenes` (the scenes of the runs it will be applied to).
pub fn load_perturbations(
    path: Option<&Path>,
    scenes: &[&Scene],
) -> Result<Vec<Perturbation>, FileError> {
    let (set, text, shown): (PerturbationSet, _, _) =
        read_ron_or_built_in(path, SHIPPED, "(built-in) scenes/perturbations.ron")?;
    let problems = problems(&set, &text, scenes);
    FileError::unless(&shown, problems, set.perturbations)
}

/// The perturbation named `name` in the set of `path` (or the shipped set), checked
/// against `scene`; refused naming the ones there are.
pub fn find_perturbation(
    path: Option<&Path>,
    name: &str,
    scene: &Scene,
) -> anyhow::Result<Perturbation> {
    let set = load_perturbations(path, &[scene])?;
    match set.iter().find(|p| p.name == name) {
        Some(p) => Ok(p.clone()),
        None => {
            let names: Vec<&str> = set.iter().map(|p| p.name.as_str()).collect();
            anyhow::bail!(
                "no perturbation named `{name}`; there are: {}",
                names.join(", ")
            )
        }
    }
}

fn problems(set: &PerturbationSet, text: &str, scenes: &[&Scene]) -> Vec<Problem> {
    let mut list = Vec::new();
    let mut add = |field: String, message: String| {
        let problem = Problem::located(text, field, message);
        if !list.contains(&problem) {
            list.push(problem);
        }
    };
    if set.perturbations.is_empty() {
        add("perturbations".into(), "lists no perturbation".into());
    }
    let names: Vec<&str> = set.perturbations.iter().map(|p| p.name.as_str()).collect();
    for (k, p) in set.perturbations.iter().enumerate() {
        for message in naming_problems(
            &names,
            k,
            "names a column value and a figure",
            "perturbations",
        ) {
            add(format!("perturbations[{k}].name"), message);
        }
        for scene in scenes {
            for problem in p.problems(scene) {
                let message = if scenes.len() > 1 {
                    format!("in scene `{}`: {}", scene.name, problem.message)
                } else {
                    problem.message
                };
                add(format!("perturbations[{k}].{}", problem.field), message);
            }
        }
    }
    list
}

#[cfg(test)]
mod tests {
    use super::super::ron_file::parse_ron;
    use super::*;

    fn scene(name: &str) -> Scene {
        let text = super::super::scene_file::SHIPPED
            .iter()
            .find(|(n, _)| *n == name)
            .unwrap()
            .1;
        parse_ron(text).unwrap()
    }

    #[test]
    fn the_shipped_set_applies_to_every_shipped_scene() {
        let scenes = [scene("easy"), scene("medium"), scene("difficult")];
        let set = load_perturbations(None, &scenes.iter().collect::<Vec<_>>()).unwrap();
        assert!(
            set.len() >= 13,
            "the unperturbed scene and at least 12 others"
        );
        assert_eq!(set[0].changes, vec![], "the first is the unperturbed scene");
    }

    #[test]
    fn every_problem_is_named_with_its_place_in_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.ron");
        std::fs::write(
            &path,
            "PerturbationSet(perturbations: [\n  (name: \"a\", changes: []),\n  (name: \"a\", changes: [\n    (from_step: 0, change: DogsStop(dogs: 40)),\n    (from_step: 0, change: PenRadius(scale: 9.0)),\n  ]),\n])\n",
        )
        .unwrap();
        let easy = scene("easy");
        let e = load_perturbations(Some(&path), &[&easy]).unwrap_err();
        let text = e.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3, "{text}");
        assert!(
            lines[0].ends_with(":3:4: field `perturbations[1].name`: `a` names two perturbations"),
            "{text}"
        );
        assert!(
            lines[1].contains(":4:37: field `perturbations[1].changes[0].change.dogs`: 40 dogs"),
            "{text}"
        );
        assert!(lines[2].contains(":5:20: field `perturbations[1].changes[1].change`: with this change the scene's `pen` is impossible"), "{text}");
    }

    #[test]
    fn unknown_changes_and_fields_are_refused_where_they_are() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.ron");
        std::fs::write(
            &path,
            "PerturbationSet(perturbations: [\n  (name: \"a\", changes: [(from_step: 0, change: DogsExplode(dogs: 1))]),\n])\n",
        )
        .unwrap();
        let e = load_perturbations(Some(&path), &[&scene("easy")]).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("p.ron:2:") && text.contains("DogsExplode"),
            "{text}"
        );
    }
}

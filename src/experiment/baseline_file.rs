//! The baselines file (`scenes/baselines.ron`, docs/MODEL.md §16): the parameters of the
//! hand-designed shepherds, read and checked, every problem named with its place.

use super::ron_file::{FileError, Problem, read_ron_or_built_in};
use crate::sim::baseline::{Baseline, Herder, Strombom};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file's contents: one parameter set for each baseline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Baselines")]
pub struct BaselineSet {
    pub herder: Herder,
    pub strombom: Strombom,
}

impl BaselineSet {
    /// Every baseline, in the order of `Baseline::NAMES`.
    pub fn all(&self) -> Vec<Baseline> {
        vec![
            Baseline::Herder(self.herder.clone()),
            Baseline::Strombom(self.strombom.clone()),
        ]
    }
}

/// The shipped parameters, built into the binary for use from any directory.
pub const SHIPPED: &str = include_str!("../../scenes/baselines.ron");

/// Every baseline of `path`, or of the shipped file when `path` is None.
pub fn load_baselines(path: Option<&Path>) -> Result<Vec<Baseline>, FileError> {
    let (set, text, shown): (BaselineSet, _, _) =
        read_ron_or_built_in(path, SHIPPED, "(built-in) scenes/baselines.ron")?;
    let baselines = set.all();
    let problems: Vec<Problem> = baselines
        .iter()
        .flat_map(|b| {
            b.problems()
                .into_iter()
                .map(|p| Problem::located(&text, format!("{}.{}", b.name(), p.field), p.message))
        })
        .collect();
    FileError::unless(&shown, problems, baselines)
}

/// The baseline called `name`, from `path` or the shipped file.
pub fn load_baseline(path: Option<&Path>, name: &str) -> anyhow::Result<Baseline> {
    load_baselines(path)?
        .into_iter()
        .find(|b| b.name() == name)
        .ok_or_else(|| {
            anyhow::anyhow!(
                "no baseline called `{name}`: the baselines are {}",
                Baseline::NAMES.join(", ")
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_file_holds_every_baseline_by_name() {
        let all = load_baselines(None).unwrap();
        let names: Vec<&str> = all.iter().map(Baseline::name).collect();
        assert_eq!(names, Baseline::NAMES);
    }

    #[test]
    fn bad_parameters_are_named_with_their_place_in_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("b.ron");
        let text = SHIPPED
            .replace("speed: 1.0", "speed: 3.0")
            .replace("agent_distance: 5.0", "agent_distance: -1.0");
        std::fs::write(&path, text).unwrap();
        let e = load_baselines(Some(&path)).unwrap_err().to_string();
        let lines: Vec<&str> = e.lines().collect();
        assert_eq!(lines.len(), 2, "{e}");
        assert!(
            lines[0].contains("b.ron:10:") && lines[0].contains("`herder.speed`: 3"),
            "{e}"
        );
        assert!(
            lines[1].contains("b.ron:") && lines[1].contains("`strombom.agent_distance`: -1"),
            "{e}"
        );
        let unknown = dir.path().join("u.ron");
        std::fs::write(&unknown, SHIPPED.replace("gain:", "gian:")).unwrap();
        let e = load_baselines(Some(&unknown)).unwrap_err().to_string();
        assert!(e.contains("u.ron:") && e.contains("gian"), "{e}");
        let e = load_baseline(None, "sheepish").unwrap_err().to_string();
        assert!(
            e.contains("`sheepish`") && e.contains("herder, strombom"),
            "{e}"
        );
    }
}

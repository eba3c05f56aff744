//! Study files (RON): experiments each run a number of times, with one seed and one set
//! of settings, and the study's closing phases. Scene paths are relative to the file
//! that names them.

use super::champion_rule::ChampionRule;
use super::experiment_file::{
    Experiment, TrainingFile, check_name, load_training, resolve, settings_problems,
    training_choice_problems,
};
use super::recovery_search::SearchKind;
use super::ron_file::{FileError, Problem, read_ron};
use super::scene_file::load_scene;
use crate::evo::{Algorithm, Objective, Resampling, Settings};
use crate::sim::Scene;
use crate::sim::environment::Training;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::path::PathBuf;

/// The study: experiments, each run `runs` times (run k with seed `seed + k`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Study")]
pub struct StudyFile {
    pub runs: u32,
    pub seed: u64,
    pub settings: Settings,
    pub experiments: Vec<StudyEntry>,
    /// When given, `sheepdog batch` ends with `sheepdog robustness` over the study.
    #[serde(default)]
    pub robustness: Option<RobustnessPhase>,
    /// Fresh trials on which `sheepdog batch` re-evaluates each finished run's final
    /// elites for its corrected metrics (docs/MODEL.md §18); 0 skips them [default: 30].
    #[serde(default = "default_corrected_trials")]
    pub corrected_trials: u32,
}

/// Re-evaluation trials per final elite for the corrected metrics, unless a study says.
pub const DEFAULT_CORRECTED_TRIALS: u32 = 30;

fn default_corrected_trials() -> u32 {
    DEFAULT_CORRECTED_TRIALS
}

/// The robustness measurement a study asks for as its last phase (docs/MODEL.md §15).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustnessPhase {
    /// Perturbation file, relative to the study file [default: the shipped set].
    #[serde(default)]
    pub perturbations: Option<PathBuf>,
    pub trials: u32,
    pub budget: u32,
    pub seed: u64,
    /// How each run's champion is chosen (docs/MODEL.md §15) [default: auto, the grid
    /// rule for runs trained in a grid and the recorded fitness for the rest].
    #[serde(default, skip_serializing_if = "ChampionRule::is_auto")]
    pub champion: ChampionRule,
    /// Under `champion: Grid`, the environment file (relative to the study file) that
    /// the champions of runs evolved in one scene are chosen on [default: none].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub champion_grid: Option<PathBuf>,
    /// The search behind each row's `recovered` (docs/MODEL.md §15) [default: ite].
    #[serde(default, skip_serializing_if = "SearchKind::is_default")]
    pub search: SearchKind,
    /// Whether each row also holds the oracle: the best candidate on selection trials of
    /// its own, scored on the test trials (docs/MODEL.md §15) [default: false].
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub oracle: bool,
    /// The oracle's selection trials per candidate and perturbation [default: 30].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oracle_trials: Option<u32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyEntry {
    pub name: String,
    pub algorithm: Algorithm,
    pub scene: PathBuf,
    /// MAP-Elites only: re-sampling of elites (docs/MODEL.md §9) [default: never, as the
    /// thesis].
    #[serde(default, skip_serializing_if = "Resampling::is_never")]
    pub resampling: Resampling,
    /// How its trials are set (docs/MODEL.md §19) [default: fixed, in its scene].
    #[serde(default, skip_serializing_if = "TrainingFile::is_fixed")]
    pub training: TrainingFile,
    /// As `ExperimentFile::training_trials`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training_trials: Option<u32>,
    /// As `ExperimentFile::objective`.
    #[serde(default, skip_serializing_if = "Objective::is_mean")]
    pub objective: Objective,
}

/// A study with its scenes read in.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    pub runs: u32,
    pub seed: u64,
    pub settings: Settings,
    pub experiments: Vec<StudyExperiment>,
    /// Its perturbation file's path resolved against the study file's directory.
    pub robustness: Option<RobustnessPhase>,
    pub corrected_trials: u32,
}

#[derive(Clone, Debug, PartialEq)]
pub struct StudyExperiment {
    pub name: String,
    pub algorithm: Algorithm,
    pub resampling: Resampling,
    pub training: Training,
    pub training_trials: Option<u32>,
    pub objective: Objective,
    pub scene: Scene,
    pub scene_path: PathBuf,
}

pub fn load_study(path: &Path) -> Result<Study, FileError> {
    let (file, text): (StudyFile, String) = read_ron(path)?;
    let mut problems = settings_problems(&file.settings, "settings.", &text);
    if file.runs == 0 {
        problems.push(Problem::located(&text, "runs", "must be at least 1"));
    }
    if let Some(r) = &file.robustness
        && r.trials == 0
    {
        problems.push(Problem::located(
            &text,
            "robustness.trials",
            "must be at least 1",
        ));
    }
    if let Some(r) = &file.robustness
        && r.oracle_trials == Some(0)
    {
        problems.push(Problem::located(
            &text,
            "robustness.oracle_trials",
            "must be at least 1",
        ));
    }
    for (k, e) in file.experiments.iter().enumerate() {
        problems.extend(check_name(&e.name, "name", &text).map(|mut p| {
            p.field = Some(format!("experiments[{k}].name"));
            p
        }));
        if let Some(message) = e.algorithm.resampling_problem(e.resampling) {
            problems.push(Problem {
                line: 0,
                column: 0,
                field: Some(format!("experiments[{k}].resampling")),
                message,
            });
        }
        if let Some(message) = e.algorithm.settings_problem(&file.settings) {
            problems.push(Problem {
                line: 0,
                column: 0,
                field: Some(format!("experiments[{k}].algorithm")),
                message,
            });
        }
        for (field, message) in
            training_choice_problems(&e.training, e.training_trials, &e.objective)
        {
            problems.push(Problem {
                line: 0,
                column: 0,
                field: Some(format!("experiments[{k}].{field}")),
                message,
            });
        }
        if file.experiments[..k].iter().any(|o| o.name == e.name) {
            problems.push(Problem {
                line: 0,
                column: 0,
                field: Some(format!("experiments[{k}].name")),
                message: format!("`{}` names two experiments", e.name),
            });
        }
    }
    if !problems.is_empty() {
        return Err(FileError {
            path: path.to_path_buf(),
            problems,
        });
    }
    let mut experiments = Vec::new();
    for (k, e) in file.experiments.into_iter().enumerate() {
        let scene_path = resolve(path, &e.scene);
        let scene = load_scene(&scene_path)?;
        let field = format!("experiments[{k}].training");
        let training = load_training(path, &field, e.algorithm, &e.training, &scene)?;
        experiments.push(StudyExperiment {
            name: e.name,
            algorithm: e.algorithm,
            resampling: e.resampling,
            training,
            training_trials: e.training_trials,
            objective: e.objective,
            scene,
            scene_path,
        });
    }
    let robustness = file.robustness.map(|r| RobustnessPhase {
        perturbations: r.perturbations.map(|p| resolve(path, &p)),
        champion_grid: r.champion_grid.map(|p| resolve(path, &p)),
        ..r
    });
    Ok(Study {
        runs: file.runs,
        seed: file.seed,
        settings: file.settings,
        experiments,
        robustness,
        corrected_trials: file.corrected_trials,
    })
}

impl Study {
    /// The experiment of run `k` of the study's experiment `e`.
    pub fn run_experiment(&self, e: &StudyExperiment, k: u32) -> Experiment {
        Experiment {
            name: e.name.clone(),
            algorithm: e.algorithm,
            resampling: e.resampling,
            search: None,
            training: e.training.clone(),
            objective: e.objective,
            seed: self.seed + k as u64,
            settings: self.settings.with_training_trials(e.training_trials),
            scene: e.scene.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_oracle_of_no_trials_is_refused_with_its_field() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("study.ron");
        let settings = std::fs::read_to_string("scenes/evolution.ron").unwrap();
        std::fs::write(
            &path,
            format!(
                "Study(runs: 1, seed: 1, settings: {settings}, experiments: [], robustness: Some((perturbations: None, trials: 10, budget: 4, seed: 1, oracle: true, oracle_trials: Some(0))))"
            ),
        )
        .unwrap();
        let e = load_study(&path).unwrap_err();
        let text = e.to_string();
        assert!(
            e.problems
                .iter()
                .any(|p| p.field.as_deref() == Some("robustness.oracle_trials")),
            "{text}"
        );
    }
}

//! Experiment files (RON): what to evolve, on which scene, with which settings, and the
//! checks a study file's entries share with them. Scene paths are relative to the file
//! that names them.

use super::environment_file::load_environments;
use super::ron_file::{FileError, Problem, read_ron};
use super::scene_file::load_scene;
use crate::evo::{Algorithm, Objective, Resampling, SearchName, Settings, Variant};
use crate::sim::Scene;
use crate::sim::environment::Training;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One experiment as written in a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Experiment")]
pub struct ExperimentFile {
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
    /// Under training in a grid, trials per evaluation in place of `settings.trials`, the
    /// generations (and any budget of evaluations) scaled to spend the same trials
    /// (docs/MODEL.md §19) [default: `settings.trials`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training_trials: Option<u32>,
    /// What an evaluation's fitness is made of its trials' scores [default: their mean].
    #[serde(default, skip_serializing_if = "Objective::is_mean")]
    pub objective: Objective,
    pub seed: u64,
    pub settings: Settings,
}

/// How an experiment's trials are set, as a file names it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum TrainingFile {
    /// Every trial in the experiment's scene, as the thesis.
    #[default]
    Fixed,
    /// Randomised training with common environments: trial t of every evaluation of a
    /// generation in the same environment drawn from the grid of this environment file
    /// (relative to the file that names it).
    Randomised(PathBuf),
    /// Randomised training drawn per trial: every trial in an environment its own seed
    /// draws from this file's grid (what `Randomised` was before common environments).
    RandomisedPerTrial(PathBuf),
    /// QED: every evaluation in one environment drawn from this file's grid, and the
    /// archive indexed by it (searches that keep an archive: MHOM, MHET, CMA-ME).
    Qed(PathBuf),
}

impl TrainingFile {
    pub fn is_fixed(&self) -> bool {
        *self == TrainingFile::Fixed
    }
}

/// An experiment with its scene read in: everything a run is a pure function of (with the
/// reference archive, for allocations). Stored in each run directory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    pub name: String,
    pub algorithm: Algorithm,
    /// MAP-Elites only: re-sampling of elites (docs/MODEL.md §9) [default: never, as the
    /// thesis].
    #[serde(default, skip_serializing_if = "Resampling::is_never")]
    pub resampling: Resampling,
    /// The search that chose the genomes when it is not the algorithm's own: a search run
    /// elsewhere, recorded as a run of `algorithm` (docs/MODEL.md §17) [default: none].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchName>,
    /// How its trials are set: in its scene, or in environments drawn from a grid
    /// (docs/MODEL.md §19) [default: fixed].
    #[serde(default, skip_serializing_if = "Training::is_fixed")]
    pub training: Training,
    /// What an evaluation's fitness is made of its trials' scores (docs/MODEL.md §19)
    /// [default: their mean].
    #[serde(default, skip_serializing_if = "Objective::is_mean")]
    pub objective: Objective,
    pub seed: u64,
    pub settings: Settings,
    pub scene: Scene,
}

impl Experiment {
    /// What the report compares it as: its algorithm with its re-sampling ("MHOM-AS"), or
    /// the search run elsewhere it records ("CMA-ME").
    pub fn variant(&self) -> Variant {
        Variant {
            algorithm: self.algorithm,
            resampling: self.resampling,
            search: self.search,
            training: self.training.kind(),
        }
    }

    /// A named experiment (`Experiment::named`) with its name marked by its training:
    /// "mhom-easy" becomes "mhom-rt-easy" (randomised) or "mhom-qed-easy".
    pub fn named_by_training(self) -> Self {
        let scene = format!("-{}", self.scene.name);
        let stem = self.name.strip_suffix(&scene).unwrap_or(&self.name);
        Experiment {
            name: format!(
                "{stem}{}{scene}",
                self.training.kind().suffix().to_lowercase()
            ),
            ..self
        }
    }

    /// An experiment named as the command line and the workbench name theirs: the
    /// algorithm, its re-sampling suffix and the scene ("mhom-easy", "mhom-as-easy").
    pub fn named(
        algorithm: Algorithm,
        resampling: Resampling,
        seed: u64,
        settings: Settings,
        scene: Scene,
    ) -> Self {
        Experiment {
            name: format!(
                "{}{}-{}",
                algorithm.name(),
                resampling.suffix().to_lowercase(),
                scene.name
            ),
            algorithm,
            resampling,
            search: None,
            training: Training::Fixed,
            objective: Objective::Mean,
            seed,
            settings,
            scene,
        }
    }
}

/// What is wrong with an experiment's choice of trials per evaluation under training and
/// of objective, as (field, message).
pub(super) fn training_choice_problems(
    training: &TrainingFile,
    training_trials: Option<u32>,
    objective: &Objective,
) -> Vec<(String, String)> {
    let mut found = Vec::new();
    let one_scene = "in one scene, set settings.trials";
    if let Some(message) = training_trials_problem(training.is_fixed(), training_trials, one_scene)
    {
        found.push(("training_trials".to_string(), message));
    }
    if let Some(message) = objective.problem() {
        found.push(("objective".to_string(), message));
    }
    found
}

/// Why `trials` cannot be the trials per evaluation under training of an experiment
/// (`fixed`: one evolved in one scene, told `one_scene` of what to do instead), if it cannot.
pub(super) fn training_trials_problem(
    fixed: bool,
    trials: Option<u32>,
    one_scene: &str,
) -> Option<String> {
    match trials {
        Some(_) if fixed => Some(format!(
            "sets the trials of training in a grid: {one_scene}"
        )),
        Some(0) => Some("must be at least 1".to_string()),
        _ => None,
    }
}

/// The evolution settings of docs/MODEL.md §9, shipped as `scenes/evolution.ron`.
pub fn default_settings() -> Settings {
    const TEXT: &str = include_str!("../../scenes/evolution.ron");
    super::ron_file::parse_ron(TEXT).expect("scenes/evolution.ron is valid")
}

pub(super) fn settings_problems(settings: &Settings, prefix: &str, text: &str) -> Vec<Problem> {
    settings
        .problems()
        .into_iter()
        .map(|(field, message)| Problem::located(text, format!("{prefix}{field}"), message))
        .collect()
}

/// Why `name` cannot name a run's directory, if it cannot.
pub fn name_problem(name: &str) -> Option<String> {
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    (!ok).then(|| format!("`{name}` names a directory: use letters, digits, - and _"))
}

pub(super) fn check_name(name: &str, field: &str, text: &str) -> Option<Problem> {
    name_problem(name).map(|message| Problem::located(text, field, message))
}

pub(super) fn resolve(base: &Path, scene: &Path) -> PathBuf {
    if scene.is_absolute() {
        scene.to_path_buf()
    } else {
        base.parent().unwrap_or(Path::new(".")).join(scene)
    }
}

/// The training a file names for `algorithm`, its environment file read and checked
/// against `scene`; `field` is where the file names it (`training`, `experiments[2].training`).
pub(super) fn load_training(
    base: &Path,
    field: &str,
    algorithm: Algorithm,
    training: &TrainingFile,
    scene: &Scene,
) -> Result<Training, FileError> {
    let grid = |p: &Path| load_environments(Some(&resolve(base, p)), &[scene]);
    let training = match training {
        TrainingFile::Fixed => Training::Fixed,
        TrainingFile::Randomised(p) => Training::RandomisedCommon(grid(p)?),
        TrainingFile::RandomisedPerTrial(p) => Training::RandomisedPerTrial(grid(p)?),
        TrainingFile::Qed(p) => Training::Qed(grid(p)?),
    };
    match algorithm.training_problem(&training) {
        None => Ok(training),
        Some(message) => Err(FileError {
            path: base.to_path_buf(),
            problems: vec![Problem {
                line: 0,
                column: 0,
                field: Some(field.into()),
                message,
            }],
        }),
    }
}

pub fn load_experiment(path: &Path) -> Result<Experiment, FileError> {
    let (file, text): (ExperimentFile, String) = read_ron(path)?;
    let mut problems = settings_problems(&file.settings, "settings.", &text);
    problems.extend(check_name(&file.name, "name", &text));
    if let Some(message) = file.algorithm.resampling_problem(file.resampling) {
        problems.push(Problem::located(&text, "resampling", message));
    }
    if let Some(message) = file.algorithm.settings_problem(&file.settings) {
        problems.push(Problem::located(&text, "settings.population", message));
    }
    problems.extend(
        training_choice_problems(&file.training, file.training_trials, &file.objective)
            .into_iter()
            .map(|(field, message)| Problem::located(&text, field, message)),
    );
    if !problems.is_empty() {
        return Err(FileError {
            path: path.to_path_buf(),
            problems,
        });
    }
    let scene = load_scene(&resolve(path, &file.scene))?;
    let training = load_training(path, "training", file.algorithm, &file.training, &scene)?;
    Ok(Experiment {
        name: file.name,
        algorithm: file.algorithm,
        resampling: file.resampling,
        search: None,
        training,
        objective: file.objective,
        seed: file.seed,
        settings: file.settings.with_training_trials(file.training_trials),
        scene,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::scene_file::shipped_scene;

    #[test]
    fn an_experiment_is_named_by_its_algorithm_re_sampling_and_scene() {
        let name = |algorithm, resampling, scene: &str| {
            Experiment::named(
                algorithm,
                resampling,
                1,
                default_settings(),
                shipped_scene(scene),
            )
            .name
        };
        assert_eq!(
            name(Algorithm::MHOM, Resampling::Never, "easy"),
            "mhom-easy"
        );
        assert_eq!(
            name(Algorithm::MHET, Resampling::Archive, "difficult"),
            "mhet-as-difficult"
        );
        assert_eq!(
            name(Algorithm::MHOM, Resampling::Adaptive, "medium"),
            "mhom-ad-medium"
        );
        assert_eq!(
            name(Algorithm::ASHET, Resampling::Never, "easy"),
            "ashet-easy"
        );
    }
}

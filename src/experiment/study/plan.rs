//! The study as a batch runs it, kept in `OUT/plan/`: the study file with the command
//! line's overrides applied, and copies of its scenes, training environments and
//! perturbations beside it. The jobs
//! of a cluster study all read it, so none depends on the files the study was submitted
//! from; `sheepdog status` knows from it which runs are missing.

use crate::experiment::atomic::{write_if_changed, write_ron_if_changed};
use crate::experiment::experiment_file::TrainingFile;
use crate::experiment::ron_file::FileError;
use crate::experiment::study_file::{RobustnessPhase, Study, StudyEntry, StudyFile, load_study};
use crate::sim::environment::{EnvironmentGrid, Training};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// The plan's directory under a study's output directory.
pub const PLAN_DIR: &str = "plan";
const STUDY: &str = "study.ron";
/// The copy of the study's perturbation file in the plan.
pub const PLAN_PERTURBATIONS: &str = "perturbations.ron";
/// The copy of the environment file the robustness phase chooses one-scene champions on.
pub const PLAN_CHAMPION_GRID: &str = "champion-grid.ron";
/// The copies of the study's training grids are `environments.ron`, `environments-2.ron`…
const PLAN_ENVIRONMENTS_STEM: &str = "environments";

/// Where the plan's study file of the study in `out` is.
pub fn plan_path(out: &Path) -> PathBuf {
    out.join(PLAN_DIR).join(STUDY)
}

/// Writes the plan of `study` into `out/plan/`. A file that already holds what would be
/// written is left alone, so the many jobs of a cluster study, each writing the plan it
/// read, change no file.
pub fn write_plan(study: &Study, out: &Path) -> Result<PathBuf> {
    let dir = out.join(PLAN_DIR);
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    // Scenes keep their file names; two different scenes of the same name are told apart
    // by a suffix.
    let mut scenes: Vec<(String, &crate::sim::Scene)> = Vec::new();
    // Training grids likewise, `environments.ron`, `environments-2.ron`…
    let mut grids: Vec<(String, &EnvironmentGrid)> = Vec::new();
    let mut experiments = Vec::new();
    for e in &study.experiments {
        let name = match scenes.iter().find(|(_, s)| **s == e.scene) {
            Some((name, _)) => name.clone(),
            None => {
                let stem = e
                    .scene_path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "scene".to_string());
                let taken = |n: &str| {
                    n == STUDY
                        || n == PLAN_PERTURBATIONS
                        || n == PLAN_CHAMPION_GRID
                        || n.starts_with(PLAN_ENVIRONMENTS_STEM)
                        || scenes.iter().any(|(t, _)| t == n)
                };
                let mut name = format!("{stem}.ron");
                let mut k = 2;
                while taken(&name) {
                    name = format!("{stem}-{k}.ron");
                    k += 1;
                }
                write_ron_if_changed(&dir.join(&name), &e.scene)?;
                scenes.push((name.clone(), &e.scene));
                name
            }
        };
        let training = match e.training.grid() {
            None => TrainingFile::Fixed,
            Some(grid) => {
                let name = match grids.iter().find(|(_, g)| *g == grid) {
                    Some((name, _)) => name.clone(),
                    None => {
                        let name = match grids.len() {
                            0 => format!("{PLAN_ENVIRONMENTS_STEM}.ron"),
                            k => format!("{PLAN_ENVIRONMENTS_STEM}-{}.ron", k + 1),
                        };
                        write_ron_if_changed(&dir.join(&name), grid)?;
                        grids.push((name.clone(), grid));
                        name
                    }
                };
                let path = PathBuf::from(name);
                match e.training {
                    Training::Qed(_) => TrainingFile::Qed(path),
                    Training::RandomisedPerTrial(_) => TrainingFile::RandomisedPerTrial(path),
                    _ => TrainingFile::Randomised(path),
                }
            }
        };
        experiments.push(StudyEntry {
            name: e.name.clone(),
            algorithm: e.algorithm,
            scene: PathBuf::from(name),
            resampling: e.resampling,
            training,
            training_trials: e.training_trials,
            objective: e.objective,
        });
    }
    let robustness = match &study.robustness {
        None => None,
        Some(phase) => {
            let perturbations = match &phase.perturbations {
                None => None,
                Some(path) => {
                    let bytes = std::fs::read(path)
                        .with_context(|| format!("cannot read {}", path.display()))?;
                    let copy = dir.join(PLAN_PERTURBATIONS);
                    write_if_changed(&copy, &bytes)?;
                    Some(PathBuf::from(PLAN_PERTURBATIONS))
                }
            };
            let champion_grid = match &phase.champion_grid {
                None => None,
                Some(path) => {
                    let bytes = std::fs::read(path)
                        .with_context(|| format!("cannot read {}", path.display()))?;
                    write_if_changed(&dir.join(PLAN_CHAMPION_GRID), &bytes)?;
                    Some(PathBuf::from(PLAN_CHAMPION_GRID))
                }
            };
            Some(RobustnessPhase {
                perturbations,
                champion_grid,
                ..phase.clone()
            })
        }
    };
    let file = StudyFile {
        runs: study.runs,
        seed: study.seed,
        settings: study.settings.clone(),
        experiments,
        robustness,
        corrected_trials: study.corrected_trials,
    };
    let path = dir.join(STUDY);
    write_ron_if_changed(&path, &file)?;
    Ok(path)
}

/// The plan of the study in `out`, if a batch or a cluster submission wrote one.
pub fn load_plan(out: &Path) -> Result<Option<Study>, FileError> {
    let path = plan_path(out);
    if !path.exists() {
        return Ok(None);
    }
    load_study(&path).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::load_study;

    #[test]
    fn the_plan_reads_back_as_the_study_and_writing_it_again_changes_nothing() {
        let study = load_study(Path::new("scenes/study-quick.ron")).unwrap();
        let out = tempfile::tempdir().unwrap();
        let path = write_plan(&study, out.path()).unwrap();
        let back = load_plan(out.path()).unwrap().unwrap();
        assert_eq!(back.runs, study.runs);
        assert_eq!(back.settings, study.settings);
        assert_eq!(back.robustness.as_ref().map(|r| r.trials), Some(10));
        for (a, b) in back.experiments.iter().zip(&study.experiments) {
            assert_eq!(
                (&a.name, a.algorithm, &a.scene),
                (&b.name, b.algorithm, &b.scene)
            );
        }
        // Three scenes, the perturbations and the study.
        assert_eq!(
            std::fs::read_dir(path.parent().unwrap()).unwrap().count(),
            5
        );
        let modified = |p: &Path| std::fs::metadata(p).unwrap().modified().unwrap();
        let before = modified(&path);
        std::thread::sleep(std::time::Duration::from_millis(20));
        // Written again from its own copy, as every job of a cluster study does.
        write_plan(&back, out.path()).unwrap();
        assert_eq!(modified(&path), before);
        assert_eq!(load_plan(out.path()).unwrap().unwrap(), back);
    }

    #[test]
    fn the_plan_keeps_each_experiments_training_grid() {
        let study = load_study(Path::new("scenes/study-robust-quick.ron")).unwrap();
        let out = tempfile::tempdir().unwrap();
        let path = write_plan(&study, out.path()).unwrap();
        let back = load_plan(out.path()).unwrap().unwrap();
        assert_eq!(back.experiments.len(), study.experiments.len());
        for (a, b) in back.experiments.iter().zip(&study.experiments) {
            assert_eq!((&a.name, &a.training), (&b.name, &b.training));
        }
        let dir = path.parent().unwrap();
        assert!(dir.join("environments.ron").exists());
        assert!(
            !dir.join("environments-2.ron").exists(),
            "one grid, one copy"
        );
    }

    #[test]
    fn the_plan_copies_the_grid_one_scene_champions_are_chosen_on() {
        use crate::experiment::champion_rule::ChampionRule;
        let tmp = tempfile::tempdir().unwrap();
        let scenes = std::fs::canonicalize("scenes").unwrap();
        let text = std::fs::read_to_string("scenes/study-robust-quick.ron")
            .unwrap()
            .replace("\"easy.ron\"", &format!("{:?}", scenes.join("easy.ron")))
            .replace(
                "\"difficult.ron\"",
                &format!("{:?}", scenes.join("difficult.ron")),
            )
            .replace(
                "\"environments.ron\"",
                &format!("{:?}", scenes.join("environments.ron")),
            )
            .replace(
                "\"perturbations.ron\"",
                &format!("{:?}", scenes.join("perturbations.ron")),
            )
            .replace(
                "oracle: true, oracle_trials: Some(10)))",
                "oracle: true, oracle_trials: Some(10), champion: Grid, champion_grid: Some(\"grid.ron\")))",
            );
        std::fs::copy("scenes/environments.ron", tmp.path().join("grid.ron")).unwrap();
        let file = tmp.path().join("study.ron");
        std::fs::write(&file, text).unwrap();
        let study = load_study(&file).unwrap();
        let phase = study.robustness.clone().unwrap();
        assert_eq!(phase.champion, ChampionRule::Grid);
        assert_eq!(phase.champion_grid, Some(tmp.path().join("grid.ron")));
        let out = tmp.path().join("out");
        write_plan(&study, &out).unwrap();
        let back = load_plan(&out).unwrap().unwrap();
        let planned = back.robustness.unwrap();
        assert_eq!(planned.champion, ChampionRule::Grid);
        assert!(planned.oracle, "the plan keeps the oracle");
        assert_eq!(planned.oracle_trials, Some(10));
        let copy = planned.champion_grid.unwrap();
        assert_eq!(copy, out.join(PLAN_DIR).join(PLAN_CHAMPION_GRID));
        assert_eq!(
            std::fs::read(copy).unwrap(),
            std::fs::read("scenes/environments.ron").unwrap()
        );
    }
}

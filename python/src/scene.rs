//! `sheepdog.Scene`: a scene as the command line names it (easy, medium, difficult or a
//! file), optionally under one perturbation (docs/MODEL.md §14), and the trials it runs.

use crate::errors::{bad, refused};
use pyo3::prelude::*;
use sheepdog::experiment::perturbation_file::load_perturbations;
use sheepdog::experiment::scene_file::load_named_scene;
use sheepdog::sim::perturbation::{Perturbation, PerturbedScene};
use sheepdog::sim::{Simulator, Team, TrialOutcome};
use std::path::{Path, PathBuf};

/// The scenes built into the tool, by name.
const SHIPPED: [&str; 3] = ["easy", "medium", "difficult"];

#[pyclass(module = "sheepdog", frozen)]
#[derive(Clone)]
pub struct Scene {
    pub scene: sheepdog::sim::Scene,
    pub perturbation: Option<Perturbation>,
}

/// Where a scene's trials run: as it is, or under its perturbation.
pub enum Trials {
    Plain(Box<Simulator>),
    Perturbed(PerturbedScene),
}

impl Trials {
    pub fn run(&self, team: Team, seed: u64) -> TrialOutcome {
        match self {
            Trials::Plain(sim) => sim.run_trial(team, seed),
            Trials::Perturbed(p) => p.run_trial(team, seed),
        }
    }
}

impl Scene {
    pub fn trials(&self) -> Trials {
        match &self.perturbation {
            None => Trials::Plain(Box::new(Simulator::new(&self.scene))),
            Some(p) => Trials::Perturbed(PerturbedScene::new(&self.scene, p)),
        }
    }

    /// The scene as it is, for a run: runs evolve on an unperturbed scene.
    pub fn unperturbed(&self, argument: &str) -> PyResult<&sheepdog::sim::Scene> {
        match &self.perturbation {
            None => Ok(&self.scene),
            Some(p) => Err(bad(
                argument,
                format!(
                    "runs evolve on a scene as it is, and this one is under the perturbation `{}`: give Scene.load(\"{}\")",
                    p.name, self.scene.name
                ),
            )),
        }
    }
}

#[pymethods]
impl Scene {
    /// A shipped scene by name (easy, medium, difficult) or a scene file (RON).
    #[staticmethod]
    fn load(scene: PathBuf) -> PyResult<Scene> {
        let choice = scene.to_string_lossy();
        if !scene.exists() && !SHIPPED.contains(&choice.as_ref()) {
            return Err(bad(
                "scene",
                format!(
                    "`{choice}` is neither a shipped scene ({}) nor a file",
                    SHIPPED.join(", ")
                ),
            ));
        }
        let scene = load_named_scene(&choice).map_err(|e| refused("scene", e))?;
        Ok(Scene {
            scene,
            perturbation: None,
        })
    }

    /// This scene under a perturbation: a name from the shipped scenes/perturbations.ron,
    /// or a perturbation file (with `name` when it holds more than one).
    #[pyo3(signature = (perturbation, name=None))]
    fn with_perturbation(&self, perturbation: PathBuf, name: Option<&str>) -> PyResult<Scene> {
        let scenes = [&self.scene];
        let is_file = perturbation.is_file();
        let set = load_perturbations(is_file.then_some(perturbation.as_path()), &scenes)
            .map_err(|e| refused("perturbation", e))?;
        let wanted = match (is_file, name) {
            (_, Some(n)) => Some(n.to_string()),
            (false, None) => Some(perturbation.to_string_lossy().into_owned()),
            (true, None) => None,
        };
        let names = || {
            set.iter()
                .map(|p| p.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let chosen = match (&wanted, set.as_slice()) {
            (None, [one]) => one.clone(),
            (None, _) => {
                return Err(bad(
                    "name",
                    format!(
                        "{} holds {} perturbations: name one of {}",
                        shown(&perturbation),
                        set.len(),
                        names()
                    ),
                ));
            }
            (Some(w), _) => match set.iter().find(|p| &p.name == w) {
                Some(p) => p.clone(),
                None => {
                    let argument = if name.is_some() {
                        "name"
                    } else {
                        "perturbation"
                    };
                    return Err(bad(
                        argument,
                        format!("no perturbation named `{w}`; there are: {}", names()),
                    ));
                }
            },
        };
        Ok(Scene {
            scene: self.scene.clone(),
            perturbation: Some(chosen),
        })
    }

    #[getter]
    fn name(&self) -> String {
        self.scene.name.clone()
    }

    #[getter]
    fn dogs(&self) -> u32 {
        self.scene.dogs.count
    }

    /// Sheep at the start (a perturbation may add more later).
    #[getter]
    fn sheep(&self) -> u32 {
        self.scene.sheep.count
    }

    #[getter]
    fn steps(&self) -> u32 {
        self.scene.steps_per_trial
    }

    /// The perturbation's name, or None.
    #[getter]
    fn perturbation(&self) -> Option<String> {
        self.perturbation.as_ref().map(|p| p.name.clone())
    }

    fn __repr__(&self) -> String {
        match &self.perturbation {
            None => format!("Scene({:?})", self.scene.name),
            Some(p) => format!(
                "Scene({:?}).with_perturbation({:?})",
                self.scene.name, p.name
            ),
        }
    }
}

fn shown(path: &Path) -> String {
    path.display().to_string()
}

//! Scene files: the shipped ones load with docs/MODEL.md's values, and every kind of bad file
//! is refused with a message naming the file, the line and the field.

mod common;

use common::setup::{shipped_path, shipped_scene};
use sheepdog::experiment::load_scene;
use std::path::{Path, PathBuf};

#[test]
fn shipped_scenes_hold_the_model_table() {
    // (dogs, sheep, dog max speed, sheep speed) of docs/MODEL.md §2.
    for (name, dogs, sheep, dog_speed, sheep_speed) in [
        ("easy", 20, 10, 2.0, 1.0),
        ("medium", 15, 15, 1.5, 1.5),
        ("difficult", 10, 20, 1.0, 2.0),
    ] {
        let s = load_scene(&shipped_path(name)).unwrap();
        assert_eq!(s.name, name);
        assert_eq!((s.dogs.count, s.sheep.count), (dogs, sheep));
        assert_eq!((s.dogs.max_speed, s.sheep.speed), (dog_speed, sheep_speed));
        assert_eq!((s.dogs.max_turn_deg, s.sheep.max_turn_deg), (30.0, 30.0));
        assert_eq!((s.arena.width, s.arena.height), (600.0, 600.0));
        assert_eq!((s.pen.x, s.pen.y, s.pen.radius), (300.0, 300.0, 100.0));
        assert_eq!((s.steps_per_trial, s.trials, s.body_radius), (800, 3, 2.5));
        assert_eq!((s.dogs.radar.range, s.dogs.radar.fov_deg), (100.0, 180.0));
        assert_eq!((s.sheep.radar.range, s.sheep.radar.fov_deg), (50.0, 360.0));
        assert_eq!(s.sheep.pen_avoidance.strength, 0.25);
        assert_eq!(
            (s.sheep.flocking.coherence, s.sheep.flocking.alignment),
            (0.1, 0.05)
        );
    }
}

/// Writes the easy scene with `from` replaced by `to` and returns the error message.
fn error_for(from: &str, to: &str) -> (String, PathBuf, tempfile::TempDir) {
    let text = std::fs::read_to_string(shipped_path("easy")).unwrap();
    assert!(text.contains(from), "test set-up: `{from}` not in easy.ron");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.ron");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let err = load_scene(&path).expect_err("a bad scene is refused");
    (err.to_string(), path, dir)
}

fn assert_names(message: &str, path: &Path, line: usize, field: &str) {
    let place = format!("{}:{line}:", path.display());
    assert!(message.contains(&place), "`{message}` should name {place}");
    assert!(
        message.contains(&format!("`{field}`")),
        "`{message}` should name field {field}"
    );
}

#[test]
fn an_unknown_field_is_named() {
    let (m, p, _d) = error_for("    trials: 3,\n", "    trials: 3,\n    trails: 3,\n");
    assert_names(&m, &p, 10, "trails");
}

#[test]
fn a_missing_field_is_named_with_its_path() {
    let (m, p, _d) = error_for("    steps_per_trial: 800,\n", "");
    assert!(
        m.contains("`steps_per_trial`") && m.contains("missing"),
        "{m}"
    );
    assert!(m.starts_with(&format!("{}:", p.display())), "{m}");
    let (m, _, _d) = error_for("ray_spacing_deg: 15.0),\n        //", "),\n        //");
    assert!(m.contains("`dogs.radar.ray_spacing_deg`"), "{m}");
}

#[test]
fn a_value_of_the_wrong_type_is_named() {
    let (m, p, _d) = error_for("max_speed: 2.0", "max_speed: \"fast\"");
    assert_names(&m, &p, 13, "dogs.max_speed");
}

#[test]
fn impossible_values_are_named() {
    let (m, p, _d) = error_for("speed: 1.0,", "speed: -1.0,");
    assert_names(&m, &p, 21, "sheep.speed");
    let (m, p, _d) = error_for("count: 20,", "count: 0,");
    assert_names(&m, &p, 12, "dogs.count");
    let (m, p, _d) = error_for("radius: 100.0)", "radius: 400.0)");
    assert_names(&m, &p, 6, "pen");
    let (m, p, _d) = error_for("fov_deg: 360.0", "fov_deg: 400.0");
    assert_names(&m, &p, 23, "sheep.radar.fov_deg");
}

#[test]
fn every_impossible_value_is_listed_not_just_the_first() {
    let text = std::fs::read_to_string(shipped_path("easy")).unwrap();
    let text = text.replacen("count: 20,", "count: 0,", 1).replacen(
        "max_speed: 2.0",
        "max_speed: -2.0",
        1,
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("two.ron");
    std::fs::write(&path, text).unwrap();
    let err = load_scene(&path).unwrap_err();
    let fields: Vec<_> = err
        .problems
        .iter()
        .filter_map(|p| p.field.clone())
        .collect();
    assert_eq!(fields, vec!["dogs.count", "dogs.max_speed"]);
}

#[test]
fn a_syntax_error_and_a_missing_file_are_reported() {
    let (m, p, _d) = error_for("width: 600.0,", "width: 600.0");
    assert!(m.starts_with(&format!("{}:5:", p.display())), "{m}");
    let err = load_scene(Path::new("/no/such/scene.ron"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("/no/such/scene.ron") && err.contains("cannot read"),
        "{err}"
    );
}

/// The quick study is the study, smaller: the same experiments, seed and operators, fewer
/// and shorter runs, a cheaper robustness phase.
#[test]
fn the_quick_study_is_the_study_shrunk() {
    use sheepdog::experiment::load_study;
    let full = load_study(&shipped_path("study")).unwrap();
    let quick = load_study(&shipped_path("study-quick")).unwrap();
    assert_eq!(quick.experiments, full.experiments);
    assert_eq!(quick.seed, full.seed);
    assert_eq!((quick.runs, full.runs), (3, 20));
    let mut settings = quick.settings.clone();
    assert_eq!((settings.population, settings.generations), (20, 20));
    settings.population = full.settings.population;
    settings.generations = full.settings.generations;
    assert_eq!(settings, full.settings, "the same operators and trials");
    let (q, f) = (quick.robustness.unwrap(), full.robustness.unwrap());
    assert_eq!((q.trials, q.budget), (10, 4));
    assert_eq!((q.perturbations, q.seed), (f.perturbations, f.seed));
}

/// The quick robust study is the robust study, smaller, and both train their randomised
/// and QED experiments in the shipped environments.
#[test]
fn the_quick_robust_study_is_the_robust_study_shrunk() {
    use sheepdog::experiment::environment_file::load_environments;
    use sheepdog::experiment::load_study;
    use sheepdog::sim::environment::Training;
    let full = load_study(&shipped_path("study-robust")).unwrap();
    let quick = load_study(&shipped_path("study-robust-quick")).unwrap();
    assert_eq!(quick.experiments, full.experiments);
    assert_eq!((quick.runs, full.runs), (5, 20));
    let mut settings = quick.settings.clone();
    settings.population = full.settings.population;
    settings.generations = full.settings.generations;
    assert_eq!(settings, full.settings, "the same operators and trials");
    let easy = shipped_scene("easy");
    let grid = load_environments(None, &[&easy]).unwrap();
    let per_trial: Vec<&str> = full
        .experiments
        .iter()
        .filter(|e| e.training == Training::RandomisedPerTrial(grid.clone()))
        .map(|e| e.name.as_str())
        .collect();
    assert_eq!(per_trial, ["shom-rtp-easy", "mhom-rtp-easy"]);
    let shipped = Training::RandomisedCommon(grid);
    let randomised: Vec<&str> = full
        .experiments
        .iter()
        .filter(|e| e.training == shipped)
        .map(|e| e.name.as_str())
        .collect();
    assert_eq!(
        randomised,
        [
            "shom-rt-easy",
            "mhom-rt-easy",
            "shom-rt-difficult",
            "mhom-rt-difficult"
        ]
    );
    let Training::RandomisedCommon(grid) = shipped else {
        unreachable!()
    };
    let qed = Training::Qed(grid);
    let by_environment: Vec<&str> = full
        .experiments
        .iter()
        .filter(|e| e.training == qed)
        .map(|e| e.name.as_str())
        .collect();
    assert_eq!(by_environment, ["mhom-qed-easy", "mhom-qed-difficult"]);
    assert!(full.robustness.is_some() && quick.robustness.is_some());
}

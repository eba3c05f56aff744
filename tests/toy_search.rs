//! A search written here, outside the crate, and registered at run time, runs through every
//! command and the workbench's headless app with nothing else changed: `evolve` (stopped
//! and resumed to the same bits), `replay --headless` (to its record), `export`,
//! `corrected`, `report`, and the workbench's controls and evolution thread.

mod common;

use sheepdog::evo::search::{Asked, Held, Keeps, Kept, Parts, Search, registry};
use sheepdog::evo::{Algorithm, Genome, GenomeKind, Individual};
use sheepdog::sim::rng::Rng;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Once;

/// A hill climber: every offspring is the archive's fittest elite with every weight moved
/// by 0.1·normal(), clamped.
struct HillClimb;

static HILL_CLIMB: HillClimb = HillClimb;

impl Search for HillClimb {
    fn name(&self) -> &'static str {
        "hill-climb"
    }
    fn identifier(&self) -> &'static str {
        "HillClimb"
    }
    fn label(&self) -> &'static str {
        "HILL"
    }
    fn about(&self) -> &'static str {
        "a test's hill climber from the fittest elite"
    }
    fn genome(&self) -> GenomeKind {
        GenomeKind::Homogeneous
    }
    fn keeps(&self) -> Keeps {
        Keeps::Archive
    }
    fn ask(&self, held: Held<'_>, parts: &Parts<'_>, rng: &mut Rng) -> Asked {
        let best = held
            .archive
            .best()
            .expect("generation 1 filled the archive");
        let Genome::Weights(w) = &best.genome else {
            unreachable!("weights")
        };
        let genomes = (0..parts.settings.population)
            .map(|_| {
                Genome::Weights(
                    w.iter()
                        .map(|x| (x + 0.1 * rng.normal()).clamp(-1.0, 1.0))
                        .collect(),
                )
            })
            .collect();
        Asked::genomes(genomes)
    }
    fn tell(&self, kept: Kept<'_>, _parts: &Parts<'_>, offspring: &[Individual]) {
        for ind in offspring {
            kept.archive.insert(ind);
        }
    }
}

fn registered() -> Algorithm {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| registry::register(&HILL_CLIMB).unwrap());
    "hill-climb".parse().unwrap()
}

fn sheepdog(args: &[&str]) -> ExitCode {
    sheepdog::commands::main_with(std::iter::once("sheepdog").chain(args.iter().copied()))
}

fn ok(args: &[&str]) {
    assert_eq!(
        sheepdog(args),
        ExitCode::SUCCESS,
        "sheepdog {}",
        args.join(" ")
    );
}

fn text(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_search_registered_outside_the_crate_runs_through_every_command() {
    let algorithm = registered();
    assert_eq!(algorithm.to_string(), "HILL");
    assert!(Algorithm::all().contains(&algorithm));
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    // Four generations of 6 from `seed`, into `dir`, with `extra` flags.
    let evolve = |algorithm: &str, dir: &Path, seed: &str, extra: &[&str]| {
        let mut args = vec![
            "evolve",
            "--scene",
            "easy",
            "--algorithm",
            algorithm,
            "--population",
            "6",
            "--generations",
            "4",
            "--seed",
            seed,
            "--out",
            text(dir),
        ];
        args.extend_from_slice(extra);
        ok(&args)
    };
    for (k, seed) in ["1", "2"].iter().enumerate() {
        evolve(
            "hill-climb",
            &runs.join(format!("hill-climb-easy/run-{k}")),
            seed,
            &[],
        );
        evolve("mhom", &runs.join(format!("mhom-easy/run-{k}")), seed, &[]);
    }
    let run0 = runs.join("hill-climb-easy/run-0");
    let experiment = std::fs::read_to_string(run0.join("experiment.ron")).unwrap();
    assert!(experiment.contains("algorithm: HillClimb"), "{experiment}");

    // Stopped after two generations, then resumed: the same bits as four at once.
    let resumed = tmp.path().join("resumed");
    evolve("hill-climb", &resumed, "1", &["--stop-after", "2"]);
    ok(&["evolve", "--resume", "--out", text(&resumed)]);
    let file = |dir: &Path, name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    assert_eq!(file(&resumed, "archive.ron"), file(&run0, "archive.ron"));
    assert_eq!(
        file(&resumed, "population.ron"),
        file(&run0, "population.ron")
    );

    let best = run0.join("archive.ron");
    ok(&["replay", "--archive", text(&best), "--best", "--headless"]);
    let source = sheepdog::experiment::replay::ReplaySource::open(&best, None).unwrap();
    let elite = source
        .pick(sheepdog::experiment::replay::Pick::Best)
        .unwrap();
    let replayed = source.replay(elite, &elite.seeds);
    assert_eq!(
        source.as_recorded(&replayed),
        (elite.fitness, elite.descriptors),
        "the best elite replays to its record"
    );
    ok(&[
        "export",
        text(&best),
        "--csv",
        "--out",
        text(&tmp.path().join("best.csv")),
    ]);
    ok(&["corrected", text(&runs), "--trials", "2"]);
    let report = tmp.path().join("report");
    ok(&["report", text(&runs), "--out", text(&report)]);
    let md = std::fs::read_to_string(report.join("REPORT.md")).unwrap();
    assert!(md.contains("HILL"), "{md}");
    // A study of a search beside MHOM set out to run none of the thesis' other
    // experiments: its comparison with the thesis lists MHOM's rows, and no empty ones.
    let thesis = md
        .split("### This implementation against the thesis")
        .nth(1)
        .and_then(|t| t.split("\n#").next())
        .expect("the comparison with the thesis");
    assert!(
        thesis.contains("| easy | MHOM |") && !thesis.contains("| — | 0 | — |"),
        "{thesis}"
    );
}

#[cfg(feature = "gui")]
#[test]
fn the_workbench_runs_a_registered_search_headless() {
    use bevy::prelude::*;
    use sheepdog::app::evolution::{EvolutionView, poll_evolution, start_run};
    use sheepdog::app::panels::controls::Controls;
    let algorithm = registered();
    let e = common::setup::experiment(algorithm, "easy", 6, 3, 1);
    let mut controls = Controls::new(&e);
    controls.algorithm = algorithm;
    let from_controls = controls.experiment().unwrap();
    assert_eq!(from_controls.algorithm, algorithm);
    let tmp = tempfile::tempdir().unwrap();
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .init_resource::<EvolutionView>()
        .insert_resource(start_run(from_controls, None, tmp.path().join("run")))
        .add_systems(Update, poll_evolution);
    let started = std::time::Instant::now();
    loop {
        app.update();
        let view = app.world().resource::<EvolutionView>();
        if view.status.ends_with("(finished)") {
            assert_eq!(view.history.len(), 3);
            assert!(view.status.starts_with("HILL on easy"), "{}", view.status);
            assert!(view.best().is_some());
            break;
        }
        assert!(view.error.is_none(), "{:?}", view.error);
        assert!(started.elapsed().as_secs() < 300, "the run finishes");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

//! Run files name the simulation version that wrote them: `archive.ron` and
//! `population.ron` record it beside the checkpoint; files written before they did still
//! read; a run of another version is replayed and measured with a warning naming both
//! versions instead of being reported as damaged; and a final archive whose version is not
//! its checkpoint's is damage.

mod common;

use common::setup::{experiment, run_experiment};
use common::spawn::{assert_ok, assert_refused, json, output, printed, run_ok, sheepdog};
use sheepdog::evo::Algorithm;
use sheepdog::experiment::run::archive::ARCHIVE;
use sheepdog::experiment::run::checkpoint::CHECKPOINT;
use sheepdog::experiment::run::population::POPULATION;
use sheepdog::experiment::{RunDir, RunOptions, RunStatus};
use sheepdog::sim::SIMULATION_VERSION;
use std::path::Path;

/// A small MAP-Elites run on the easy scene in `dir`.
fn evolve(dir: &Path) {
    let e = experiment(Algorithm::MHOM, "easy", 6, 2, 11);
    run_experiment(dir, &e, None, RunOptions::default());
}

fn recorded(version: u32) -> String {
    format!("simulation_version: {version}")
}

/// Replaces the version `file` of the run in `dir` records.
fn record_version(dir: &Path, file: &str, version: u32) {
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(&recorded(SIMULATION_VERSION)), "{file}");
    std::fs::write(
        &path,
        text.replacen(&recorded(SIMULATION_VERSION), &recorded(version), 1),
    )
    .unwrap();
}

fn replay(dir: &Path) -> common::spawn::Ran {
    output(
        sheepdog()
            .args(["replay", "--headless", "--best", "--archive"])
            .arg(dir.join(ARCHIVE)),
    )
}

#[test]
fn a_runs_final_files_record_its_simulation_version() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run-0");
    evolve(&run);
    for file in [ARCHIVE, POPULATION] {
        let text = std::fs::read_to_string(run.join(file)).unwrap();
        let compact: String = text.chars().filter(|c| !c.is_whitespace()).collect();
        assert!(
            compact.starts_with(&format!("(simulation_version:{SIMULATION_VERSION},")),
            "{file}: {}",
            &text[..80.min(text.len())]
        );
    }
    // Told apart by what they hold, each exports as what it is.
    for (file, first_column) in [(ARCHIVE, "cell_d"), (POPULATION, "individual")] {
        let o = run_ok(sheepdog().args(["export", "--csv"]).arg(run.join(file)));
        assert!(
            String::from_utf8_lossy(&o.stdout).starts_with(first_column),
            "{file}: {}",
            printed(&o)
        );
    }
    let replayed = json(&output(
        sheepdog()
            .args(["replay", "--headless", "--json", "--best", "--archive"])
            .arg(run.join(ARCHIVE)),
    ));
    assert_eq!(replayed["matches_record"], true);
    assert_eq!(replayed["recorded_simulation_version"], SIMULATION_VERSION);
}

#[test]
fn files_written_before_they_recorded_a_version_still_read() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run-0");
    evolve(&run);
    let dir = RunDir::new(&run);
    // As a build before this one wrote them: the bare archive, the bare list.
    let archive = dir.archive().unwrap();
    let population = dir.population().unwrap();
    std::fs::write(run.join(ARCHIVE), ron::to_string(&archive).unwrap()).unwrap();
    std::fs::write(run.join(POPULATION), ron::to_string(&population).unwrap()).unwrap();
    assert!(
        !std::fs::read_to_string(run.join(POPULATION))
            .unwrap()
            .contains("simulation_version")
    );
    assert_eq!(dir.status().unwrap(), RunStatus::Finished);
    assert_eq!(dir.population().unwrap(), population);
    // The checkpoint says which version wrote the run, and the export reads the list.
    assert_eq!(dir.simulation_version().unwrap(), SIMULATION_VERSION);
    let o = replay(&run);
    assert_ok(&o);
    assert!(
        printed(&o).contains("matches the archive's record"),
        "{}",
        printed(&o)
    );
    run_ok(
        sheepdog()
            .args(["export", "--csv"])
            .arg(run.join(POPULATION))
            .arg("--out")
            .arg(tmp.path().join("population.csv")),
    );
}

#[test]
fn a_run_of_another_version_is_replayed_and_measured_with_a_warning_not_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run-0");
    evolve(&run);
    let other = SIMULATION_VERSION + 1;
    for file in [ARCHIVE, POPULATION, CHECKPOINT] {
        record_version(&run, file, other);
    }
    assert_eq!(RunDir::new(&run).status().unwrap(), RunStatus::Finished);
    let names_both = |said: &str| {
        said.contains(&format!("simulation version {other}"))
            && said.contains(&format!("simulates version {SIMULATION_VERSION}"))
    };
    let o = replay(&run);
    assert_ok(&o);
    assert!(names_both(&printed(&o)), "{}", printed(&o));
    let o = output(sheepdog().args(["corrected", "--trials", "2"]).arg(&run));
    assert_ok(&o);
    assert!(names_both(&printed(&o)), "{}", printed(&o));
    // Its record is not what this build replays: said, not refused as damage.
    let path = run.join(ARCHIVE);
    let text = std::fs::read_to_string(&path).unwrap();
    let at = text.find("fitness: ").unwrap() + "fitness: ".len();
    let end = at + text[at..].find(',').unwrap();
    // The first elite's record raised to a perfect score makes it the best.
    std::fs::write(&path, format!("{}1.0{}", &text[..at], &text[end..])).unwrap();
    let o = replay(&run);
    assert_ok(&o);
    assert!(
        printed(&o).contains("differs from the archive's record"),
        "{}",
        printed(&o)
    );
}

#[test]
fn a_final_archive_of_another_version_than_its_checkpoint_is_damage() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run-0");
    evolve(&run);
    record_version(&run, ARCHIVE, SIMULATION_VERSION + 1);
    let e = RunDir::new(&run).status().unwrap_err().to_string();
    assert!(
        e.contains("archive.ron") && e.contains("checkpoint.ron was written by version"),
        "{e}"
    );
    let said = assert_refused(&replay(&run));
    assert!(said.contains("archive.ron"), "{said}");
}

#[test]
fn a_measurement_of_another_version_is_refused_naming_both_until_forced() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run-0");
    evolve(&run);
    let measure = |extra: &[&str]| {
        output(
            sheepdog()
                .args(["robustness", "--quiet", "--trials", "2", "--budget", "1"])
                .args(extra)
                .arg(&run),
        )
    };
    assert_ok(&measure(&[]));
    record_version(&run, "robustness.ron", SIMULATION_VERSION + 1);
    let said = assert_refused(&measure(&[]));
    assert!(
        said.contains(&format!(
            "simulation version ({} there, {SIMULATION_VERSION} here)",
            SIMULATION_VERSION + 1
        )) && said.contains("--force"),
        "{said}"
    );
    assert_ok(&measure(&["--force"]));
    let text = std::fs::read_to_string(run.join("robustness.ron")).unwrap();
    assert!(text.contains(&recorded(SIMULATION_VERSION)), "{text}");
}

//! Runs of the six algorithms: reproducible on any number of threads, resumable to the same
//! result, refusing to lose finished work, and actually evolving.

mod common;

use common::evolve::evolve;
use common::files::{copy_dir, in_crate, metrics_without_time, read, snapshot, temporary_files};
use common::setup::{experiment, in_pool, resuming, run_experiment, shipped_path, stopping_after};
use common::spawn::{assert_refused, run, run_ok, sheepdog};
use common::started::killed_after_first_checkpoint;
use sheepdog::evo::{Algorithm, Genome, Individual, evaluate, genome::team};
use sheepdog::experiment::run::archive::ARCHIVE;
use sheepdog::experiment::run::merge::merge_runs;
use sheepdog::experiment::run::metrics::{METRICS, read_metrics};
use sheepdog::experiment::run::reference::reference_controllers;
use sheepdog::experiment::{RunDir, RunOptions, RunOutcome, RunStatus, load_experiment};
use sheepdog::sim::{SIMULATION_VERSION, Simulator};

#[test]
fn the_same_run_on_one_and_two_threads_gives_the_same_files() {
    let tmp = tempfile::tempdir().unwrap();
    for algorithm in [Algorithm::MHOM, Algorithm::SHET] {
        let e = experiment(algorithm, "easy", 8, 3, 5);
        let (a, b) = (
            tmp.path().join(format!("{algorithm}-1")),
            tmp.path().join(format!("{algorithm}-2")),
        );
        in_pool(1, || run_experiment(&a, &e, None, RunOptions::default()));
        in_pool(2, || run_experiment(&b, &e, None, RunOptions::default()));
        assert_eq!(metrics_without_time(&a), metrics_without_time(&b));
        assert_eq!(read(&a, ARCHIVE), read(&b, ARCHIVE));
        assert_eq!(
            metrics_without_time(&a).len(),
            4,
            "a header and three generations"
        );
    }
}

#[test]
fn a_stopped_and_resumed_run_ends_as_an_uninterrupted_one() {
    let tmp = tempfile::tempdir().unwrap();
    let e = experiment(Algorithm::SHOM, "easy", 10, 5, 2);
    let whole = tmp.path().join("whole");
    assert_eq!(
        run_experiment(&whole, &e, None, RunOptions::default()),
        RunOutcome::Finished
    );
    let split = tmp.path().join("split");
    assert_eq!(
        run_experiment(&split, &e, None, stopping_after(2)),
        RunOutcome::Stopped { generation: 2 }
    );
    assert_eq!(
        RunDir::new(&split).status().unwrap(),
        RunStatus::InProgress {
            generation: 2,
            generations: 5
        }
    );
    assert!(!split.join(ARCHIVE).exists());
    assert_eq!(
        run_experiment(&split, &e, None, resuming()),
        RunOutcome::Finished
    );
    assert_eq!(metrics_without_time(&whole), metrics_without_time(&split));
    assert_eq!(read(&whole, ARCHIVE), read(&split, ARCHIVE));
    assert_eq!(
        read(&whole, "population.ron"),
        read(&split, "population.ron")
    );
}

#[test]
fn a_run_of_another_simulation_version_is_not_resumed() {
    // A stopped run whose checkpoint says another build's simulation wrote it (as an
    // edit of the file stands in for a run started before a change of results).
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("old");
    let e = experiment(Algorithm::MHOM, "easy", 6, 4, 1);
    run_experiment(&dir, &e, None, stopping_after(1));
    let checkpoint = dir.join("checkpoint.ron");
    let text = read(&dir, "checkpoint.ron");
    let current = format!("simulation_version: {SIMULATION_VERSION},");
    assert!(text.contains(&current), "checkpoints record the version");
    let before = text.replace(&current, "");
    std::fs::write(&checkpoint, &before).unwrap();
    let err = assert_refused(&evolve().out(&dir).resume().run());
    assert!(
        err.contains("simulation version 1") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        read(&dir, "checkpoint.ron"),
        before,
        "the run is left as it was"
    );
    assert!(!dir.join(ARCHIVE).exists());
}

#[test]
fn a_killed_run_resumes_to_the_same_result() {
    let tmp = tempfile::tempdir().unwrap();
    let (killed, whole) = (tmp.path().join("killed"), tmp.path().join("whole"));
    let run = evolve()
        .scene("scenes/easy.ron")
        .algorithm("mhom")
        .population(10)
        .generations(6)
        .seed(3);
    killed_after_first_checkpoint(&mut run.clone().out(&killed).command(), &killed);
    evolve().out(&killed).resume().run_ok();
    run.out(&whole).run_ok();
    assert_eq!(metrics_without_time(&killed), metrics_without_time(&whole));
    assert_eq!(read(&killed, ARCHIVE), read(&whole, ARCHIVE));
    let leftovers = temporary_files(&killed);
    assert!(
        leftovers.is_empty() || leftovers.len() == 1,
        "at most the temporary file the kill interrupted"
    );
}

#[test]
fn a_finished_run_is_not_overwritten_without_force() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let base = evolve()
        .scene("scenes/easy.ron")
        .algorithm("shom")
        .population(4)
        .generations(2)
        .out(&dir);
    base.run_ok();
    let before = read(&dir, ARCHIVE);
    let again = base.run();
    assert_eq!(again.status.code(), Some(2));
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(
        err.contains("already holds a finished run") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(read(&dir, ARCHIVE), before, "nothing was touched");
    // Resuming a finished run has nothing to do; a different experiment is refused.
    base.clone().resume().run_ok();
    let err = assert_refused(&base.clone().seed(9).resume().run());
    assert!(err.contains("seed"), "{err}");
    base.clone().seed(9).force().run_ok();
    assert_ne!(read(&dir, ARCHIVE), before);
}

#[test]
fn map_elites_improves_on_its_first_generation() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("mhom");
    let mut rows = Vec::new();
    let e = experiment(Algorithm::MHOM, "easy", 20, 10, 1);
    RunDir::new(&dir)
        .run(Some(&e), None, &RunOptions::default(), |row, _| {
            rows.push(row.metrics.clone())
        })
        .unwrap();
    let (first, last) = (&rows[0], &rows[9]);
    assert!(
        last.max_fitness > first.max_fitness,
        "{} → {}",
        first.max_fitness,
        last.max_fitness
    );
    assert!(last.archive_size > first.archive_size);
    assert!(last.qd_score > first.qd_score);
    assert_eq!(last.evaluations, 200);
    for w in rows.windows(2) {
        assert!(
            w[1].max_fitness >= w[0].max_fitness,
            "an archive never loses its best"
        );
        assert!(w[1].archive_size >= w[0].archive_size);
    }
    let archive = RunDir::new(&dir).archive().unwrap();
    assert_eq!(archive.size(), last.archive_size);
    assert!((archive.qd_score() - last.qd_score).abs() < 1e-9);
}

#[test]
fn an_allocation_run_evaluates_swarms_of_the_reference_archives_controllers() {
    let tmp = tempfile::tempdir().unwrap();
    let source = tmp.path().join("mhom");
    run_experiment(
        &source,
        &experiment(Algorithm::MHOM, "easy", 10, 2, 4),
        None,
        RunOptions::default(),
    );
    let reference = merge_runs(std::slice::from_ref(&source)).unwrap();
    let controllers = reference_controllers(&reference).unwrap();
    let alloc = tmp.path().join("amhet");
    let e = experiment(Algorithm::AMHET, "easy", 6, 2, 4);
    run_experiment(&alloc, &e, Some(&reference), RunOptions::default());
    let population: Vec<Individual> = RunDir::new(&alloc).population().unwrap();
    let sim = Simulator::new(&e.scene);
    for ind in &population {
        let Genome::Allocation(indices) = &ind.genome else {
            panic!("allocation genomes")
        };
        assert_eq!(indices.len(), 20);
        assert!(indices.iter().all(|&k| (k as usize) < controllers.len()));
        let swarm: Vec<_> = indices.iter().map(|&k| controllers[k as usize]).collect();
        let again = evaluate(&sim, team(&swarm), &ind.seeds);
        assert_eq!(again.fitness, ind.fitness);
        assert_eq!(again.descriptors, ind.descriptors);
    }
    let metrics = read_metrics(&alloc.join(METRICS)).unwrap();
    let unique = metrics[1].unique_behaviours.unwrap();
    assert!((1.0..=20.0).contains(&unique));
    assert_eq!(
        RunDir::new(&alloc).reference().unwrap(),
        reference,
        "the run keeps its reference"
    );
    // An allocation run without a reference is refused.
    let err = RunDir::new(&tmp.path().join("none"))
        .run(Some(&e), None, &RunOptions::default(), |_, _| {})
        .unwrap_err();
    assert!(err.to_string().contains("reference archive"), "{err}");
}

#[test]
fn a_batch_runs_the_study_in_order_and_skips_finished_runs_when_restarted() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = shipped_path("easy");
    let study = tmp.path().join("study.ron");
    let experiments = ["Shom", "Ashet", "Mhom"]
        .map(|a| {
            format!(
                "(name: \"{}-easy\", algorithm: {a}, scene: \"{}\")",
                a.to_lowercase(),
                scene.display()
            )
        })
        .join(",\n");
    let settings = std::fs::read_to_string(in_crate("scenes/evolution.ron")).unwrap();
    std::fs::write(
        &study,
        format!("Study(runs: 2, seed: 7, settings: {settings}, experiments: [{experiments}])"),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let (s, o) = (study.to_str().unwrap(), out.to_str().unwrap());
    let batch = [
        "batch",
        "--study",
        s,
        "--out",
        o,
        "--generations",
        "2",
        "--population",
        "4",
    ];

    let only_alloc = run(&[&batch[..], &["--only", "ashet-easy", "--quiet"]].concat());
    let err = assert_refused(&only_alloc);
    assert!(err.contains("shom-easy"), "{err}");

    let first = run_ok(sheepdog().args(batch));
    let log = String::from_utf8_lossy(&first.stderr);
    let order: Vec<&str> = log
        .lines()
        .filter(|l| l.starts_with('['))
        .map(|l| l.split(' ').nth(1).unwrap())
        .collect();
    assert_eq!(
        order,
        [
            "shom-easy",
            "shom-easy",
            "mhom-easy",
            "mhom-easy",
            "ashet-easy",
            "ashet-easy"
        ]
    );
    for name in ["shom-easy", "mhom-easy", "ashet-easy"] {
        for k in 0..2 {
            let run = RunDir::new(&out.join(name).join(format!("run-{k}")));
            assert_eq!(run.status().unwrap(), RunStatus::Finished, "{name} run {k}");
            assert_eq!(run.experiment().unwrap().seed, 7 + k);
        }
    }
    let reference = RunDir::new(&out.join("ashet-easy/run-0"))
        .reference()
        .unwrap();
    let merged = merge_runs(&[out.join("shom-easy/run-0"), out.join("shom-easy/run-1")]).unwrap();
    assert_eq!(reference, merged, "the reference merges all of SHOM's runs");

    let stamp = std::fs::metadata(out.join("mhom-easy/run-1").join(ARCHIVE))
        .unwrap()
        .modified()
        .unwrap();
    let second = run_ok(sheepdog().args(batch));
    let log = String::from_utf8_lossy(&second.stderr);
    assert_eq!(log.matches("finished, skipped").count(), 6, "{log}");
    assert_eq!(
        std::fs::metadata(out.join("mhom-easy/run-1").join(ARCHIVE))
            .unwrap()
            .modified()
            .unwrap(),
        stamp
    );
}

#[test]
fn a_bad_experiment_file_names_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("e.ron");
    let settings = std::fs::read_to_string(in_crate("scenes/evolution.ron")).unwrap();
    let settings = settings.replace("crossover_probability: 0.5", "crossover_probability: 1.5");
    let scene = shipped_path("easy");
    std::fs::write(&path, format!("Experiment(\n  name: \"x\",\n  algorithm: Mhom,\n  scene: \"{}\",\n  seed: 1,\n  settings: {settings})", scene.display())).unwrap();
    let err = load_experiment(&path).unwrap_err().to_string();
    assert!(
        err.contains("settings.crossover_probability") && err.contains("e.ron:"),
        "{err}"
    );
    std::fs::write(&path, "Experiment(name: \"x\", algorithm: Mhomm)").unwrap();
    let err = load_experiment(&path).unwrap_err().to_string();
    assert!(
        err.contains("algorithm") && err.contains("e.ron:1:"),
        "{err}"
    );
}

#[test]
fn a_run_read_while_another_process_runs_it_is_read_but_not_resumed() {
    // Between reading a running run's checkpoint and its metrics.csv, the run may write
    // both again: metrics.csv is then one generation ahead, and agrees on the rest.
    let tmp = tempfile::tempdir().unwrap();
    let (read_at, ran_on) = (tmp.path().join("read"), tmp.path().join("ran"));
    let e = experiment(Algorithm::MHOM, "easy", 6, 5, 2);
    run_experiment(&ran_on, &e, None, stopping_after(2));
    copy_dir(&ran_on, &read_at);
    let resume = RunOptions {
        resume: true,
        ..stopping_after(3)
    };
    run_experiment(&ran_on, &e, None, resume);
    std::fs::copy(ran_on.join(METRICS), read_at.join(METRICS)).unwrap();
    assert_eq!(
        RunDir::new(&read_at).status().unwrap(),
        RunStatus::InProgress {
            generation: 2,
            generations: 5
        },
        "a run read mid-write is read"
    );
    let before = snapshot(&read_at);
    let err = assert_refused(&evolve().out(&read_at).resume().run());
    assert!(err.contains("running elsewhere"), "{err}");
    assert_eq!(snapshot(&read_at), before, "nothing was changed");
}

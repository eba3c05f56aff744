//! Noise-aware MAP-Elites (re-sampling of elites, a budget of evaluations) and the
//! corrected metrics (docs/MODEL.md §9, §17, §18), on real runs of the easy scene.

mod common;

use common::files::{metrics_without_time, read};
use common::setup::{in_pool, resuming, run_experiment, stopping_after};
use sheepdog::analysis::measure::corrected::{self, Outcome, corrected_seeds};
use sheepdog::analysis::runs::MeasuredRun;
use sheepdog::evo::resampling::resample_seed;
use sheepdog::evo::{Algorithm, Archive, Resampling, trial_seed};
use sheepdog::experiment::export::Exported;
use sheepdog::experiment::replay::ReplaySource;
use sheepdog::experiment::run::archive::ARCHIVE;
use sheepdog::experiment::run::checkpoint::CHECKPOINT;
use sheepdog::experiment::run::metrics::{METRICS, read_metrics};
use sheepdog::experiment::{Experiment, RunDir, RunOptions, RunOutcome, RunStatus};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// A run of 8 individuals on the easy scene, seed 3, re-sampling as asked.
fn experiment(algorithm: Algorithm, resampling: Resampling, generations: u32) -> Experiment {
    let e = common::setup::experiment(algorithm, "easy", 8, generations, 3);
    Experiment::named(algorithm, resampling, e.seed, e.settings, e.scene)
}

fn final_archive(dir: &Path) -> Archive {
    RunDir::new(dir).archive().unwrap()
}

#[test]
fn archive_sampling_re_evaluates_every_elite_each_generation_and_counts_it() {
    let tmp = tempfile::tempdir().unwrap();
    let e = experiment(Algorithm::MHOM, Resampling::Archive, 4);
    let dir = tmp.path().join("run");
    assert_eq!(
        run_experiment(&dir, &e, None, RunOptions::default()),
        RunOutcome::Finished
    );
    let rows = read_metrics(&dir.join(METRICS)).unwrap();
    // Generation g ≥ 2 spends the population plus one evaluation per elite the archive
    // held after generation g − 1.
    for k in 1..rows.len() {
        assert_eq!(
            rows[k].evaluations,
            rows[k - 1].evaluations + 8 + rows[k - 1].archive_size as u64,
            "generation {}",
            k + 1
        );
    }
    let archive = final_archive(&dir);
    let trials = e.settings.trials as usize;
    let mut resampled = 0;
    for elite in archive.elites() {
        assert!(elite.seeds.len().is_multiple_of(trials));
        let rounds = elite.seeds.len() / trials - 1;
        // The first evaluation is the individual's own; then one round per generation.
        let born = (1..=4u32)
            .find(|&g| (0..8).any(|i| trial_seed(e.seed, g as u64, i, 0) == elite.seeds[0]))
            .expect("an elite's first seeds are those of an individual of the run");
        assert_eq!(
            rounds,
            (4 - born) as usize,
            "one re-evaluation a generation since {born}"
        );
        for r in 1..=rounds {
            for t in 0..trials {
                assert_eq!(
                    elite.seeds[r * trials + t],
                    resample_seed(e.seed, elite.seeds[0], r as u64, t as u64)
                );
            }
        }
        resampled += (rounds > 0) as usize;
    }
    assert!(resampled > 0, "some elite outlived a generation");
    assert_eq!(RunDir::new(&dir).status().unwrap(), RunStatus::Finished);

    // Replayed on all its seeds, a re-evaluated elite gives back its record exactly.
    let source = ReplaySource::open(&dir.join(ARCHIVE), None).unwrap();
    for elite in archive.elites().iter().filter(|x| x.seeds.len() > trials) {
        let replayed = source.replay(elite, &elite.seeds);
        assert_eq!(
            source.as_recorded(&replayed),
            (elite.fitness, elite.descriptors)
        );
    }

    // Exported, every row has the columns of the most-evaluated elite.
    let csv = Exported::load(&dir.join(ARCHIVE)).unwrap().csv().unwrap();
    let text = String::from_utf8(csv).unwrap();
    let most = archive
        .elites()
        .iter()
        .map(|x| x.seeds.len())
        .max()
        .unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.contains(&format!("seed_{}", most - 1)));
    assert!(!header.contains(&format!("seed_{most}")));
    let fields = header.split(',').count();
    assert!(text.lines().all(|l| l.split(',').count() == fields));
}

#[test]
fn adaptive_sampling_re_evaluates_only_challenged_incumbents() {
    let tmp = tempfile::tempdir().unwrap();
    let e = experiment(Algorithm::MHET, Resampling::Adaptive, 5);
    let dir = tmp.path().join("run");
    assert_eq!(
        run_experiment(&dir, &e, None, RunOptions::default()),
        RunOutcome::Finished
    );
    let rows = read_metrics(&dir.join(METRICS)).unwrap();
    let extra: Vec<u64> = (1..rows.len())
        .map(|k| rows[k].evaluations - rows[k - 1].evaluations - 8)
        .collect();
    for (k, &x) in extra.iter().enumerate() {
        assert!(
            x <= rows[k].archive_size as u64,
            "at most one re-evaluation per elite: {x} after {} elites",
            rows[k].archive_size
        );
    }
    assert!(
        extra.iter().sum::<u64>() < rows[..rows.len() - 1].iter().map(|r| r.archive_size).sum(),
        "fewer than archive-sampling would spend: {extra:?}"
    );
    assert!(
        extra.iter().sum::<u64>() > 0,
        "some incumbent was challenged"
    );
    assert_eq!(RunDir::new(&dir).status().unwrap(), RunStatus::Finished);
}

#[test]
fn a_re_sampling_run_is_thread_count_independent_and_resumes_to_the_same_result() {
    let tmp = tempfile::tempdir().unwrap();
    for resampling in [Resampling::Archive, Resampling::Adaptive] {
        let e = experiment(Algorithm::MHOM, resampling, 5);
        let (one, two, split) = (
            tmp.path().join(format!("{resampling}-1")),
            tmp.path().join(format!("{resampling}-2")),
            tmp.path().join(format!("{resampling}-split")),
        );
        in_pool(1, || run_experiment(&one, &e, None, RunOptions::default()));
        in_pool(2, || run_experiment(&two, &e, None, RunOptions::default()));
        assert_eq!(
            run_experiment(&split, &e, None, stopping_after(3)),
            RunOutcome::Stopped { generation: 3 }
        );
        assert_eq!(
            run_experiment(&split, &e, None, resuming()),
            RunOutcome::Finished
        );
        for other in [&two, &split] {
            assert_eq!(metrics_without_time(&one), metrics_without_time(other));
            assert_eq!(read(&one, ARCHIVE), read(other, ARCHIVE));
            assert_eq!(read(&one, "population.ron"), read(other, "population.ron"));
        }
    }
}

#[test]
fn a_budget_of_evaluations_ends_the_run_with_the_first_generation_that_reaches_it() {
    let tmp = tempfile::tempdir().unwrap();
    let mut e = experiment(Algorithm::MHOM, Resampling::Archive, 50);
    e.settings.evaluations = Some(60);
    let dir = tmp.path().join("run");
    assert_eq!(
        run_experiment(&dir, &e, None, RunOptions::default()),
        RunOutcome::Finished
    );
    let rows = read_metrics(&dir.join(METRICS)).unwrap();
    let last = rows.last().unwrap();
    assert!(last.evaluations >= 60, "{}", last.evaluations);
    assert!(rows[rows.len() - 2].evaluations < 60);
    assert!(last.generation < 50);
    assert_eq!(RunDir::new(&dir).status().unwrap(), RunStatus::Finished);
    // The same budget for the thesis' MAP-Elites is 60 / 8 → 8 generations (64).
    let mut plain = experiment(Algorithm::MHOM, Resampling::Never, 50);
    plain.settings.evaluations = Some(60);
    let dir = tmp.path().join("plain");
    run_experiment(&dir, &plain, None, RunOptions::default());
    let rows = read_metrics(&dir.join(METRICS)).unwrap();
    assert_eq!((rows.len(), rows.last().unwrap().evaluations), (8, 64));
}

#[test]
fn a_checkpoint_whose_re_evaluation_seeds_were_edited_is_refused_by_field() {
    let tmp = tempfile::tempdir().unwrap();
    let e = experiment(Algorithm::MHOM, Resampling::Archive, 4);
    let dir = tmp.path().join("run");
    run_experiment(&dir, &e, None, stopping_after(3));
    let checkpoint = dir.join(CHECKPOINT);
    let text = read(&dir, CHECKPOINT);
    let c = RunDir::new(&dir).checkpoint().unwrap();
    let elite = c
        .evolution
        .archive
        .elites()
        .iter()
        .find(|x| x.seeds.len() > 3)
        .expect("an elite re-evaluated by generation 3");
    let seed = elite.seeds[3].to_string();
    assert_eq!(text.matches(&seed).count(), 1);
    std::fs::write(&checkpoint, text.replace(&seed, "12345")).unwrap();
    let err = RunDir::new(&dir).status().unwrap_err().to_string();
    assert!(
        err.contains("seeds") && err.contains("re-evaluation 1"),
        "{err}"
    );
    std::fs::write(&checkpoint, &text).unwrap();
    assert!(RunDir::new(&dir).status().is_ok());

    // Its experiment.ron edited to another scheme is not resumed on.
    let experiment = dir.join("experiment.ron");
    let original = read(&dir, "experiment.ron");
    assert!(original.contains("resampling: Archive"), "{original}");
    std::fs::write(
        &experiment,
        original.replace("resampling: Archive", "resampling: Adaptive"),
    )
    .unwrap();
    let err = RunDir::new(&dir).status().unwrap_err().to_string();
    assert!(err.contains("resampling differ"), "{err}");
}

/// Every trial seed a run of `e` could have used, re-evaluations included (those its
/// archive holds).
fn run_seeds(e: &Experiment, archive: &Archive) -> HashSet<u64> {
    let s = &e.settings;
    let mut seeds: HashSet<u64> = (1..=s.generations as u64)
        .flat_map(|g| {
            (0..s.population as u64).flat_map(move |i| (0..s.trials as u64).map(move |t| (g, i, t)))
        })
        .map(|(g, i, t)| trial_seed(e.seed, g, i, t))
        .collect();
    seeds.extend(
        archive
            .elites()
            .iter()
            .flat_map(|x| x.seeds.iter().copied()),
    );
    seeds
}

#[test]
fn corrected_metrics_re_evaluate_on_trials_the_run_never_ran() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: Vec<(Experiment, PathBuf)> = [
        (Algorithm::MHOM, Resampling::Never),
        (Algorithm::MHOM, Resampling::Archive),
        (Algorithm::SHOM, Resampling::Never),
    ]
    .into_iter()
    .map(|(a, r)| {
        let e = experiment(a, r, 3);
        let dir = tmp.path().join(&e.name);
        run_experiment(&dir, &e, None, RunOptions::default());
        (e, dir)
    })
    .collect();
    for (e, dir) in &cases {
        let archive = final_archive(dir);
        let used = run_seeds(e, &archive);
        let fresh = corrected_seeds(e.seed, 30);
        assert_eq!(fresh.iter().collect::<HashSet<_>>().len(), 30);
        assert!(
            fresh.iter().all(|s| !used.contains(s)),
            "{}: a corrected trial reuses a trial seed of the run",
            e.name
        );
        let run = MeasuredRun::read(dir).unwrap();
        let (grid, m) = corrected::correct(&run, 30);
        assert!(grid.elites().iter().all(|x| x.seeds == fresh));
        assert_eq!(m.candidates, run.candidates.len());
        assert!(m.archive_size >= 1 && m.archive_size <= m.candidates);
        // Measured once, then kept; other trials are refused without --force.
        let Outcome::Measured(first) = corrected::measure(dir, 30, false).unwrap() else {
            panic!("measured")
        };
        assert_eq!(first, m);
        assert_eq!(
            corrected::measure(dir, 30, false).unwrap(),
            Outcome::Kept(m)
        );
        let err = corrected::measure(dir, 10, false).unwrap_err().to_string();
        assert!(
            err.contains("--force") && err.contains("30 trials"),
            "{err}"
        );
    }
}

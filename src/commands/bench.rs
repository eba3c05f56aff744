//! `sheepdog bench`: simulation throughput on one thread and on many.

use crate::animation::{Animation, Recording, Style};
use crate::evo::throughput::{Throughput, measure, measure_perturbed, measure_training};
use crate::evo::trial_seed;
use crate::experiment::baseline_file::load_baseline;
use crate::experiment::environment_file::load_environments;
use crate::experiment::perturbation_file::{find_perturbation, load_perturbations};
use crate::experiment::scene_file::load_named_scene;
use crate::sim::environment::{Training, TrialScenes};
use crate::sim::perturbation::PerturbedScene;
use crate::sim::{Scene, Simulator, Team};
use anyhow::Result;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("ratios").args(["every_perturbation", "training", "scaling"])))]
pub struct Args {
    /// Scene: a file, or easy, medium, difficult.
    #[arg(long, default_value = "easy")]
    scene: String,
    /// Threads for the parallel measurement [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
    /// Seconds to run each measurement for.
    #[arg(long, default_value_t = 5.0)]
    seconds: f64,
    /// Time trials under this perturbation, by name (docs/MODEL.md §14) [default: none,
    /// the scene as it is].
    #[arg(long, conflicts_with = "animation")]
    perturbation: Option<String>,
    /// Time trials under every perturbation of the file, each against the unperturbed
    /// scene in turn (--rounds times, on one thread), and print how many times as long a
    /// perturbed trial takes.
    #[arg(long, conflicts_with_all = ["animation", "perturbation", "threads"])]
    every_perturbation: bool,
    /// Time trials of randomised training in this environment file's grid (each in the
    /// environment its seed draws, docs/MODEL.md §19) against the unperturbed scene's, in
    /// turn (--rounds times, on one thread), and print how many times as long they take
    /// [default: none].
    #[arg(long, value_name = "FILE",
          conflicts_with_all = ["animation", "perturbation", "threads", "every_perturbation"])]
    training: Option<PathBuf>,
    /// Time the scene made 1, 2, 4 and 8 times as large at the same density (sides and
    /// distances ×k, dogs and sheep ×k²; every radar and radius as it is) on one thread,
    /// the four in turn --rounds times, and print agent-steps per second at each, and each
    /// as a fraction of the first's in the same round (medians over the rounds): how a
    /// step's cost per agent grows with the swarm.
    #[arg(long, conflicts_with_all = ["animation", "perturbation", "threads", "every_perturbation", "training"])]
    scaling: bool,
    /// With --every-perturbation or --training: how many times to time each and the
    /// unperturbed scene, alternating; with --scaling, how many times to time the four
    /// sizes in turn.
    #[arg(long, default_value_t = 3, requires = "ratios",
          value_parser = clap::value_parser!(u32).range(1..=100))]
    rounds: u32,
    /// Perturbation file (RON) to find `--perturbation` in, or to time with
    /// --every-perturbation [default: the shipped scenes/perturbations.ron].
    #[arg(long)]
    perturbations: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Time animations instead: the Strömbom baseline's first trial on the scene recorded,
    /// drawn and encoded as a GIF (in memory), --repeats times, on --threads threads.
    #[arg(long)]
    animation: bool,
    /// With --animation: a frame every K steps.
    #[arg(long, value_name = "K", default_value_t = Animation::DEFAULT_EVERY, requires = "animation",
          value_parser = clap::value_parser!(u32).range(1..=1000))]
    every: u32,
    /// With --animation: the image's side, px.
    #[arg(long, value_name = "PX", default_value_t = Style::DEFAULT_SIZE, requires = "animation",
          value_parser = clap::value_parser!(u32).range(Style::MIN_SIZE as i64..=Style::MAX_SIZE as i64))]
    size: u32,
    /// With --animation: the trails' length in steps (0: none).
    #[arg(long, value_name = "STEPS", default_value_t = Style::DEFAULT_TRAIL, requires = "animation")]
    trail: u32,
    /// With --animation: how many times to time it.
    #[arg(long, default_value_t = 5, requires = "animation")]
    repeats: u32,
}

pub fn run(args: Args) -> Result<()> {
    let scene = load_named_scene(&args.scene)?;
    anyhow::ensure!(
        args.seconds.is_finite() && args.seconds > 0.0,
        "--seconds must be a positive number, not {}",
        args.seconds
    );
    anyhow::ensure!(
        args.perturbations.is_none() || args.perturbation.is_some() || args.every_perturbation,
        "--perturbations names the file of --perturbation or --every-perturbation: give one of them"
    );
    if args.every_perturbation {
        return bench_every_perturbation(&args, &scene);
    }
    if args.scaling {
        return bench_scaling(&args, &scene);
    }
    if let Some(path) = &args.training {
        return bench_training(&args, &scene, path);
    }
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = args.threads.unwrap_or(all);
    anyhow::ensure!(threads > 0, "--threads must be at least 1");
    if args.animation {
        return rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?
            .install(|| bench_animation(&args, &scene, threads));
    }
    let budget = Duration::from_secs_f64(args.seconds);
    let perturbation = (args.perturbation.as_deref())
        .map(|name| find_perturbation(args.perturbations.as_deref(), name, &scene))
        .transpose()?;
    let perturbed = perturbation.map(|p| PerturbedScene::new(&scene, &p));
    let sim = Simulator::new(&scene);
    let mut runs: Vec<Throughput> = Vec::new();
    for t in std::iter::once(1).chain((threads > 1).then_some(threads)) {
        let run = match &perturbed {
            None => measure(&sim, t, budget),
            Some(p) => measure_perturbed(p, t, budget),
        };
        runs.push(run.map_err(anyhow::Error::msg)?);
    }
    let last = runs.last().expect("at least one measurement");
    if args.json {
        let out = serde_json::json!({
            "scene": scene.name,
            "perturbation": args.perturbation,
            "threads": last.threads,
            "trials_per_second": last.trials_per_second,
            "agent_steps_per_second": last.agent_steps_per_second,
            "runs": runs,
        });
        outln!("{out}");
    } else {
        outln!(
            "scene {}{}: {} dogs, {} sheep, {} steps per trial",
            scene.name,
            args.perturbation
                .as_ref()
                .map_or(String::new(), |p| format!(" under {p}")),
            scene.dogs.count,
            scene.sheep.count,
            scene.steps_per_trial
        );
        for r in &runs {
            outln!(
                "  {} thread{}: {:>8.1} trials/s  {:>6.2} M agent-steps/s  ({} trials in {:.1} s)",
                r.threads,
                if r.threads == 1 { " " } else { "s" },
                r.trials_per_second,
                r.agent_steps_per_second / 1e6,
                r.trials,
                r.seconds
            );
        }
    }
    Ok(())
}

/// The scales `--scaling` times the scene at.
const SCALES: [u32; 4] = [1, 2, 4, 8];

/// Agent-steps per second on one thread at each of `SCALES`, each also as a fraction of
/// the first scale's. Each round times every scale in turn, so that a machine whose speed
/// drifts moves every scale of a round alike: the fractions are taken round by round, and
/// each figure printed is the median over the rounds.
fn bench_scaling(args: &Args, scene: &Scene) -> Result<()> {
    let budget = Duration::from_secs_f64(args.seconds);
    let mut sims = Vec::new();
    for k in SCALES {
        let scaled = scene.scaled(k);
        if let Some(p) = scaled.problems().first() {
            anyhow::bail!(
                "scene {} made {k} times as large cannot be simulated: `{}`: {}",
                scene.name,
                p.field,
                p.message
            );
        }
        sims.push(Simulator::new(&scaled));
    }
    // runs[s][r]: scale s in round r.
    let mut runs: Vec<Vec<Throughput>> = SCALES.iter().map(|_| Vec::new()).collect();
    for _ in 0..args.rounds {
        for (sim, runs) in sims.iter().zip(&mut runs) {
            runs.push(measure(sim, 1, budget).map_err(anyhow::Error::msg)?);
        }
    }
    let rate = |t: &Throughput| t.agent_steps_per_second;
    let mut rows = Vec::new();
    if !args.json {
        outln!(
            "scene {} at the same density, one thread, {} round{} of {} s each: agent-steps per second as the swarm grows",
            scene.name,
            args.rounds,
            if args.rounds == 1 { "" } else { "s" },
            args.seconds
        );
        outln!(
            "  {:>2} {:>6} {:>6} {:>10} {:>16} {:>9}  (min–max)",
            "k",
            "dogs",
            "sheep",
            "trials/s",
            "M agent-steps/s",
            "of k = 1"
        );
    }
    for ((k, sim), scale) in SCALES.iter().zip(&sims).zip(&runs) {
        let rates: Vec<f64> = scale.iter().map(rate).collect();
        let of_first: Vec<f64> = scale
            .iter()
            .zip(&runs[0])
            .map(|(run, first)| rate(run) / rate(first))
            .collect();
        let trials_per_second = spread(
            &scale
                .iter()
                .map(|t| t.trials_per_second)
                .collect::<Vec<_>>(),
        )
        .1;
        let (low, relative, high) = spread(&of_first);
        let median_rate = spread(&rates).1;
        let (dogs, sheep) = (sim.scene.dogs.count, sim.scene.sheep.count);
        if args.json {
            rows.push(serde_json::json!({
                "k": k,
                "dogs": dogs,
                "sheep": sheep,
                "trials": scale.iter().map(|t| t.trials).sum::<u64>(),
                "seconds": scale.iter().map(|t| t.seconds).sum::<f64>(),
                "trials_per_second": trials_per_second,
                "agent_steps_per_second": median_rate,
                "of_first": relative,
                "rounds": scale.iter().zip(&of_first).map(|(t, f)| serde_json::json!({
                    "agent_steps_per_second": rate(t),
                    "of_first": f,
                })).collect::<Vec<_>>(),
            }));
        } else {
            outln!(
                "  {k:>2} {dogs:>6} {sheep:>6} {trials_per_second:>10.2} {:>16.2} {relative:>9.2}  ({low:.2}–{high:.2})",
                median_rate / 1e6
            );
        }
    }
    if args.json {
        let out = serde_json::json!({
            "scene": scene.name,
            "threads": 1,
            "rounds": args.rounds,
            "seconds": args.seconds,
            "scales": rows,
        });
        outln!("{out}");
    }
    Ok(())
}

/// Each perturbation's trials timed against the unperturbed scene's, alternating, on one
/// thread: the ratio of their times (unperturbed trials per second over perturbed), per
/// round, and its median.
fn bench_every_perturbation(args: &Args, scene: &Scene) -> Result<()> {
    let set = load_perturbations(args.perturbations.as_deref(), &[scene])?;
    let budget = Duration::from_secs_f64(args.seconds);
    let sim = Simulator::new(scene);
    let mut rows = Vec::new();
    if !args.json {
        outln!(
            "scene {}, one thread, {} round{} of {} s each way: a perturbed trial's time over an unperturbed one's",
            scene.name,
            args.rounds,
            if args.rounds == 1 { "" } else { "s" },
            args.seconds
        );
        outln!(
            "  {:<20} {:>9} {:>7}  (min–max)",
            "perturbation",
            "trials/s",
            "ratio"
        );
    }
    for p in &set {
        let perturbed = PerturbedScene::new(scene, p);
        let (ratios, rates) = alternating(args.rounds, &sim, budget, || {
            measure_perturbed(&perturbed, 1, budget)
        })?;
        let (low, ratio, high) = spread(&ratios);
        let rate = spread(&rates).1;
        if args.json {
            rows.push(serde_json::json!({
                "name": p.name,
                "trials_per_second": rate,
                "ratio": ratio,
                "ratios": ratios,
            }));
        } else {
            outln!(
                "  {:<20} {rate:>9.1} {ratio:>7.2}  ({low:.2}–{high:.2})",
                p.name
            );
        }
    }
    if args.json {
        let out = serde_json::json!({
            "scene": scene.name,
            "threads": 1,
            "rounds": args.rounds,
            "seconds": args.seconds,
            "perturbations": rows,
        });
        outln!("{out}");
    }
    Ok(())
}

/// Trials of randomised training timed against the unperturbed scene's, alternating, on
/// one thread, as `bench_every_perturbation` times a perturbation's.
fn bench_training(args: &Args, scene: &Scene, path: &std::path::Path) -> Result<()> {
    let grid = load_environments(Some(path), &[scene])?;
    let environments = grid.count();
    let scenes = TrialScenes::new(scene, &Training::RandomisedPerTrial(grid));
    let budget = Duration::from_secs_f64(args.seconds);
    let sim = Simulator::new(scene);
    let (ratios, rates) = alternating(args.rounds, &sim, budget, || {
        measure_training(&scenes, 1, budget)
    })?;
    let (low, ratio, high) = spread(&ratios);
    let rate = spread(&rates).1;
    if args.json {
        let out = serde_json::json!({
            "scene": scene.name,
            "training": path,
            "environments": environments,
            "threads": 1,
            "rounds": args.rounds,
            "seconds": args.seconds,
            "trials_per_second": rate,
            "ratio": ratio,
            "ratios": ratios,
        });
        outln!("{out}");
    } else {
        outln!(
            "scene {}, one thread, {} round{} of {} s each way: randomised training in {} ({environments} environments)",
            scene.name,
            args.rounds,
            if args.rounds == 1 { "" } else { "s" },
            args.seconds,
            path.display()
        );
        outln!(
            "  {rate:.1} trials/s, {ratio:.2} times an unperturbed trial's time ({low:.2}–{high:.2})"
        );
    }
    Ok(())
}

/// `rounds` times, the unperturbed scene then `other` on one thread, each for `budget`:
/// per round, the ratio of their times (unperturbed trials per second over `other`'s),
/// and `other`'s trials per second.
fn alternating(
    rounds: u32,
    sim: &Simulator,
    budget: Duration,
    other: impl Fn() -> Result<Throughput, String>,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let (mut ratios, mut rates) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        let nominal = measure(sim, 1, budget).map_err(anyhow::Error::msg)?;
        let under = other().map_err(anyhow::Error::msg)?;
        ratios.push(nominal.trials_per_second / under.trials_per_second);
        rates.push(under.trials_per_second);
    }
    Ok((ratios, rates))
}

/// The least, the median (the mean of the middle two of an even count) and the greatest
/// of `values` (not empty).
fn spread(values: &[f64]) -> (f64, f64, f64) {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    };
    (v[0], median, v[n - 1])
}

/// The wall time, in seconds, of recording a trial and of drawing and encoding it, each
/// `--repeats` times.
fn bench_animation(args: &Args, scene: &Scene, threads: usize) -> Result<()> {
    anyhow::ensure!(args.repeats > 0, "--repeats must be at least 1");
    let strombom = load_baseline(None, "strombom")?;
    let dogs = scene.dogs.count as usize;
    let seed = trial_seed(1, 0, 0, 0);
    let nominal = PerturbedScene::nominal(scene);
    let (mut record, mut encode, mut bytes) = (Vec::new(), Vec::new(), 0);
    let mut frames = 0;
    for _ in 0..args.repeats {
        let t = Instant::now();
        let recording = Recording::record(
            &nominal,
            Team::Baseline(&strombom),
            seed,
            vec![0; dogs],
            "strombom".into(),
        );
        record.push(t.elapsed().as_secs_f64());
        let animation = Animation {
            panels: vec![recording],
            style: Style {
                size: args.size,
                trail: args.trail,
            },
            every: args.every,
        };
        let t = Instant::now();
        bytes = animation.gif()?.len();
        encode.push(t.elapsed().as_secs_f64());
        frames = animation.frame_steps().len();
    }
    let (r, e) = (spread(&record), spread(&encode));
    if args.json {
        let out = serde_json::json!({
            "scene": scene.name,
            "threads": threads,
            "frames": frames,
            "size": args.size,
            "every": args.every,
            "trail": args.trail,
            "bytes": bytes,
            "record_seconds": record,
            "encode_seconds": encode,
        });
        outln!("{out}");
    } else {
        outln!(
            "animation of scene {} (Strömbom baseline, {} steps): {frames} frames at {}×{} px, trails {} steps, {:.2} MB",
            scene.name,
            scene.steps_per_trial,
            args.size,
            args.size,
            args.trail,
            bytes as f64 / 1e6
        );
        outln!(
            "  on {threads} thread{}, {} repeats: record {:.3} s, draw and encode {:.3} s (median; min {:.3}, max {:.3})",
            if threads == 1 { "" } else { "s" },
            args.repeats,
            r.1,
            e.1,
            e.0,
            e.2
        );
    }
    Ok(())
}

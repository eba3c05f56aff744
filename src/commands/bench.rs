//! `sheepdog bench`: simulation throughput on one thread and on many.

use anyhow::Result;
use sheepdog::evo::throughput::{Throughput, measure};
use sheepdog::experiment::scene_file::load_named_scene;
use sheepdog::sim::Simulator;
use std::time::Duration;

#[derive(clap::Args)]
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
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let scene = load_named_scene(&args.scene)?;
    anyhow::ensure!(
        args.seconds.is_finite() && args.seconds > 0.0,
        "--seconds must be a positive number, not {}",
        args.seconds
    );
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = args.threads.unwrap_or(all);
    anyhow::ensure!(threads > 0, "--threads must be at least 1");
    let sim = Simulator::new(&scene);
    let budget = Duration::from_secs_f64(args.seconds);
    let mut runs: Vec<Throughput> = vec![measure(&sim, 1, budget).map_err(anyhow::Error::msg)?];
    if threads > 1 {
        runs.push(measure(&sim, threads, budget).map_err(anyhow::Error::msg)?);
    }
    let last = runs.last().expect("at least one measurement");
    if args.json {
        let out = serde_json::json!({
            "scene": scene.name,
            "threads": last.threads,
            "trials_per_second": last.trials_per_second,
            "agent_steps_per_second": last.agent_steps_per_second,
            "runs": runs,
        });
        outln!("{out}");
    } else {
        outln!(
            "scene {}: {} dogs, {} sheep, {} steps per trial",
            scene.name,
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

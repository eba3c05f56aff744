//! The parser of `sheepdog`'s arguments, and the dispatch to each subcommand's module.

use super::{
    batch, bench, corrected, evaluate, evolve, export, manual, reference, replay, report,
    robustness, slurm, status, workbench,
};
use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "sheepdog",
    version,
    about = "Evolve and study herding swarms. With no subcommand, opens the workbench.",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    workbench: workbench::Args,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate a swarm on a scene: a genome, random weights or a hand-designed baseline.
    Evaluate(evaluate::Args),
    /// Measure simulation throughput: trials and agent-steps per second.
    Bench(bench::Args),
    /// Evolve one run headless, with a checkpoint after every generation.
    Evolve(evolve::Args),
    /// Merge the final archives of finished runs into a reference archive for allocation.
    Reference(reference::Args),
    /// Run a whole study: every experiment's runs, resumable.
    Batch(batch::Args),
    /// Run a whole study on a Slurm cluster: job arrays, chained, resumable.
    Slurm(slurm::Args),
    /// Per experiment of a study: finished, started and missing runs.
    Status(status::Args),
    /// Figures and tables of the study from batch results, in one REPORT.md.
    Report(report::Args),
    /// An archive or a population as CSV, one row per elite, for pandas, R and the rest.
    Export(export::Args),
    /// Replay an archived elite exactly as it was evaluated.
    Replay(replay::Args),
    /// Score finished runs under perturbations, and what a search of each run recovers.
    Robustness(robustness::Args),
    /// Re-evaluate finished runs' final elites on fresh trials: the corrected metrics.
    Corrected(corrected::Args),
    /// Write the command reference (CLI.md) and the man pages from these definitions.
    #[command(hide = true)]
    Manual(manual::Args),
    #[command(skip)]
    Workbench,
}

/// The command line on these arguments (the first the program's name), as `sheepdog`
/// runs it: what it prints, and its exit code.
pub fn main_with<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::parse_from(args);
    let result = match cli.command.unwrap_or(Command::Workbench) {
        Command::Workbench => workbench::run(cli.workbench),
        Command::Evaluate(args) => evaluate::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Evolve(args) => evolve::run(args),
        Command::Reference(args) => reference::run(args),
        Command::Batch(args) => batch::run(args),
        Command::Slurm(args) => slurm::run(args),
        Command::Status(args) => status::run(args),
        Command::Report(args) => report::run(args),
        Command::Export(args) => export::run(args),
        Command::Replay(args) => replay::run(args),
        Command::Robustness(args) => robustness::run(args),
        Command::Corrected(args) => corrected::run(args),
        Command::Manual(args) => manual::run(args, Cli::command()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

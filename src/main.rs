//! The `sheepdog` command line.

mod commands;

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
    workbench: commands::workbench::Args,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate a swarm on a scene: a genome, random weights or a hand-designed baseline.
    Evaluate(commands::evaluate::Args),
    /// Measure simulation throughput: trials and agent-steps per second.
    Bench(commands::bench::Args),
    /// Evolve one run headless, with a checkpoint after every generation.
    Evolve(commands::evolve::Args),
    /// Merge the final archives of finished runs into a reference archive for allocation.
    Reference(commands::reference::Args),
    /// Run a whole study: every experiment's runs, resumable.
    Batch(commands::batch::Args),
    /// Run a whole study on a Slurm cluster: job arrays, chained, resumable.
    Slurm(commands::slurm::Args),
    /// Per experiment of a study: finished, started and missing runs.
    Status(commands::status::Args),
    /// Figures and tables of the study from batch results, in one REPORT.md.
    Report(commands::report::Args),
    /// An archive or a population as CSV, one row per elite, for pandas, R and the rest.
    Export(commands::export::Args),
    /// Replay an archived elite exactly as it was evaluated.
    Replay(commands::replay::Args),
    /// Score finished runs under perturbations, and what a search of each run recovers.
    Robustness(commands::robustness::Args),
    /// Re-evaluate finished runs' final elites on fresh trials: the corrected metrics.
    Corrected(commands::corrected::Args),
    /// Write the command reference (CLI.md) and the man pages from these definitions.
    #[command(hide = true)]
    Manual(commands::manual::Args),
    #[command(skip)]
    Workbench,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command.unwrap_or(Command::Workbench) {
        Command::Workbench => commands::workbench::run(cli.workbench),
        Command::Evaluate(args) => commands::evaluate::run(args),
        Command::Bench(args) => commands::bench::run(args),
        Command::Evolve(args) => commands::evolve::run(args),
        Command::Reference(args) => commands::reference::run(args),
        Command::Batch(args) => commands::batch::run(args),
        Command::Slurm(args) => commands::slurm::run(args),
        Command::Status(args) => commands::status::run(args),
        Command::Report(args) => commands::report::run(args),
        Command::Export(args) => commands::export::run(args),
        Command::Replay(args) => commands::replay::run(args),
        Command::Robustness(args) => commands::robustness::run(args),
        Command::Corrected(args) => commands::corrected::run(args),
        Command::Manual(args) => commands::manual::run(args, Cli::command()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

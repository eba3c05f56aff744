//! The `sheepdog` command line: one module per subcommand, its arguments and what it
//! prints, and the parser that dispatches to them. In the library, so that a program (or a
//! test) that registers searches of its own runs the same commands over them.

/// `println!` for what a command prints as its result: through `write_stdout`, so that a
/// reader that stops early (`| head`) ends the output instead of panicking.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::commands::output::write_stdout(format!("{}\n", format_args!($($arg)*)).as_bytes())?
    };
}

pub mod algorithm_arg;
pub mod animation;
pub mod batch;
pub mod bench;
pub mod cli;
pub mod corrected;
pub mod evaluate;
pub mod evolve;
pub mod export;
pub mod manual;
pub mod output;
pub mod progress;
pub mod reference;
pub mod replay;
pub mod report;
pub mod robustness;
pub mod signals;
pub mod slurm;
pub mod slurm_tools;
pub mod status;
pub mod study_overrides;
pub mod workbench;

pub use cli::main_with;

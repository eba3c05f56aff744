//! One module per subcommand: its arguments and what it prints.

/// `println!` for what a command prints as its result: through `write_stdout`, so that a
/// reader that stops early (`| head`) ends the output instead of panicking.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::commands::write_stdout(format!("{}\n", format_args!($($arg)*)).as_bytes())?
    };
}

pub mod algorithm_arg;
pub mod animation;
pub mod batch;
pub mod bench;
pub mod corrected;
pub mod evaluate;
pub mod evolve;
pub mod export;
pub mod manual;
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

/// Writes `bytes` to standard output. A reader that stopped early (`| head`) is not an
/// error: what it wanted it got.
pub fn write_stdout(bytes: &[u8]) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r.map_err(|e| anyhow::anyhow!("cannot write to standard output: {e}")),
    }
}

//! Stopping long commands cleanly. The first SIGTERM, SIGINT or SIGHUP (Slurm's warning
//! before a time limit, `scancel`, Ctrl-C) stops a run once the generation it is in has
//! its checkpoint written, and a measurement once the run it is measuring has its files
//! written; a second stops the process at once. Every file is written atomically, so
//! neither way leaves half of one.

use anyhow::{Context, Result};
use sheepdog::experiment::run::running::RunControl;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A control that the signals stop.
pub fn stop_on_signal() -> Result<Arc<RunControl>> {
    let control = Arc::new(RunControl::default());
    let stopping = control.clone();
    let received = AtomicUsize::new(0);
    ctrlc::set_handler(move || {
        if received.fetch_add(1, Ordering::Relaxed) == 0 {
            eprintln!(
                "sheepdog: stop signal received: stopping once what is in progress is written (a run's generation and its checkpoint, or a run's measurement); send it again to stop at once"
            );
            stopping.stopped.store(true, Ordering::Relaxed);
        } else {
            eprintln!("sheepdog: second stop signal: stopping now");
            std::process::exit(130);
        }
    })
    .context("cannot install the handler of stop signals")?;
    Ok(control)
}

/// Whether the control was stopped (by a signal, for a control from `stop_on_signal`).
pub fn stopped(control: &RunControl) -> bool {
    control.stopped.load(Ordering::Relaxed)
}

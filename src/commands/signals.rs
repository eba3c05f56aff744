//! Stopping long commands cleanly. The first SIGTERM, SIGINT or SIGHUP (Slurm's warning
//! before a time limit, `scancel`, Ctrl-C) stops a run once the generation it is in has
//! its checkpoint written, and a measurement once the run it is measuring has its files
//! written; a second stops the process at once. Every file is written atomically, so
//! neither way leaves half of one.

use crate::experiment::run::running::RunControl;
use anyhow::{Context, Result};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// The control the signals stop now: the latest command's.
static CURRENT: Mutex<Option<Arc<RunControl>>> = Mutex::new(None);
/// Signals received since the latest control was made.
static RECEIVED: AtomicUsize = AtomicUsize::new(0);

/// A control that the signals stop. The handler is installed once per process, so that a
/// program running several commands (a test, a script over the library) stops the one in
/// progress.
pub fn stop_on_signal() -> Result<Arc<RunControl>> {
    static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();
    let control = Arc::new(RunControl::default());
    *CURRENT.lock().unwrap_or_else(|e| e.into_inner()) = Some(control.clone());
    RECEIVED.store(0, Ordering::Relaxed);
    INSTALLED
        .get_or_init(|| ctrlc::set_handler(on_signal).map_err(|e| e.to_string()))
        .clone()
        .map_err(anyhow::Error::msg)
        .context("cannot install the handler of stop signals")?;
    Ok(control)
}

fn on_signal() {
    if RECEIVED.fetch_add(1, Ordering::Relaxed) == 0 {
        eprintln!(
            "sheepdog: stop signal received: stopping once what is in progress is written (a run's generation and its checkpoint, or a run's measurement); send it again to stop at once"
        );
        if let Some(control) = CURRENT.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
            control.stopped.store(true, Ordering::Relaxed);
        }
    } else {
        eprintln!("sheepdog: second stop signal: stopping now");
        std::process::exit(130);
    }
}

/// Whether the control was stopped (by a signal, for a control from `stop_on_signal`).
pub fn stopped(control: &RunControl) -> bool {
    control.stopped.load(Ordering::Relaxed)
}

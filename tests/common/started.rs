//! A command left running in the background while the test watches what it writes: its
//! pid to signal, conditions awaited while it runs, its end awaited within a bound. Killed
//! when dropped, so that a failing test leaves nothing running.

use super::spawn::{LIMIT, Ran, assert_ok, drain, output, wait_within};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

pub struct Started {
    command: String,
    child: Child,
    stdout: Option<JoinHandle<Vec<u8>>>,
    stderr: Option<JoinHandle<Vec<u8>>>,
}

/// Starts `cmd` (standard input closed; what it prints collected).
pub fn start(cmd: &mut Command) -> Started {
    let command = format!("{cmd:?}");
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {command}: {e}"));
    Started {
        stdout: Some(drain(child.stdout.take())),
        stderr: Some(drain(child.stderr.take())),
        command,
        child,
    }
}

/// Starts a run (`sheepdog evolve … --out dir`) and kills it (SIGKILL) once its first
/// checkpoint is on disk, wherever it is then.
pub fn killed_after_first_checkpoint(cmd: &mut Command, dir: &Path) {
    let mut child = start(cmd);
    child.wait_for("checkpoint", Duration::from_secs(120), || {
        dir.join("checkpoint.ron").exists()
    });
    std::thread::sleep(Duration::from_millis(150));
    child.signal("KILL");
    child.wait_within(LIMIT);
}

impl Started {
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Sends it `signal` (a name `kill` knows: TERM, KILL, INT).
    pub fn signal(&self, signal: &str) {
        assert_ok(&send(self.pid(), signal));
    }

    /// Waits until `done` holds; panics (after killing it) if it ends first or `limit`
    /// passes.
    #[track_caller]
    pub fn wait_for(&mut self, what: &str, limit: Duration, mut done: impl FnMut() -> bool) {
        let start = Instant::now();
        while !done() {
            let ended = self.child.try_wait().expect("the child can be waited on");
            if ended.is_some() || start.elapsed() > limit {
                let _ = self.child.kill();
                panic!(
                    "{}: no {what} within {limit:?}, or it ended before",
                    self.command
                );
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Waits for its end within `limit` (killing it and panicking past that): what it did.
    pub fn wait_within(mut self, limit: Duration) -> Ran {
        let stderr = self.stderr.take().expect("waited on once");
        let (status, stderr) = wait_within(&mut self.child, &self.command, stderr, limit);
        let stdout = self.stdout.take().expect("waited on once");
        Ran {
            command: self.command.clone(),
            status,
            stdout: stdout.join().unwrap_or_default(),
            stderr,
        }
    }
}

impl Drop for Started {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// Sends `signal` (a name `kill` knows) to the process `pid`: what `kill` did.
pub fn send(pid: u32, signal: &str) -> Ran {
    output(
        Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(pid.to_string()),
    )
}

/// Waits (bounded) until `done` holds.
#[track_caller]
pub fn wait_for(what: &str, limit: Duration, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < limit, "waited {limit:?} for {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

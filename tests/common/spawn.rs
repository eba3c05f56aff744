//! Running a command to its end within a time limit, and the checks of how it ended: the
//! `sheepdog` binary, or any other program the tests need (`mount`, `bash`, Slurm's tools).

use std::io::Read;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long one command of the tests may take before it counts as hung. Generous: the
/// machines the tests run on are shared and some commands evolve for real.
pub const LIMIT: Duration = Duration::from_secs(900);

/// The `sheepdog` binary cargo built for these tests.
pub const BIN: &str = env!("CARGO_BIN_EXE_sheepdog");

/// The `sheepdog` binary, run from the crate's root (where `scenes/` is).
pub fn sheepdog() -> Command {
    let mut cmd = Command::new(BIN);
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

/// The `sheepdog` binary run by another program (`xvfb-run -a …`), from the crate's root:
/// `program args… BIN`, to which the binary's own arguments are added.
pub fn sheepdog_under(program: &str, args: &[&str]) -> Command {
    let mut cmd = Command::new(program);
    cmd.args(args)
        .arg(BIN)
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

/// What a command did: its command line (as `{cmd:?}` shows it, with the directory and the
/// environment it was given), how it ended, and what it printed.
pub struct Ran {
    pub command: String,
    pub status: ExitStatus,
    pub stdout: Vec<u8>,
    pub stderr: Vec<u8>,
}

/// Standard output and standard error, for assertion messages.
pub fn printed(out: &Ran) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Everything about a command that ended, for a message saying it ended otherwise than
/// the test expected.
fn shown(out: &Ran) -> String {
    format!(
        "{}\nended with {}\n--- standard error:\n{}\n--- standard output:\n{}",
        out.command,
        out.status,
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    )
}

/// Panics, showing the command line, its exit status and all it printed, unless the
/// command succeeded.
#[track_caller]
pub fn assert_ok(out: &Ran) {
    assert!(out.status.success(), "a command failed: {}", shown(out));
}

/// Panics, showing the command line and all it printed, if the command succeeded; else its
/// standard error, for the test to check what it said.
#[track_caller]
pub fn assert_refused(out: &Ran) -> String {
    assert!(
        !out.status.success(),
        "a command that should have failed succeeded: {}",
        shown(out)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The one JSON object a command that succeeded printed.
#[track_caller]
pub fn json(out: &Ran) -> serde_json::Value {
    assert_ok(out);
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// Reads all of a child's pipe on a thread of its own, so that a full pipe never blocks it.
pub(super) fn drain(pipe: Option<impl Read + Send + 'static>) -> JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut bytes = Vec::new();
        if let Some(mut pipe) = pipe {
            let _ = pipe.read_to_end(&mut bytes);
        }
        bytes
    })
}

/// Waits for `child` to end within `limit`; past it, kills it and panics with what it
/// printed to standard error.
pub(super) fn wait_within(
    child: &mut Child,
    command: &str,
    stderr: JoinHandle<Vec<u8>>,
    limit: Duration,
) -> (ExitStatus, Vec<u8>) {
    let deadline = Instant::now() + limit;
    loop {
        if let Some(status) = child.try_wait().expect("the child can be waited on") {
            return (status, stderr.join().unwrap_or_default());
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            let err = stderr.join().unwrap_or_default();
            panic!(
                "{command} did not finish within {} s; it printed:\n{}",
                limit.as_secs(),
                String::from_utf8_lossy(&err)
            );
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Runs `cmd` to the end (standard input closed) and returns what it did, or the error of
/// starting it; panics (after killing it) if it takes longer than `limit`.
pub fn try_output_within(cmd: &mut Command, limit: Duration) -> std::io::Result<Ran> {
    let command = format!("{cmd:?}");
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;
    let stdout = drain(child.stdout.take());
    let stderr = drain(child.stderr.take());
    let (status, stderr) = wait_within(&mut child, &command, stderr, limit);
    Ok(Ran {
        command,
        status,
        stdout: stdout.join().unwrap_or_default(),
        stderr,
    })
}

/// `try_output_within(cmd, LIMIT)`.
pub fn try_output(cmd: &mut Command) -> std::io::Result<Ran> {
    try_output_within(cmd, LIMIT)
}

/// Runs `cmd` to the end and returns what it did; panics if it cannot start, or (after
/// killing it) if it takes longer than `limit`.
pub fn output_within(cmd: &mut Command, limit: Duration) -> Ran {
    try_output_within(cmd, limit).unwrap_or_else(|e| panic!("cannot start {cmd:?}: {e}"))
}

/// `output_within(cmd, LIMIT)`.
pub fn output(cmd: &mut Command) -> Ran {
    output_within(cmd, LIMIT)
}

/// `output(cmd)`, which must succeed (`assert_ok`).
#[track_caller]
pub fn run_ok(cmd: &mut Command) -> Ran {
    let out = output(cmd);
    assert_ok(&out);
    out
}

/// Runs `sheepdog args…` from the crate's root, bounded by `LIMIT`.
pub fn run(args: &[&str]) -> Ran {
    output(sheepdog().args(args))
}

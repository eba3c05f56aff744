//! The disk filling up mid-run: a run writing into a small filesystem (a tmpfs this test
//! mounts) stops with a clear error, its last checkpoint intact, and once there is room
//! again it resumes to exactly the result of a run that never stopped.
//!
//! Mounting needs root (as `.ci/run` has); elsewhere the test says it was skipped.

mod common;

use common::evolve::{Evolve, evolve};
use common::files::{metrics_without_time, temporary_files};
use common::setup::skipped;
use common::spawn::{assert_ok, assert_refused, output, printed, try_output};
use sheepdog::experiment::{RunDir, RunStatus};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

/// A tmpfs mounted for the test, unmounted when dropped.
struct Mount {
    dir: tempfile::TempDir,
}

impl Mount {
    /// A tmpfs of `bytes` (rounded up to whole pages), or why there cannot be one here.
    fn new(bytes: u64) -> Result<Self, String> {
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let out = try_output(
            Command::new("mount")
                .args(["-t", "tmpfs", "-o", &format!("size={bytes}"), "tmpfs"])
                .arg(dir.path()),
        )
        .map_err(|e| format!("cannot run mount: {e}"))?;
        if !out.status.success() {
            return Err(String::from_utf8_lossy(&out.stderr).trim().to_string());
        }
        Ok(Mount { dir })
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    fn resize(&self, bytes: u64) {
        assert_ok(&output(
            Command::new("mount")
                .args(["-o", &format!("remount,size={bytes}")])
                .arg(self.path()),
        ));
    }
}

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = try_output(Command::new("umount").arg(self.dir.path()));
    }
}

/// How long one run here may take.
const RUN_LIMIT: Duration = Duration::from_secs(600);

/// The run of the test, of 12 generations, into `out`.
fn the_run(out: &Path) -> Evolve {
    evolve()
        .scene("scenes/easy.ron")
        .algorithm("mhet")
        .population(10)
        .generations(12)
        .seed(11)
        .out(out)
}

fn file_size(path: PathBuf) -> u64 {
    std::fs::metadata(path).unwrap().len()
}

#[test]
fn a_full_disk_stops_the_run_cleanly_and_it_resumes_to_the_same_result() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("run");
    assert_ok(&the_run(&whole).run_within(RUN_LIMIT));
    // Room for the run's first checkpoints but not its last: a checkpoint is written beside
    // the one it replaces, so the write fails once two of them no longer fit. The first
    // and the last checkpoint together fit; two of the last do not.
    let first_dir = whole.with_file_name("first");
    assert_ok(&the_run(&first_dir).stop_after(1).run_within(RUN_LIMIT));
    let first = file_size(first_dir.join("checkpoint.ron"));
    let last = file_size(whole.join("checkpoint.ron"));
    assert!(
        first * 5 / 4 < last,
        "the checkpoints grow too little ({first} to {last} bytes) for the disk to fill mid-run"
    );
    let room = file_size(whole.join("experiment.ron"))
        + file_size(whole.join("metrics.csv"))
        + first
        + last
        + 16 * 1024;
    let mount = match Mount::new(room) {
        Ok(m) => m,
        Err(why) => {
            skipped("disk_full", "root, to mount a tmpfs", &why);
            return;
        }
    };
    let dir = mount.path().join("run");
    let out = the_run(&dir).run_within(RUN_LIMIT);
    let log = printed(&out);
    assert_refused(&out);
    assert!(!log.contains("panicked"), "{log}");
    assert!(
        log.contains("No space left on device"),
        "a clear error: {log}"
    );
    assert!(
        log.contains(&dir.display().to_string()),
        "naming the file: {log}"
    );
    let stopped_at = match RunDir::new(&dir).status() {
        Ok(RunStatus::InProgress { generation, .. }) => generation,
        other => panic!("the last checkpoint is not intact: {other:?}\n{log}"),
    };
    assert!(
        (2..12).contains(&stopped_at),
        "the disk should fill mid-run, not at generation {stopped_at}"
    );
    let leftovers = temporary_files(&dir);
    assert!(
        leftovers.is_empty(),
        "half-written files left behind: {leftovers:?}"
    );

    mount.resize(64 << 20);
    evolve().out(&dir).resume().run_ok();
    for file in ["archive.ron", "population.ron"] {
        assert!(
            std::fs::read(dir.join(file)).unwrap() == std::fs::read(whole.join(file)).unwrap(),
            "{file} differs from the run that never stopped"
        );
    }
    assert_eq!(metrics_without_time(&dir), metrics_without_time(&whole));
    eprintln!("the disk filled after generation {stopped_at} of 12; resumed to the same result");
}

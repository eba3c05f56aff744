//! The disk filling up mid-run: a run writing into a small filesystem (a tmpfs this test
//! mounts) stops with a clear error, its last checkpoint intact, and once there is room
//! again it resumes to exactly the result of a run that never stopped.
//!
//! Mounting needs root (as `.ci/run` has); elsewhere the test says it was skipped.

mod common;

use common::{Bounded, output_within, printed, run, sheepdog, skipped};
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
        let out = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={bytes}"), "tmpfs"])
            .arg(dir.path())
            .bounded_output()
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
        let out = Command::new("mount")
            .args(["-o", &format!("remount,size={bytes}")])
            .arg(self.path())
            .bounded_output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.dir.path()).bounded_output();
    }
}

fn evolve_args(out: &Path) -> Vec<String> {
    [
        "evolve",
        "--scene",
        "scenes/easy.ron",
        "--algorithm",
        "mhet",
        "--population",
        "10",
        "--generations",
        "12",
        "--seed",
        "11",
        "--quiet",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

fn evolve(out: &Path) -> std::process::Output {
    output_within(sheepdog().args(evolve_args(out)), Duration::from_secs(600))
}

fn file_size(path: PathBuf) -> u64 {
    std::fs::metadata(path).unwrap().len()
}

/// metrics.csv without its wall-time column.
fn metrics_without_time(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("metrics.csv"))
        .unwrap()
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string())
        .collect()
}

#[test]
fn a_full_disk_stops_the_run_cleanly_and_it_resumes_to_the_same_result() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("run");
    let out = evolve(&whole);
    assert!(out.status.success(), "{}", printed(&out));
    // Room for the run's first checkpoints but not its last: a checkpoint is written beside
    // the one it replaces, so the write fails once two of them no longer fit. The first
    // and the last checkpoint together fit; two of the last do not.
    let first_dir = whole.with_file_name("first");
    let mut first_args = evolve_args(&first_dir);
    first_args.extend(["--stop-after".to_string(), "1".to_string()]);
    let out = output_within(sheepdog().args(first_args), Duration::from_secs(600));
    assert!(out.status.success(), "{}", printed(&out));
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
            skipped(
                "disk_full",
                &format!("cannot mount a tmpfs here ({why}); the test needs root"),
            );
            return;
        }
    };
    let dir = mount.path().join("run");
    let out = evolve(&dir);
    let log = printed(&out);
    assert!(!out.status.success(), "the run fitted after all:\n{log}");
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
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(
        leftovers.is_empty(),
        "half-written files left behind: {leftovers:?}"
    );

    mount.resize(64 << 20);
    let out = run(&[
        "evolve",
        "--out",
        dir.to_str().unwrap(),
        "--resume",
        "--quiet",
    ]);
    assert!(out.status.success(), "{}", printed(&out));
    for file in ["archive.ron", "population.ron"] {
        assert!(
            std::fs::read(dir.join(file)).unwrap() == std::fs::read(whole.join(file)).unwrap(),
            "{file} differs from the run that never stopped"
        );
    }
    assert_eq!(metrics_without_time(&dir), metrics_without_time(&whole));
    eprintln!("the disk filled after generation {stopped_at} of 12; resumed to the same result");
}

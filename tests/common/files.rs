//! What runs leave on disk, read and compared: files under the crate's root, whole
//! directories, a run's metrics without its wall times; and a finished run's files forged
//! to hold another final population.

use sheepdog::evo::Keeps;
use sheepdog::evo::{Archive, Individual};
use sheepdog::experiment::atomic::write_ron_atomic;
use sheepdog::experiment::run::archive::ARCHIVE;
use sheepdog::experiment::run::checkpoint::CHECKPOINT;
use sheepdog::experiment::run::metrics::{METRICS, metrics_csv};
use sheepdog::experiment::run::population::POPULATION;
use sheepdog::experiment::{RunDir, RunStatus};
use std::path::{Path, PathBuf};

/// `relative` under the crate's root.
pub fn in_crate(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// The text of the file `name` in `dir`.
pub fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

/// Every file under `dir`, with its path below `dir`, in no particular order.
fn files(dir: &Path) -> Vec<(String, PathBuf)> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let name = path.strip_prefix(dir).unwrap().display().to_string();
                files.push((name, path));
            }
        }
    }
    files
}

/// Every file under `dir` with its bytes, sorted by path: to show nothing was changed.
pub fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<_> = files(dir)
        .into_iter()
        .map(|(name, path)| (name, std::fs::read(&path).unwrap_or_default()))
        .collect();
    files.sort();
    files
}

/// The temporary files (`….tmp…`) under `dir`, which a write interrupted left behind.
pub fn temporary_files(dir: &Path) -> Vec<String> {
    let mut found: Vec<String> = files(dir)
        .into_iter()
        .map(|(name, _)| name)
        .filter(|name| name.contains(".tmp"))
        .collect();
    found.sort();
    found
}

/// Copies the files of the run directory `from` (which has no subdirectories) into `to`.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
    }
}

/// The lines of the run `dir`'s metrics.csv without its wall-time column (`elapsed_s`):
/// everything else is a pure function of the run.
pub fn metrics_without_time(dir: &Path) -> Vec<String> {
    let text = read(dir, "metrics.csv");
    let header: Vec<&str> = text.lines().next().unwrap_or("").split(',').collect();
    let time = header
        .iter()
        .position(|h| *h == "elapsed_s")
        .unwrap_or_else(|| panic!("{}: no elapsed_s column", dir.display()));
    text.lines()
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(k, _)| *k != time)
                .map(|(_, f)| f)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect()
}

/// Makes `population` the final population of the SSGA run in `dir` in every file that
/// holds it (checkpoint, history, metrics.csv, population.ron, archive.ron), as a run that
/// ended with it would have written them, so that the run still reads as whole.
pub fn forge_final_population(dir: &Path, population: Vec<Individual>) {
    let run = RunDir::new(dir);
    let e = run.experiment().unwrap();
    let mut c = run.checkpoint().unwrap();
    c.evolution.archive = Archive::projection(e.settings.bins, &population);
    c.evolution.population = population;
    c.history.last_mut().unwrap().metrics = c.evolution.metrics_of(Keeps::Population);
    write_ron_atomic(&run.file(CHECKPOINT), &c).unwrap();
    write_ron_atomic(&run.file(POPULATION), &c.evolution.population).unwrap();
    write_ron_atomic(&run.file(ARCHIVE), &c.evolution.archive).unwrap();
    std::fs::write(run.file(METRICS), metrics_csv(&c.history).unwrap()).unwrap();
    assert_eq!(run.status().unwrap(), RunStatus::Finished);
}

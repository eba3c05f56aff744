//! The run directories every case starts from, written once through the binary.

use crate::common::{output_within, printed, sheepdog};
use crate::mutation::fuzz_seed;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Duration;

/// The run directories every case starts from, written once.
pub struct Runs {
    _tmp: tempfile::TempDir,
    /// MAP-Elites, heterogeneous: finished, and the same run stopped one generation early.
    pub mhet: PathBuf,
    pub mhet_stopped: PathBuf,
    /// SSGA, homogeneous, finished: the source of the reference archive.
    pub shom: PathBuf,
    /// An allocation run (ASHET) on that reference archive, stopped one generation early.
    pub ashet_stopped: PathBuf,
    pub reference: PathBuf,
}

fn must(args: &[&str]) {
    let out = output_within(sheepdog().args(args), Duration::from_secs(600));
    assert!(out.status.success(), "{args:?}:\n{}", printed(&out));
}

fn evolve(algorithm: &str, out: &Path, extra: &[&str]) {
    let out = out.to_str().unwrap();
    let mut args = vec![
        "evolve",
        "--scene",
        "scenes/easy.ron",
        "--algorithm",
        algorithm,
        "--population",
        "6",
        "--generations",
        "3",
        "--seed",
        "5",
        "--quiet",
        "--out",
        out,
    ];
    args.extend(extra);
    must(&args);
}

pub fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let at = |name: &str| tmp.path().join(name);
        evolve("mhet", &at("mhet"), &[]);
        evolve("mhet", &at("mhet-stopped"), &["--stop-after", "2"]);
        evolve("shom", &at("shom"), &[]);
        let reference = at("reference.ron");
        must(&[
            "reference",
            "--out",
            reference.to_str().unwrap(),
            at("shom").to_str().unwrap(),
        ]);
        let r = reference.to_str().unwrap().to_string();
        evolve(
            "ashet",
            &at("ashet-stopped"),
            &["--reference", &r, "--stop-after", "2"],
        );
        eprintln!(
            "fuzz seed: {} (set SHEEPDOG_FUZZ_SEED to draw other mutations)",
            fuzz_seed()
        );
        Runs {
            mhet: at("mhet"),
            mhet_stopped: at("mhet-stopped"),
            shom: at("shom"),
            ashet_stopped: at("ashet-stopped"),
            reference,
            _tmp: tmp,
        }
    })
}

/// Copies the files of the run directory `from` into `to`.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
    }
}

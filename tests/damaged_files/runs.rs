//! The run directories every case starts from, written once through the binary.

use crate::common::evolve::{Evolve, evolve};
use crate::common::spawn::{assert_ok, output_within, sheepdog};
use crate::mutation::fuzz_seed;
use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Duration;

/// How long writing one of the runs may take.
const SETUP_LIMIT: Duration = Duration::from_secs(600);

/// The run directories every case starts from, written once.
pub struct Runs {
    _tmp: tempfile::TempDir,
    /// MAP-Elites, heterogeneous, with randomised training in the shipped environments (so
    /// that its experiment.ron holds a grid to damage): finished, and the same run stopped
    /// one generation early.
    pub mhet: PathBuf,
    pub mhet_stopped: PathBuf,
    /// SSGA, homogeneous, finished: the source of the reference archive.
    pub shom: PathBuf,
    /// An allocation run (ASHET) on that reference archive, stopped one generation early.
    pub ashet_stopped: PathBuf,
    pub reference: PathBuf,
    /// CMA-ME (10 individuals: two per emitter), stopped one generation early: its
    /// checkpoint holds the emitters' memory.
    pub cma_me_stopped: PathBuf,
    pub deep_grid_stopped: PathBuf,
}

/// A run of `algorithm` as every run here is: 6 individuals, 3 generations, seed 5.
fn small(algorithm: &str) -> Evolve {
    evolve()
        .scene("scenes/easy.ron")
        .algorithm(algorithm)
        .population(6)
        .generations(3)
        .seed(5)
}

pub fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        // A static is never dropped, so the directory outlives the tests: in cargo's
        // temporary directory for them under target/, it goes with the build.
        let tmp = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
        let at = |name: &str| tmp.path().join(name);
        let must = |run: Evolve| assert_ok(&run.run_within(SETUP_LIMIT));
        let trained = || {
            small("mhet")
                .arg("--training")
                .arg("scenes/environments.ron")
        };
        must(trained().out(at("mhet")));
        must(trained().out(at("mhet-stopped")).stop_after(2));
        must(small("shom").out(at("shom")));
        let reference = at("reference.ron");
        assert_ok(&output_within(
            sheepdog()
                .args(["reference", "--out"])
                .arg(&reference)
                .arg(at("shom")),
            SETUP_LIMIT,
        ));
        must(
            small("ashet")
                .out(at("ashet-stopped"))
                .reference(&reference)
                .stop_after(2),
        );
        must(
            evolve()
                .scene("scenes/easy.ron")
                .algorithm("cma-me")
                .population(10)
                .generations(3)
                .seed(5)
                .out(at("cma-me-stopped"))
                .stop_after(2),
        );
        must(
            evolve()
                .scene("scenes/easy.ron")
                .algorithm("deep-grid")
                .population(10)
                .generations(3)
                .seed(5)
                .out(at("deep-grid-stopped"))
                .stop_after(2),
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
            cma_me_stopped: at("cma-me-stopped"),
            deep_grid_stopped: at("deep-grid-stopped"),
            _tmp: tmp,
        }
    })
}

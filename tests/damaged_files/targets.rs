//! The kinds of file a run holds, and for each the command a damaged one is fed to.

use crate::common::evolve::evolve;
use crate::common::files::in_crate;
use crate::runs::runs;
use sheepdog::evo::{Archive, Individual};
use sheepdog::experiment::Experiment;
use sheepdog::experiment::run::checkpoint::Checkpoint;
use sheepdog::experiment::run::metrics::MetricsRecord;
use std::path::PathBuf;
use std::time::Duration;

/// How long one command may take on a damaged file.
pub const LIMIT: Duration = Duration::from_secs(180);

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Checkpoint,
    Metrics,
    Experiment,
    Archive,
    Population,
    Reference,
    Genome,
}

/// Whether two versions of a file read as the same value (without any checks).
pub fn same_value(kind: Kind, a: &[u8], b: &[u8]) -> bool {
    fn ron_eq<T: serde::de::DeserializeOwned + PartialEq>(a: &[u8], b: &[u8]) -> bool {
        let read = |t: &[u8]| -> Option<T> { ron::from_str(std::str::from_utf8(t).ok()?).ok() };
        matches!((read(a), read(b)), (Some(x), Some(y)) if x == y)
    }
    match kind {
        Kind::Checkpoint => ron_eq::<Checkpoint>(a, b),
        Kind::Experiment => ron_eq::<Experiment>(a, b),
        Kind::Archive | Kind::Reference => ron_eq::<Archive>(a, b),
        Kind::Population => ron_eq::<Vec<Individual>>(a, b),
        Kind::Genome => ron_eq::<Vec<f64>>(a, b),
        Kind::Metrics => {
            // The header is part of the value: a column renamed is not the same file.
            let read = |t: &[u8]| -> Option<(csv::StringRecord, Vec<MetricsRecord>)> {
                let mut reader = csv::Reader::from_reader(t);
                let header = reader.headers().ok()?.clone();
                let rows = reader.deserialize().collect::<Result<_, _>>().ok()?;
                Some((header, rows))
            };
            matches!((read(a), read(b)), (Some(x), Some(y)) if x == y)
        }
    }
}

/// A command to feed a damaged file to: where the file goes, and how the result is judged.
pub struct Target {
    /// The run directory copied for the case (None: the file stands alone).
    pub run: Option<PathBuf>,
    /// The file damaged, inside the copy (or alone).
    pub file: &'static str,
    /// The intact file.
    pub original: PathBuf,
    /// The command's arguments; `{dir}` is the copy, `{file}` the damaged file, `{out}` a
    /// fresh path for what the command writes.
    pub args: Vec<String>,
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|a| a.to_string()).collect()
}

pub fn targets(kind: Kind, case: usize) -> Target {
    let r = runs();
    let resume = evolve().out("{dir}").resume().args().to_vec();
    let report = strings(&["report", "{dir}", "--out", "{out}"]);
    let replay = strings(&[
        "replay",
        "--archive",
        "{dir}/archive.ron",
        "--best",
        "--headless",
    ]);
    let even = case.is_multiple_of(2);
    let (run, file, args) = match kind {
        // A quarter each: MHET, ASHET, and the memories of CMA-ME and Deep-Grid.
        Kind::Checkpoint if case % 4 == 2 => (&r.cma_me_stopped, "checkpoint.ron", resume),
        Kind::Checkpoint if case % 4 == 3 => (&r.deep_grid_stopped, "checkpoint.ron", resume),
        Kind::Checkpoint if even => (&r.mhet_stopped, "checkpoint.ron", resume),
        Kind::Checkpoint => (&r.ashet_stopped, "checkpoint.ron", resume),
        Kind::Metrics if even => (&r.mhet_stopped, "metrics.csv", resume),
        Kind::Metrics => (&r.mhet, "metrics.csv", report),
        Kind::Experiment if even => (&r.mhet_stopped, "experiment.ron", resume),
        // One trial: a damaged scene may be valid and ask for far longer trials
        // (`steps_per_trial: 99999`), which a debug build runs for minutes.
        Kind::Experiment => (&r.mhet, "experiment.ron", {
            let mut one = replay.clone();
            one.extend(strings(&["--seed", "1"]));
            one
        }),
        Kind::Archive if even => (&r.mhet, "archive.ron", replay),
        Kind::Archive => (
            &r.shom,
            "archive.ron",
            strings(&["reference", "--out", "{out}", "{dir}"]),
        ),
        Kind::Population if even => (&r.mhet, "population.ron", resume),
        Kind::Population => (&r.mhet, "population.ron", report),
        Kind::Reference if even => (&r.ashet_stopped, "reference.ron", resume),
        Kind::Reference => {
            return Target {
                run: None,
                file: "reference.ron",
                original: r.reference.clone(),
                args: evolve()
                    .scene("scenes/easy.ron")
                    .algorithm("ashet")
                    .reference("{file}")
                    .population(6)
                    .generations(2)
                    .out("{out}")
                    .args()
                    .to_vec(),
            };
        }
        Kind::Genome => {
            return Target {
                run: None,
                file: "genome.ron",
                original: in_crate("tests/data/champion-shom-easy.ron"),
                args: strings(&[
                    "evaluate",
                    "--scene",
                    "scenes/easy.ron",
                    "--genome",
                    "{file}",
                    "--trials",
                    "1",
                ]),
            };
        }
    };
    Target {
        run: Some(run.clone()),
        file,
        original: run.join(file),
        args,
    }
}

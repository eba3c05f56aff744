//! `archive.ron`: a finished run's final archive (SSGA: its final population's
//! projection), and any archive file read on its own (an export, a replay of an archive
//! given by path). It records the simulation version that scored its elites (files
//! written before files recorded it have none), then the grid (bins per behaviour axis,
//! and under QED the level counts of the environment axes) and the elites. Its grid, its
//! cells (inside the grid, unique, in order and where their elites' descriptors and
//! environments put them) and its elites are checked; a run's own archive is also held to
//! the run's grid and trial seeds.

use super::individual::{SeedRule, environment_problems, scored_problems};
use super::shape::{RunShape, SeedIndex};
use crate::evo::{Archive, Elite};
use crate::experiment::atomic::{write_ron_atomic, write_ron_if_changed};
use crate::experiment::checks::{Found, join, located};
use crate::experiment::ron_file::{FileError, read_ron};
use crate::sim::SIMULATION_VERSION;
use crate::sim::environment::QED_MAX_DIMENSIONS;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const ARCHIVE: &str = "archive.ron";

/// An archive file as written: this build's simulation version, the grid, the elites.
#[derive(Serialize)]
struct Written<'a> {
    simulation_version: u32,
    bins: u32,
    #[serde(skip_serializing_if = "<[u32]>::is_empty")]
    levels: &'a [u32],
    elites: &'a [Elite],
}

/// An archive file as read.
#[derive(Deserialize)]
struct Read {
    #[serde(default, deserialize_with = "super::version::recorded")]
    simulation_version: Option<u32>,
    bins: u32,
    #[serde(default)]
    levels: Vec<u32>,
    elites: Vec<Elite>,
}

fn written(archive: &Archive) -> Written<'_> {
    Written {
        simulation_version: SIMULATION_VERSION,
        bins: archive.bins,
        levels: &archive.levels,
        elites: archive.elites(),
    }
}

/// Writes `archive` to `path` atomically, as scored by this build's simulation.
pub fn write_archive(path: &Path, archive: &Archive) -> anyhow::Result<()> {
    write_ron_atomic(path, &written(archive))
}

/// `write_archive`, unless `path` holds what it would write already; whether it wrote.
pub fn write_archive_if_changed(path: &Path, archive: &Archive) -> anyhow::Result<bool> {
    write_ron_if_changed(path, &written(archive))
}

/// An archive file's archive, the simulation version it records, and its text.
pub(super) fn read_archive_file(path: &Path) -> Result<(Archive, Option<u32>, String), FileError> {
    let (file, text): (Read, String) = read_ron(path)?;
    Ok((
        Archive::from_parts(file.bins, file.levels, file.elites),
        file.simulation_version,
        text,
    ))
}

/// Problems with an archive at `field`: its grid, its cells, its elites. With a run's
/// shape, the grid must be the run's and the elites' seeds must be of its first
/// `generations` generations.
pub fn archive_problems(
    archive: &Archive,
    field: &str,
    run: Option<(&RunShape, &SeedIndex)>,
) -> Vec<Found> {
    let mut found = Vec::new();
    let bins = archive.bins;
    let bins_field = join(field, "bins");
    if let Some((s, _)) = run
        && bins != s.experiment.settings.bins
    {
        found.push((
            bins_field,
            format!(
                "{bins} bins per axis, but the run's settings have {}",
                s.experiment.settings.bins
            ),
        ));
        return found;
    }
    if !(1..=1000).contains(&bins) {
        found.push((bins_field, format!("{bins} bins per axis: from 1 to 1000")));
        return found;
    }
    let levels_field = join(field, "levels");
    let expected_levels =
        run.map(|(s, _)| Archive::for_training(bins, &s.experiment.training).levels);
    if let Some(expected) = expected_levels
        && expected != archive.levels
    {
        found.push((
            levels_field,
            format!(
                "environment levels {:?}, but the run's training gives {expected:?}",
                archive.levels
            ),
        ));
        return found;
    }
    if archive.levels.len() > QED_MAX_DIMENSIONS || archive.levels.contains(&0) {
        found.push((
            levels_field,
            format!(
                "{:?}: at most three environment axes, each of at least one level",
                archive.levels
            ),
        ));
        return found;
    }
    let elites = archive.elites();
    for (k, e) in elites.iter().enumerate() {
        let at = join(field, &format!("elites[{k}]"));
        let indexed = archive.levels.len();
        let environment_ok = e.environment.len() == indexed
            && e.environment
                .iter()
                .zip(&archive.levels)
                .all(|(l, n)| l < n);
        if !environment_ok {
            found.push((
                join(&at, "environment"),
                format!(
                    "{:?} is not an environment of the archive's levels {:?}",
                    e.environment, archive.levels
                ),
            ));
        } else if (0..3).any(|a| e.cell[a] >= archive.axis_bins(a)) {
            found.push((
                join(&at, "cell"),
                format!(
                    "cell {:?} is outside a grid of {}",
                    e.cell,
                    archive.grid_name()
                ),
            ));
        } else if e.descriptors.as_array().iter().all(|v| v.is_finite())
            && archive.cell_of(&e.descriptors, &e.environment) != e.cell
        {
            found.push((
                join(&at, "cell"),
                format!(
                    "the elite's descriptors and environment belong in cell {:?}, not {:?}",
                    archive.cell_of(&e.descriptors, &e.environment),
                    e.cell
                ),
            ));
        }
        if k > 0 && elites[k - 1].cell >= e.cell {
            found.push((
                join(&at, "cell"),
                format!(
                    "cell {:?} after {:?}: cells are unique and in order",
                    e.cell,
                    elites[k - 1].cell
                ),
            ));
        }
        let (shape, rule) = match run {
            Some((s, index)) => (Some(s), SeedRule::Some(index)),
            None => (None, SeedRule::Any),
        };
        found.extend(scored_problems(
            &at,
            &e.genome,
            e.fitness,
            &e.descriptors,
            &e.seeds,
            shape,
            rule,
        ));
        found.extend(environment_problems(&at, &e.environment, &e.seeds, shape));
    }
    found
}

/// Reads and checks an archive file that may belong to no run (an export, a replay of an
/// archive given by path): its grid, cells and elites.
pub fn load_archive(path: &Path) -> Result<Archive, FileError> {
    load_archive_recorded(path).map(|(archive, _)| archive)
}

/// `load_archive`, with the simulation version the file records.
pub fn load_archive_recorded(path: &Path) -> Result<(Archive, Option<u32>), FileError> {
    let (archive, version, text) = read_archive_file(path)?;
    let found = archive_problems(&archive, "", None);
    located(path, &text, found, (archive, version))
}

/// Reads and checks a run's final archive against the run, with the simulation version it
/// records.
pub fn load_run_archive(
    path: &Path,
    shape: &RunShape,
) -> Result<(Archive, Option<u32>), FileError> {
    let (archive, version, text) = read_archive_file(path)?;
    let index = SeedIndex::new(shape.experiment, shape.experiment.settings.generations);
    let found = archive_problems(&archive, "", Some((shape, &index)));
    located(path, &text, found, (archive, version))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::network::GENES;

    fn archive(text: &str) -> Archive {
        let read: Read = ron::from_str(text).unwrap();
        Archive::from_parts(read.bins, read.levels, read.elites)
    }

    fn fields(found: &[Found]) -> Vec<&str> {
        found.iter().map(|(f, _)| f.as_str()).collect()
    }

    #[test]
    fn an_elite_out_of_its_cell_or_out_of_order_is_named() {
        let elite = |cell: &str, d: f64| {
            format!(
                "(cell: ({cell}), genome: Weights([{}]), fitness: 0.5, descriptors: (dog_dog: {d}, dog_sheep: 0.1, dog_pen: 0.1), seeds: [1])",
                vec!["0.0"; GENES].join(", ")
            )
        };
        let good = archive(&format!("(bins: 9, elites: [{}])", elite("0, 0, 0", 0.05)));
        assert!(archive_problems(&good, "", None).is_empty());
        let misplaced = archive(&format!("(bins: 9, elites: [{}])", elite("5, 0, 0", 0.05)));
        let found = archive_problems(&misplaced, "", None);
        assert_eq!(fields(&found), ["elites[0].cell"]);
        assert!(found[0].1.contains("belong in cell [0, 0, 0]"), "{found:?}");
        let outside = archive(&format!("(bins: 9, elites: [{}])", elite("99, 0, 0", 0.05)));
        assert!(
            archive_problems(&outside, "x", None)[0]
                .1
                .contains("outside a grid of 9 bins per axis")
        );
        let twice = archive(&format!(
            "(bins: 9, elites: [{}, {}])",
            elite("0, 0, 0", 0.05),
            elite("0, 0, 0", 0.06)
        ));
        assert_eq!(
            fields(&archive_problems(&twice, "", None)),
            ["elites[1].cell"]
        );
    }

    #[test]
    fn a_qed_elite_belongs_in_its_environment_s_cell() {
        let elite = |cell: &str, environment: &str| {
            format!(
                "(cell: ({cell}), genome: Weights([{}]), fitness: 0.5, descriptors: (dog_dog: 0.9, dog_sheep: 0.1, dog_pen: 0.1), seeds: [1], environment: [{environment}])",
                vec!["0.0"; GENES].join(", ")
            )
        };
        let qed = |e: &str| archive(&format!("(bins: 9, levels: [3, 2], elites: [{e}])"));
        assert!(archive_problems(&qed(&elite("2, 1, 8", "2, 1")), "", None).is_empty());
        let found = archive_problems(&qed(&elite("2, 0, 8", "2, 1")), "", None);
        assert_eq!(fields(&found), ["elites[0].cell"]);
        assert!(found[0].1.contains("belong in cell [2, 1, 8]"), "{found:?}");
        for bad in ["2, 2", "2", ""] {
            let found = archive_problems(&qed(&elite("2, 1, 8", bad)), "", None);
            assert_eq!(fields(&found), ["elites[0].environment"], "{bad}");
        }
        let stray = archive(&format!("(bins: 9, elites: [{}])", elite("8, 0, 0", "1")));
        assert_eq!(
            fields(&archive_problems(&stray, "", None)),
            ["elites[0].environment"],
            "only a QED archive's elites record an environment"
        );
        let four = archive(&format!(
            "(bins: 9, levels: [3, 2, 2, 2], elites: [{}])",
            elite("0, 0, 0", "0, 0, 0, 0")
        ));
        assert_eq!(fields(&archive_problems(&four, "", None)), ["levels"]);
    }
}

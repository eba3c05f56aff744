//! The grid archive of MAP-Elites (docs/MODEL.md §9): one elite per cell of a grid over
//! the three behaviour descriptors, or under QED (§19) over the levels of the environment
//! its evaluation ran in and, on the axes left, the behaviour descriptors. It only stores
//! and answers.

use super::genome::Genome;
use crate::sim::Descriptors;
use crate::sim::environment::{QED_MAX_DIMENSIONS, Training};
use serde::{Deserialize, Serialize};

/// A genome with what its evaluation gave and the seeds of its trials (to replay it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    pub genome: Genome,
    pub fitness: f64,
    pub descriptors: Descriptors,
    pub seeds: Vec<u64>,
    /// Under QED, the levels of the environment every trial of its evaluation ran in, one
    /// per dimension of the grid; empty otherwise.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub environment: Vec<u32>,
}

/// An archived individual and its cell (bins along D, S, P; under QED, levels first).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Elite {
    pub cell: [u32; 3],
    pub genome: Genome,
    pub fitness: f64,
    pub descriptors: Descriptors,
    pub seeds: Vec<u64>,
    /// As `Individual::environment`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub environment: Vec<u32>,
}

impl Elite {
    pub fn individual(&self) -> Individual {
        Individual {
            genome: self.genome.clone(),
            fitness: self.fitness,
            descriptors: self.descriptors,
            seeds: self.seeds.clone(),
            environment: self.environment.clone(),
        }
    }
}

/// The three planes the study flattens archives onto (thesis figures 5.2, 5.4): a name and
/// the (x, y) descriptor axes, 0 = D, 1 = S, 2 = P; the third axis is the hidden one.
pub const PLANES: [(&str, [usize; 2]); 3] =
    [("D × S", [0, 1]), ("P × S", [2, 1]), ("P × D", [2, 0])];

/// The elites in cell order (first axis slowest), filled cells only.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Archive {
    /// Bins per behaviour axis.
    pub bins: u32,
    /// Under QED, the level counts of the environment dimensions that index the first
    /// axes, in dimension order; empty when every axis is a behaviour descriptor.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub levels: Vec<u32>,
    elites: Vec<Elite>,
}

impl Archive {
    /// An archive of `elites` as a file holds them, taken as they are: the file's checks
    /// hold them to the grid, in order, one per cell.
    pub fn from_parts(bins: u32, levels: Vec<u32>, elites: Vec<Elite>) -> Self {
        Archive {
            bins,
            levels,
            elites,
        }
    }

    pub fn new(bins: u32) -> Self {
        Self::indexed(bins, Vec::new())
    }

    /// An empty archive whose first axes are environment dimensions of `levels` levels
    /// each (QED; at most three), the rest behaviour descriptors of `bins` bins.
    pub fn indexed(bins: u32, levels: Vec<u32>) -> Self {
        debug_assert!(levels.len() <= QED_MAX_DIMENSIONS);
        Archive {
            bins,
            levels,
            elites: Vec::new(),
        }
    }

    /// The empty archive of a run of `bins` bins trained as `training`: under QED indexed
    /// by the grid's dimensions first, otherwise over the descriptors. (A grid of more
    /// than three dimensions cannot be QED's, and is refused before it comes here; its
    /// first three would index the axes.)
    pub fn for_training(bins: u32, training: &Training) -> Self {
        let levels = training.qed_grid().map_or(Vec::new(), |g| {
            g.dimensions
                .iter()
                .take(QED_MAX_DIMENSIONS)
                .map(|d| d.levels.len() as u32)
                .collect()
        });
        Self::indexed(bins, levels)
    }

    /// An empty archive of the same grid.
    pub fn empty_like(&self) -> Self {
        Self::indexed(self.bins, self.levels.clone())
    }

    /// How many cells axis `axis` has.
    pub fn axis_bins(&self, axis: usize) -> u32 {
        self.levels.get(axis).copied().unwrap_or(self.bins)
    }

    /// The behaviour descriptor axis `axis` bins (0 = D, 1 = S, 2 = P), or None for an
    /// environment axis: behaviour fills the axes the environment leaves, from D on.
    pub fn descriptor_of_axis(&self, axis: usize) -> Option<usize> {
        axis.checked_sub(self.levels.len())
    }

    /// The cell of an evaluation with descriptors `d` in environment `environment` (its
    /// levels, under QED): on an environment axis the level, on a behaviour axis
    /// bin = min(⌊bins · v⌋, bins − 1).
    pub fn cell_of(&self, d: &Descriptors, environment: &[u32]) -> [u32; 3] {
        let b = self.bins;
        let v = d.as_array();
        std::array::from_fn(|axis| match self.descriptor_of_axis(axis) {
            None => environment.get(axis).copied().unwrap_or(0),
            Some(k) => ((v[k] * b as f64).floor().max(0.0) as u32).min(b - 1),
        })
    }

    /// How many cells the grid has.
    pub fn cells(&self) -> u64 {
        (0..3).map(|a| self.axis_bins(a) as u64).product()
    }

    fn position(&self, cell: [u32; 3]) -> Result<usize, usize> {
        self.elites.binary_search_by(|e| e.cell.cmp(&cell))
    }

    /// Puts the individual in its cell if the cell is empty or its elite is strictly worse.
    /// Returns whether it went in.
    pub fn insert(&mut self, ind: &Individual) -> bool {
        self.insert_elite(Elite {
            cell: [0; 3],
            genome: ind.genome.clone(),
            fitness: ind.fitness,
            descriptors: ind.descriptors,
            seeds: ind.seeds.clone(),
            environment: ind.environment.clone(),
        })
    }

    /// `insert` for an elite (of this grid or another), placed by its descriptors and
    /// environment.
    pub fn insert_elite(&mut self, mut elite: Elite) -> bool {
        let cell = self.cell_of(&elite.descriptors, &elite.environment);
        elite.cell = cell;
        match self.position(cell) {
            Ok(k) if elite.fitness > self.elites[k].fitness => {
                self.elites[k] = elite;
                true
            }
            Ok(_) => false,
            Err(k) => {
                self.elites.insert(k, elite);
                true
            }
        }
    }

    /// A fresh archive holding the best of `population` in each cell (ties: the first).
    pub fn projection<'a>(bins: u32, population: impl IntoIterator<Item = &'a Individual>) -> Self {
        Archive::new(bins).filled(population)
    }

    /// This archive with `population` inserted, one by one.
    pub fn filled<'a>(mut self, population: impl IntoIterator<Item = &'a Individual>) -> Self {
        for ind in population {
            self.insert(ind);
        }
        self
    }

    /// Takes, cell by cell, the other archive's elite where it is strictly better.
    pub fn merge(&mut self, other: &Archive) -> Result<(), String> {
        if other.bins != self.bins || other.levels != self.levels {
            return Err(format!(
                "cannot merge an archive of {} into one of {}",
                other.grid_name(),
                self.grid_name()
            ));
        }
        for e in &other.elites {
            match self.position(e.cell) {
                Ok(k) if e.fitness > self.elites[k].fitness => self.elites[k] = e.clone(),
                Ok(_) => {}
                Err(k) => self.elites.insert(k, e.clone()),
            }
        }
        Ok(())
    }

    pub fn elites(&self) -> &[Elite] {
        &self.elites
    }

    pub fn get(&self, cell: [u32; 3]) -> Option<&Elite> {
        self.position(cell).ok().map(|k| &self.elites[k])
    }

    /// Filled cells.
    pub fn size(&self) -> usize {
        self.elites.len()
    }

    pub fn qd_score(&self) -> f64 {
        self.elites.iter().map(|e| e.fitness).sum()
    }

    /// The fittest elite (the first in cell order among equals).
    pub fn best(&self) -> Option<&Elite> {
        self.elites
            .iter()
            .fold(None, |best: Option<&Elite>, e| match best {
                Some(b) if b.fitness >= e.fitness => Some(b),
                _ => Some(e),
            })
    }

    /// The grid in words: "9 bins per axis", "3 × 3 × 3 environment levels".
    pub fn grid_name(&self) -> String {
        if self.levels.is_empty() {
            return format!("{} bins per axis", self.bins);
        }
        let sizes: Vec<String> = (0..3).map(|a| self.axis_bins(a).to_string()).collect();
        format!(
            "{} cells ({} environment axes, {} bins per behaviour axis)",
            sizes.join(" × "),
            self.levels.len(),
            self.bins
        )
    }

    /// The archive flattened onto the plane of two axes (0, 1, 2; for a behaviour archive
    /// D, S, P): for each bin of `x` then of `y`, the fittest elite along the hidden axis
    /// (the first in cell order among equals), None where no cell is filled.
    pub fn plane(&self, x: usize, y: usize) -> Vec<Vec<Option<&Elite>>> {
        let (bx, by) = (self.axis_bins(x) as usize, self.axis_bins(y) as usize);
        let mut grid: Vec<Vec<Option<&Elite>>> = vec![vec![None; by]; bx];
        for e in &self.elites {
            let slot = &mut grid[e.cell[x] as usize][e.cell[y] as usize];
            if slot.is_none_or(|best| e.fitness > best.fitness) {
                *slot = Some(e);
            }
        }
        grid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ind(fitness: f64, d: [f64; 3]) -> Individual {
        Individual {
            genome: Genome::Weights(vec![fitness; 2]),
            fitness,
            descriptors: Descriptors {
                dog_dog: d[0],
                dog_sheep: d[1],
                dog_pen: d[2],
            },
            seeds: vec![1, 2, 3],
            environment: vec![],
        }
    }

    #[test]
    fn cells_split_the_unit_cube_and_one_lands_in_the_last_bin() {
        let a = Archive::new(9);
        let d = |v: [f64; 3]| ind(0.0, v).descriptors;
        assert_eq!(a.cell_of(&d([0.0, 0.5, 1.0]), &[]), [0, 4, 8]);
        assert_eq!(a.cell_of(&d([0.111, 0.1112, 0.999]), &[]), [0, 1, 8]);
        assert_eq!(
            a.cell_of(&d([8.0 / 9.0, 1.0 / 9.0, 0.2222]), &[]),
            [8, 1, 1]
        );
        assert_eq!(a.cells(), 729);
    }

    #[test]
    fn a_qed_cell_is_the_environment_then_the_first_descriptors() {
        let d = ind(0.0, [0.5, 0.95, 0.0]).descriptors;
        let all = Archive::indexed(9, vec![3, 4, 2]);
        assert_eq!(all.cell_of(&d, &[2, 3, 1]), [2, 3, 1], "descriptors unused");
        assert_eq!(all.cells(), 24);
        let two = Archive::indexed(9, vec![3, 4]);
        assert_eq!(two.cell_of(&d, &[1, 0]), [1, 0, 4], "then D");
        assert_eq!((two.axis_bins(1), two.axis_bins(2)), (4, 9));
        let one = Archive::indexed(9, vec![5]);
        assert_eq!(one.cell_of(&d, &[4]), [4, 4, 8], "then D and S");
        assert_eq!(one.descriptor_of_axis(0), None);
        assert_eq!(one.descriptor_of_axis(2), Some(1));
        let mut a = Archive::indexed(9, vec![3, 3, 3]);
        let mut x = ind(0.4, [0.1, 0.1, 0.1]);
        x.environment = vec![0, 2, 1];
        assert!(a.insert(&x));
        let mut y = ind(0.3, [0.9, 0.9, 0.9]);
        y.environment = vec![0, 2, 1];
        assert!(!a.insert(&y), "the same environment is the same cell");
        y.environment = vec![0, 0, 0];
        assert!(a.insert(&y));
        assert_eq!(a.get([0, 0, 0]).unwrap().fitness, 0.3);
        assert_eq!(a.plane(1, 2).len(), 3);
        assert!(a.merge(&Archive::new(9)).is_err());
        assert_eq!(a.empty_like().levels, vec![3, 3, 3]);
    }

    #[test]
    fn insert_fills_empty_cells_and_replaces_only_when_strictly_better() {
        let mut a = Archive::new(9);
        assert!(a.insert(&ind(0.5, [0.1, 0.1, 0.1])));
        assert!(
            !a.insert(&ind(0.5, [0.105, 0.1, 0.1])),
            "equal fitness does not replace"
        );
        assert!(!a.insert(&ind(0.4, [0.1, 0.1, 0.1])));
        assert!(a.insert(&ind(0.6, [0.11, 0.1, 0.1])));
        assert_eq!(a.size(), 1);
        assert_eq!(a.elites()[0].fitness, 0.6);
        assert_eq!(
            a.elites()[0].descriptors.dog_dog,
            0.11,
            "the elite's own descriptors are kept"
        );
        assert!(a.insert(&ind(0.2, [0.9, 0.0, 0.0])));
        assert_eq!(a.size(), 2);
        assert!((a.qd_score() - 0.8).abs() < 1e-12);
        assert_eq!(a.best().unwrap().fitness, 0.6);
    }

    #[test]
    fn elites_stay_in_cell_order() {
        let mut a = Archive::new(3);
        for d in [
            [0.9, 0.0, 0.0],
            [0.0, 0.9, 0.0],
            [0.0, 0.0, 0.9],
            [0.5, 0.5, 0.5],
        ] {
            a.insert(&ind(0.1, d));
        }
        let cells: Vec<_> = a.elites().iter().map(|e| e.cell).collect();
        assert_eq!(cells, vec![[0, 0, 2], [0, 2, 0], [1, 1, 1], [2, 0, 0]]);
    }

    #[test]
    fn merge_keeps_the_best_of_each_cell() {
        let mut a = Archive::projection(9, &[ind(0.5, [0.1, 0.1, 0.1]), ind(0.3, [0.5, 0.5, 0.5])]);
        let b = Archive::projection(
            9,
            &[
                ind(0.7, [0.1, 0.1, 0.1]),
                ind(0.2, [0.5, 0.5, 0.5]),
                ind(0.9, [0.9, 0.9, 0.9]),
            ],
        );
        a.merge(&b).unwrap();
        let f: Vec<f64> = a.elites().iter().map(|e| e.fitness).collect();
        assert_eq!(f, vec![0.7, 0.3, 0.9]);
        assert!(a.merge(&Archive::new(4)).is_err());
    }

    #[test]
    fn a_projection_keeps_the_first_of_equals() {
        let first = ind(0.5, [0.1, 0.1, 0.1]);
        let mut second = ind(0.5, [0.1, 0.1, 0.1]);
        second.seeds = vec![9];
        let a = Archive::projection(9, [&first, &second]);
        assert_eq!(a.elites()[0].seeds, vec![1, 2, 3]);
    }

    #[test]
    fn a_plane_keeps_the_best_along_the_hidden_axis() {
        let a = Archive::projection(
            3,
            &[
                ind(0.2, [0.1, 0.1, 0.1]),
                ind(0.7, [0.1, 0.1, 0.9]),
                ind(0.4, [0.9, 0.5, 0.1]),
            ],
        );
        let ds = a.plane(0, 1);
        assert_eq!(
            ds[0][0].unwrap().fitness,
            0.7,
            "P is hidden: the better of the two"
        );
        assert_eq!(ds[2][1].unwrap().fitness, 0.4);
        assert!(ds[1][1].is_none());
        let pd = a.plane(2, 0);
        assert_eq!(pd[0][0].unwrap().fitness, 0.2);
        assert_eq!(pd[2][0].unwrap().fitness, 0.7);
        assert_eq!(pd[0][2].unwrap().fitness, 0.4);
    }
}

//! The grid archive of MAP-Elites (docs/MODEL.md §9): one elite per cell of a grid over
//! the three behaviour descriptors. It only stores and answers.

use super::genome::Genome;
use crate::sim::Descriptors;
use serde::{Deserialize, Serialize};

/// A genome with what its evaluation gave and the seeds of its trials (to replay it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    pub genome: Genome,
    pub fitness: f64,
    pub descriptors: Descriptors,
    pub seeds: Vec<u64>,
}

/// An archived individual and its cell (bins along D, S, P).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Elite {
    pub cell: [u32; 3],
    pub genome: Genome,
    pub fitness: f64,
    pub descriptors: Descriptors,
    pub seeds: Vec<u64>,
}

impl Elite {
    pub fn individual(&self) -> Individual {
        Individual {
            genome: self.genome.clone(),
            fitness: self.fitness,
            descriptors: self.descriptors,
            seeds: self.seeds.clone(),
        }
    }
}

/// The three planes the study flattens archives onto (thesis figures 5.2, 5.4): a name and
/// the (x, y) descriptor axes, 0 = D, 1 = S, 2 = P; the third axis is the hidden one.
pub const PLANES: [(&str, [usize; 2]); 3] =
    [("D × S", [0, 1]), ("P × S", [2, 1]), ("P × D", [2, 0])];

/// The elites in cell order (D, then S, then P), filled cells only.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Archive {
    pub bins: u32,
    elites: Vec<Elite>,
}

impl Archive {
    /// An archive of `elites` as a file holds them, taken as they are: the file's checks
    /// hold them to the grid, in order, one per cell.
    pub fn from_parts(bins: u32, elites: Vec<Elite>) -> Self {
        Archive { bins, elites }
    }

    pub fn new(bins: u32) -> Self {
        Archive {
            bins,
            elites: Vec::new(),
        }
    }

    /// The cell of a descriptor vector: bin = min(⌊bins · v⌋, bins − 1) on each axis.
    pub fn cell_of(&self, d: &Descriptors) -> [u32; 3] {
        let b = self.bins;
        d.as_array()
            .map(|v| ((v * b as f64).floor().max(0.0) as u32).min(b - 1))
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
        })
    }

    /// `insert` for an elite (of this grid or another), placed by its descriptors.
    pub fn insert_elite(&mut self, mut elite: Elite) -> bool {
        let cell = self.cell_of(&elite.descriptors);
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
        let mut a = Archive::new(bins);
        for ind in population {
            a.insert(ind);
        }
        a
    }

    /// Takes, cell by cell, the other archive's elite where it is strictly better.
    pub fn merge(&mut self, other: &Archive) -> Result<(), String> {
        if other.bins != self.bins {
            return Err(format!(
                "cannot merge an archive of {} bins per axis into one of {}",
                other.bins, self.bins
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

    /// The archive flattened onto the plane of two descriptor axes (0 = D, 1 = S, 2 = P):
    /// for each bin of `x` then of `y`, the fittest elite along the hidden axis (the first
    /// in cell order among equals), None where no cell is filled.
    pub fn plane(&self, x: usize, y: usize) -> Vec<Vec<Option<&Elite>>> {
        let b = self.bins as usize;
        let mut grid: Vec<Vec<Option<&Elite>>> = vec![vec![None; b]; b];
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
        }
    }

    #[test]
    fn cells_split_the_unit_cube_and_one_lands_in_the_last_bin() {
        let a = Archive::new(9);
        let d = |v: [f64; 3]| ind(0.0, v).descriptors;
        assert_eq!(a.cell_of(&d([0.0, 0.5, 1.0])), [0, 4, 8]);
        assert_eq!(a.cell_of(&d([0.111, 0.1112, 0.999])), [0, 1, 8]);
        assert_eq!(a.cell_of(&d([8.0 / 9.0, 1.0 / 9.0, 0.2222])), [8, 1, 1]);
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

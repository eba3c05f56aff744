//! Deep-Grid (Flageat and Cully, ALIFE 2020 and *Uncertain Quality-Diversity*, IEEE TEVC
//! 2023; docs/MODEL.md §9, "Deep-Grid"): MAP-Elites for noisy tasks, whose every cell holds
//! up to 32 individuals instead of one elite. A parent is drawn from a cell drawn uniformly,
//! then from the cell's individuals in proportion to fitness; an offspring joins its cell,
//! or once the cell is full replaces one of its individuals of lower fitness drawn
//! uniformly. A lucky evaluation so holds only its slot, and the cell's selection weighs
//! it against the rest. The elite the archive reports is the cell's best by mean fitness,
//! which is the elite MAP-Elites' insertion of the same offspring keeps.

use super::interface::{Asked, Held, Keeps, Kept, Memory, Parts, Search};
use crate::evo::archive::{Archive, Individual};
use crate::evo::genome::{Genome, GenomeKind};
use crate::evo::operators::vary;
use crate::evo::settings::Settings;
use crate::sim::rng::Rng;
use serde::{Deserialize, Serialize};

pub struct DeepGrid;

pub static DEEP_GRID: DeepGrid = DeepGrid;

/// Individuals a cell holds at most, as in Flageat and Cully's experiments.
pub const DEPTH: usize = 32;

/// What Deep-Grid keeps between generations: its filled cells, in cell order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Cells {
    pub cells: Vec<Cell>,
}

/// One cell's individuals, in slot order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    pub cell: [u32; 3],
    pub fitness: Vec<f64>,
    /// Their genes, one genome after another: written as the bytes of every gene's bits
    /// (little-endian) in base64, which keeps every bit in a third of decimal text's size.
    #[serde(with = "packed")]
    pub genes: Vec<f64>,
}

impl Cell {
    fn genome(&self, slot: usize, length: usize) -> &[f64] {
        &self.genes[slot * length..(slot + 1) * length]
    }
}

/// The slot a fitness-proportional draw picks, given r uniform in [0, Σ fitness): the
/// first whose running sum of fitness, in slot order, exceeds r. With every fitness 0 the
/// draw is uniform instead (`r` is then a slot drawn with below(n)).
pub fn proportional_slot(fitness: &[f64], total: f64, r: f64) -> usize {
    if total <= 0.0 {
        return r as usize;
    }
    let mut sum = 0.0;
    for (k, f) in fitness.iter().enumerate() {
        sum += f;
        if r < sum {
            return k;
        }
    }
    // r within rounding of the total: the last slot that has any weight.
    fitness
        .iter()
        .rposition(|&f| f > 0.0)
        .expect("a positive total has a positive part")
}

/// One fitness-proportional draw among `fitness`, from `rng`: one uniform number in
/// [0, Σ fitness), or one below(n) when every fitness is 0.
pub fn draw_slot(fitness: &[f64], rng: &mut Rng) -> usize {
    let total: f64 = fitness.iter().sum();
    let r = match total > 0.0 {
        true => rng.uniform(0.0, total),
        false => rng.below(fitness.len() as u64) as f64,
    };
    proportional_slot(fitness, total, r)
}

impl Cells {
    /// Keeps `ind` in `cell`: a new cell, or a free slot, or (a full cell) the slot of an
    /// individual of strictly lower fitness drawn uniformly among them; otherwise it is
    /// dropped. Draws only when it replaces.
    pub fn keep(&mut self, cell: [u32; 3], ind: &Individual, rng: &mut Rng) {
        let Genome::Weights(genes) = &ind.genome else {
            unreachable!("Deep-Grid evolves weights")
        };
        let held = match self.cells.binary_search_by(|c| c.cell.cmp(&cell)) {
            Ok(k) => &mut self.cells[k],
            Err(k) => {
                let fresh = Cell {
                    cell,
                    fitness: vec![ind.fitness],
                    genes: genes.clone(),
                };
                self.cells.insert(k, fresh);
                return;
            }
        };
        if held.fitness.len() < DEPTH {
            held.fitness.push(ind.fitness);
            held.genes.extend_from_slice(genes);
            return;
        }
        let lower: Vec<usize> = (0..held.fitness.len())
            .filter(|&k| held.fitness[k] < ind.fitness)
            .collect();
        if lower.is_empty() {
            return;
        }
        let slot = lower[rng.below(lower.len() as u64) as usize];
        let n = genes.len();
        held.fitness[slot] = ind.fitness;
        held.genes[slot * n..(slot + 1) * n].copy_from_slice(genes);
    }

    /// What is wrong with these cells as the memory of a run whose archive is `archive`,
    /// its genomes `length` genes long, as (field under `evolution`, message).
    pub fn problems(&self, archive: &Archive, length: usize) -> Vec<(String, String)> {
        let mut found = Vec::new();
        if self.cells.len() != archive.size() {
            found.push((
                "memory.cells".into(),
                format!(
                    "{} cells where the archive has {} filled",
                    self.cells.len(),
                    archive.size()
                ),
            ));
        }
        for k in 0..self.cells.len() {
            let field = format!("memory.cells[{k}]");
            if let Some(problem) = self.cell_problem(k, archive, length) {
                found.push((field, problem));
            }
        }
        found
    }

    fn cell_problem(&self, k: usize, archive: &Archive, length: usize) -> Option<String> {
        let c = &self.cells[k];
        if k > 0 && self.cells[k - 1].cell >= c.cell {
            return Some(format!(
                "cell {:?} follows {:?}: cells must be in cell order, each once",
                c.cell,
                self.cells[k - 1].cell
            ));
        }
        let n = c.fitness.len();
        if n == 0 || n > DEPTH {
            return Some(format!("{n} individuals, where a cell holds 1 to {DEPTH}"));
        }
        if c.genes.len() != n * length {
            let held = match n {
                1 => "its 1 individual needs".to_string(),
                _ => format!("its {n} individuals need"),
            };
            return Some(format!(
                "{} genes where {held} {}",
                c.genes.len(),
                n * length
            ));
        }
        if let Some(f) = c.fitness.iter().find(|f| !(0.0..=1.0).contains(*f)) {
            return Some(format!("fitness {f} is not in [0, 1]"));
        }
        if let Some(g) = c.genes.iter().find(|g| !(-1.0..=1.0).contains(*g)) {
            return Some(format!("gene {g} is not in [−1, 1]"));
        }
        let Some(elite) = archive.get(c.cell) else {
            return Some(format!("cell {:?} has no elite in the archive", c.cell));
        };
        let best = c.fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let Genome::Weights(weights) = &elite.genome else {
            return Some("the archive's elite is not a weights genome".into());
        };
        let held = (0..n).any(|s| c.fitness[s] == elite.fitness && c.genome(s, length) == weights);
        match elite.fitness == best && held {
            true => None,
            false => Some(format!(
                "its best fitness is {best}, and the archive's elite of cell {:?} (fitness {}) is not its best individual",
                c.cell, elite.fitness
            )),
        }
    }
}

impl DeepGrid {
    fn cells(memory: &Memory) -> Cells {
        match memory.is_empty() {
            true => Cells::default(),
            false => memory
                .decoded()
                .expect("a run's memory was checked when it was read"),
        }
    }
}

impl Search for DeepGrid {
    fn name(&self) -> &'static str {
        "deep-grid"
    }
    fn identifier(&self) -> &'static str {
        "DeepGrid"
    }
    fn label(&self) -> &'static str {
        "Deep-Grid"
    }
    fn about(&self) -> &'static str {
        "Deep-Grid: MAP-Elites whose cells hold 32 individuals each, over one controller"
    }
    fn genome(&self) -> GenomeKind {
        GenomeKind::Homogeneous
    }
    fn keeps(&self) -> Keeps {
        Keeps::Archive
    }
    /// Its depth is its answer to noise: its elites are not re-evaluated.
    fn resamples(&self) -> bool {
        false
    }

    fn ask(&self, held: Held<'_>, parts: &Parts<'_>, rng: &mut Rng) -> Asked {
        let cells = Self::cells(held.memory);
        let length = parts.decoder.length();
        let parents: Vec<Genome> = (0..parts.settings.population)
            .map(|_| {
                let c = &cells.cells[rng.below(cells.cells.len() as u64) as usize];
                let slot = draw_slot(&c.fitness, rng);
                Genome::Weights(c.genome(slot, length).to_vec())
            })
            .collect();
        let parents: Vec<&Genome> = parents.iter().collect();
        Asked::genomes(vary(rng, &parents, &parts.variation).0)
    }

    fn tell(&self, kept: Kept<'_>, _parts: &Parts<'_>, offspring: &[Individual]) {
        let mut cells = Self::cells(kept.memory);
        for ind in offspring {
            kept.archive.insert(ind);
            let cell = kept.archive.cell_of(&ind.descriptors, &ind.environment);
            cells.keep(cell, ind, kept.rng);
        }
        *kept.memory = Memory::of(cells);
    }

    fn state_problems(
        &self,
        held: Held<'_>,
        _settings: &Settings,
        genes: usize,
    ) -> Vec<(String, String)> {
        if held.memory.is_empty() {
            return vec![(
                "memory".into(),
                format!(
                    "Deep-Grid's cells are missing, and its archive holds {} elites",
                    held.archive.size()
                ),
            )];
        }
        match held.memory.decoded::<Cells>() {
            Ok(cells) => cells.problems(held.archive, genes),
            Err(e) => vec![("memory".into(), format!("not Deep-Grid's cells: {e}"))],
        }
    }
}

/// Genes as base64 text of their little-endian bits.
mod packed {
    use base64::Engine;
    use base64::engine::general_purpose::STANDARD;
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    pub fn serialize<S: Serializer>(genes: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let bytes: Vec<u8> = genes.iter().flat_map(|g| g.to_le_bytes()).collect();
        s.serialize_str(&STANDARD.encode(bytes))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let text = String::deserialize(d)?;
        let bytes = STANDARD
            .decode(text.as_bytes())
            .map_err(|e| D::Error::custom(format!("genes are not base64: {e}")))?;
        if !bytes.len().is_multiple_of(8) {
            return Err(D::Error::custom(format!(
                "{} bytes of genes are not a whole number of 8-byte genes",
                bytes.len()
            )));
        }
        Ok(bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Descriptors;

    fn ind(genes: &[f64], fitness: f64) -> Individual {
        Individual {
            genome: Genome::Weights(genes.to_vec()),
            fitness,
            descriptors: Descriptors {
                dog_dog: 0.5,
                dog_sheep: 0.5,
                dog_pen: 0.5,
            },
            seeds: vec![1],
            environment: Vec::new(),
        }
    }

    #[test]
    fn a_proportional_draw_picks_by_running_sums_and_never_a_zero() {
        // Running sums 0.1, 0.4, 0.4, 1.0.
        let f = [0.1, 0.3, 0.0, 0.6];
        let total = 1.0;
        assert_eq!(proportional_slot(&f, total, 0.0), 0);
        assert_eq!(proportional_slot(&f, total, 0.0999), 0);
        assert_eq!(proportional_slot(&f, total, 0.1), 1);
        assert_eq!(proportional_slot(&f, total, 0.3999), 1);
        // 0.4 is where slot 2 (fitness 0) would start and end: slot 3 takes it.
        assert_eq!(proportional_slot(&f, total, 0.4), 3);
        assert_eq!(proportional_slot(&f, total, 0.99), 3);
        // At the total (rounding), the last slot of any weight.
        assert_eq!(proportional_slot(&[0.5, 0.5, 0.0], 1.0, 1.0), 1);
        // No weight at all: the slot drawn uniformly.
        assert_eq!(proportional_slot(&[0.0, 0.0, 0.0], 0.0, 2.0), 2);
    }

    #[test]
    fn draws_follow_fitness_over_many() {
        let f = [0.2, 0.0, 0.6, 0.2];
        let mut rng = Rng::new(7);
        let mut counts = [0usize; 4];
        let n = 40_000;
        for _ in 0..n {
            counts[draw_slot(&f, &mut rng)] += 1;
        }
        assert_eq!(counts[1], 0);
        // Binomial standard deviations at n = 40 000: 80 (p 0.2) and 98 (p 0.6); 5 of them.
        for (k, p) in [(0, 0.2), (2, 0.6), (3, 0.2)] {
            let expected = p * n as f64;
            let sd = (n as f64 * p * (1.0 - p)).sqrt();
            assert!(
                (counts[k] as f64 - expected).abs() < 5.0 * sd,
                "slot {k}: {} of {n}",
                counts[k]
            );
        }
    }

    #[test]
    fn an_offspring_fills_its_cell_then_replaces_a_lower_one_or_is_dropped() {
        let mut cells = Cells::default();
        let mut rng = Rng::new(1);
        let at = [1, 2, 3];
        for k in 0..DEPTH {
            cells.keep(at, &ind(&[k as f64 / 100.0, 0.0], 0.5), &mut rng);
        }
        let untouched = rng.clone();
        assert_eq!(cells.cells[0].fitness.len(), DEPTH);
        assert_eq!(cells.cells[0].genes.len(), 2 * DEPTH);
        // Full, and no individual strictly lower: dropped, with no draw.
        cells.keep(at, &ind(&[0.9, 0.9], 0.5), &mut rng);
        assert_eq!(rng, untouched);
        assert!(cells.cells[0].fitness.iter().all(|&f| f == 0.5));
        // One lower individual: it is the one replaced.
        cells.cells[0].fitness[7] = 0.1;
        cells.keep(at, &ind(&[0.9, 0.8], 0.4), &mut rng);
        assert_eq!(cells.cells[0].fitness[7], 0.4);
        assert_eq!(cells.cells[0].genome(7, 2), &[0.9, 0.8]);
        // A new cell before it keeps the cells in order.
        cells.keep([0, 0, 0], &ind(&[0.1, 0.1], 0.2), &mut rng);
        assert_eq!(cells.cells[0].cell, [0, 0, 0]);
        assert_eq!(cells.cells[1].cell, at);
    }

    #[test]
    fn the_packed_genes_read_back_to_every_bit() {
        let cells = Cells {
            cells: vec![Cell {
                cell: [0, 1, 2],
                fitness: vec![0.25, 1.0 / 3.0],
                genes: vec![-1.0, 0.1 + 0.2, f64::MIN_POSITIVE, -0.0],
            }],
        };
        let text = ron::to_string(&cells).unwrap();
        assert!(text.contains("genes:\""), "{text}");
        let back: Cells = ron::from_str(&text).unwrap();
        let bits =
            |c: &Cells| -> Vec<u64> { c.cells[0].genes.iter().map(|g| g.to_bits()).collect() };
        assert_eq!(bits(&back), bits(&cells));
        let cut = text.replacen("genes:\"", "genes:\"AAAA", 1);
        let err = ron::from_str::<Cells>(&cut).unwrap_err().to_string();
        assert!(err.contains("not a whole number of 8-byte genes"), "{err}");
    }

    #[test]
    fn the_cells_hold_the_archive_that_map_elites_would_keep() {
        let mut rng = Rng::new(3);
        let mut archive = Archive::new(9);
        let mut cells = Cells::default();
        let mut plain = Archive::new(9);
        for k in 0..200 {
            let mut i = ind(&[rng.uniform(-1.0, 1.0)], rng.unit());
            i.descriptors.dog_pen = (k % 3) as f64 / 3.0;
            archive.insert(&i);
            plain.insert(&i);
            cells.keep(archive.cell_of(&i.descriptors, &[]), &i, &mut rng);
        }
        assert_eq!(archive, plain);
        assert_eq!(cells.cells.len(), 3);
        assert!(cells.problems(&archive, 1).is_empty());
        // An elite its cell does not hold is found.
        let mut other = cells.clone();
        other.cells[1].fitness[0] = 1.0;
        let found = other.problems(&archive, 1);
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].0, "memory.cells[1]");
    }
}

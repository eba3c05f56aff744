//! Who may be near whom: for each agent, the agents that were within its range plus a skin
//! at some earlier step, kept while no agent has moved more than half the skin since
//! (Verlet lists). Two agents within range now were within range plus skin then, so the
//! lists hold every pair within range, and a step measures each agent against its few
//! candidates instead of finding them afresh.
//!
//! The lists depend on nothing but the positions: `refresh` compares the positions with
//! those the lists were made from, and makes them again when an agent has moved too far,
//! the counts or ranges differ, or a position is not a number. So nothing that moves, adds
//! or removes agents between steps (captures, perturbations, the workbench's edits) needs
//! to tell them; and the lists never change what is measured from them, only how fast.
//!
//! A small world makes them by measuring every pair; a larger one through cells about as
//! wide as the ranges (`cells`). Both make the same lists: each row ascending.

use super::cells::{Cells, Layout};
use super::vec2::Vec2;

/// Up to this many agents, the lists are made by measuring every pair; from it, by cells.
pub const BY_CELLS_FROM: usize = 256;

/// How far apart the pairs each list must hold can be, centre to centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ranges {
    pub dog_dog: f64,
    pub dog_sheep: f64,
    pub sheep_sheep: f64,
}

/// Rows of indices, each ascending: row i holds the candidates of agent i.
#[derive(Clone, Debug, Default)]
pub struct Rows {
    /// Row i is `members[start[i]..start[i + 1]]`.
    start: Vec<u32>,
    members: Vec<u32>,
}

impl Rows {
    fn begin(&mut self) {
        self.start.clear();
        self.start.push(0);
        self.members.clear();
    }

    fn push(&mut self, k: u32) {
        self.members.push(k);
    }

    /// Ends the row being made, putting it in ascending order: by insertion, inline, as
    /// a row is short and found a cell at a time, each cell's run ascending.
    fn end_row(&mut self) {
        let from = *self.start.last().expect("begun") as usize;
        let row = &mut self.members[from..];
        for i in 1..row.len() {
            let mut j = i;
            while j > 0 && row[j - 1] > row[j] {
                row.swap(j - 1, j);
                j -= 1;
            }
        }
        self.start.push(self.members.len() as u32);
    }

    /// The candidates of agent `i`, ascending.
    #[inline(always)]
    pub fn row(&self, i: usize) -> &[u32] {
        &self.members[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

/// Where each dog's nearest agent of one kind is to be found: among its candidates, or,
/// when its nearest was farther than they reach, among every agent that was within the
/// nearest's distance plus twice the skin. While no agent has moved more than half the
/// skin, its nearest is there: it is at most twice the move farther than it was, and any
/// agent left out at least that much nearer.
#[derive(Clone, Debug, Default)]
pub struct Nearest {
    /// Whether dog i's nearest is in `among.row(i)` rather than among its candidates.
    pub apart: Vec<bool>,
    /// For each dog apart, the agents that may be its nearest; empty for the others.
    pub among: Rows,
}

/// The candidate lists and what they were made from.
#[derive(Clone, Debug, Default)]
pub struct Candidates {
    /// For each dog, the later dogs within the dogs' range plus the skin.
    pub later_dogs: Rows,
    /// For each dog, the sheep within the dog–sheep range plus the skin.
    pub sheep_of_dog: Rows,
    /// For each sheep, the later sheep within the sheep's range plus the skin.
    pub later_sheep: Rows,
    /// Where each dog's nearest dog is.
    pub nearest_dog: Nearest,
    /// Where each dog's nearest sheep is.
    pub nearest_sheep: Nearest,
    /// The ranges the lists were made for (`None` before any) and the skin.
    made_for: Option<(Ranges, f64)>,
    dogs_at: Vec<Vec2>,
    sheep_at: Vec<Vec2>,
    dog_cells: Cells,
    sheep_cells: Cells,
    /// The dogs or the sheep in wider cells, for the agents apart.
    far: Cells,
    /// Each dog's nearest dog and sheep among its candidates, squared, while making.
    nearest_found: Vec<(f64, f64)>,
}

/// Distances are compared this much wider when making the lists, so that rounding can
/// never leave a pair out.
const WIDER: f64 = 1.0 + 1e-9;

/// Up to this many dogs or sheep, the agents apart are found by measuring them all.
const SCAN_FAR_UP_TO: usize = 64;

/// How many agents a cell of the far search holds, were they spread evenly.
const FAR_PER_CELL: f64 = 1.0;

impl Candidates {
    /// Makes sure the lists hold every pair of `dogs` and `sheep` within `ranges`, and
    /// where each dog's nearest dog and sheep are: making them afresh, `skin` wider, if an
    /// agent has moved more than half the skin since they were made.
    pub fn refresh(&mut self, dogs: &[Vec2], sheep: &[Vec2], ranges: Ranges, skin: f64) {
        let skin = skin.max(0.0);
        let kept = self.made_for == Some((ranges, skin))
            && farthest_move(&self.dogs_at, dogs).max(farthest_move(&self.sheep_at, sheep)) * 2.0
                <= skin;
        if !kept {
            self.make(dogs, sheep, ranges, skin);
        }
    }

    /// Makes the lists from the positions now.
    fn make(&mut self, dogs: &[Vec2], sheep: &[Vec2], ranges: Ranges, skin: f64) {
        self.made_for = Some((ranges, skin));
        self.dogs_at.clear();
        self.dogs_at.extend_from_slice(dogs);
        self.sheep_at.clear();
        self.sheep_at.extend_from_slice(sheep);
        let wide = Wide::of(ranges, skin);
        if dogs.len() + sheep.len() < BY_CELLS_FROM {
            self.make_by_pairs(dogs, sheep, &wide);
        } else {
            self.make_by_cells(dogs, sheep, &wide);
        }
        self.find_apart(dogs, sheep, ranges, skin, &wide);
    }

    /// Which dogs' nearest dog or sheep may be beyond their candidates, and the agents
    /// that may be it. Among the candidates, a nearest within their reach is the nearest
    /// of all now; one nearer than the range less the skin will stay among them.
    fn find_apart(
        &mut self,
        dogs: &[Vec2],
        sheep: &[Vec2],
        ranges: Ranges,
        skin: f64,
        wide: &Wide,
    ) {
        let found = &mut self.nearest_found;
        found.clear();
        found.resize(dogs.len(), (f64::INFINITY, f64::INFINITY));
        for (i, &p) in dogs.iter().enumerate() {
            for &k in self.later_dogs.row(i) {
                let d2 = (dogs[k as usize] - p).length_squared();
                found[i].0 = found[i].0.min(d2);
                found[k as usize].0 = found[k as usize].0.min(d2);
            }
            for &j in self.sheep_of_dog.row(i) {
                found[i].1 = found[i].1.min((sheep[j as usize] - p).length_squared());
            }
        }
        let dog_found = |i: usize| found[i].0;
        let sheep_found = |i: usize| found[i].1;
        apart(
            &mut self.nearest_dog,
            &mut self.far,
            dogs,
            dogs,
            true,
            dog_found,
            ranges.dog_dog,
            skin,
            wide.dog_dog,
        );
        apart(
            &mut self.nearest_sheep,
            &mut self.far,
            dogs,
            sheep,
            false,
            sheep_found,
            ranges.dog_sheep,
            skin,
            wide.dog_sheep,
        );
    }

    fn begin(&mut self) {
        for rows in [
            &mut self.later_dogs,
            &mut self.sheep_of_dog,
            &mut self.later_sheep,
        ] {
            rows.begin();
        }
    }

    fn make_by_pairs(&mut self, dogs: &[Vec2], sheep: &[Vec2], wide: &Wide) {
        self.begin();
        rows_by_pairs(&mut self.later_dogs, dogs, dogs, wide.dog_dog, true);
        rows_by_pairs(&mut self.sheep_of_dog, dogs, sheep, wide.dog_sheep, false);
        rows_by_pairs(&mut self.later_sheep, sheep, sheep, wide.sheep_sheep, true);
    }

    /// The dogs' cells are as wide as their range; the sheep's as the sheep's range, or
    /// half the dog–sheep range if wider (fewer cells of either kind than a few per agent
    /// widen them).
    fn make_by_cells(&mut self, dogs: &[Vec2], sheep: &[Vec2], wide: &Wide) {
        self.begin();
        let (d, ds, s) = (
            wide.dog_dog.sqrt(),
            wide.dog_sheep.sqrt(),
            wide.sheep_sheep.sqrt(),
        );
        let dog_layout = Layout::covering(dogs, d);
        let sheep_layout = Layout::covering(sheep, s.max(ds / 2.0));
        let dog_radius = sheep_layout.radius_for(ds);
        self.dog_cells.bin(dog_layout, dogs);
        self.sheep_cells.bin(sheep_layout, sheep);
        let (dogs_in, sheep_in) = (&self.dog_cells, &self.sheep_cells);
        rows_by_cells(
            &mut self.later_dogs,
            dogs,
            dogs_in,
            dog_layout,
            1,
            wide.dog_dog,
            true,
        );
        rows_by_cells(
            &mut self.sheep_of_dog,
            dogs,
            sheep_in,
            sheep_layout,
            dog_radius,
            wide.dog_sheep,
            false,
        );
        rows_by_cells(
            &mut self.later_sheep,
            sheep,
            sheep_in,
            sheep_layout,
            1,
            wide.sheep_sheep,
            true,
        );
    }
}

/// Fills `rows` a row per point of `from`: the indices of the points of `to` within `r2`
/// (squared) of it, only those after it when `later` (`to` is then `from`).
fn rows_by_pairs(rows: &mut Rows, from: &[Vec2], to: &[Vec2], r2: f64, later: bool) {
    for (i, &p) in from.iter().enumerate() {
        let first = if later { i + 1 } else { 0 };
        for (k, &q) in to.iter().enumerate().skip(first) {
            if within(p, q, r2) {
                rows.push(k as u32);
            }
        }
        rows.end_row();
    }
}

/// The rows `rows_by_pairs` makes, with the points of `to` found in `cells` (binned with
/// their layout), `radius` cells around the cell of each point of `from`.
fn rows_by_cells(
    rows: &mut Rows,
    from: &[Vec2],
    cells: &Cells,
    layout: Layout,
    radius: usize,
    r2: f64,
    later: bool,
) {
    for (i, &p) in from.iter().enumerate() {
        cells.around(layout.cell_of(p), radius, |k, q| {
            if (!later || k as usize > i) && within(p, q, r2) {
                rows.push(k);
            }
        });
        rows.end_row();
    }
}

/// Fills `nearest` for each dog of `dogs` and the agents `of` one kind (the dogs
/// themselves, when `same`): `found(i)`, the nearest among dog i's candidates, which reach
/// `reached` (squared) from it.
#[allow(clippy::too_many_arguments)]
fn apart(
    nearest: &mut Nearest,
    far: &mut Cells,
    dogs: &[Vec2],
    of: &[Vec2],
    same: bool,
    found: impl Fn(usize) -> f64,
    range: f64,
    skin: f64,
    reached: f64,
) {
    nearest.apart.clear();
    nearest.among.begin();
    let mut binned = false;
    for (i, &p) in dogs.iter().enumerate() {
        let skip = if same { i as u32 } else { u32::MAX };
        let distance = |k: u32, q: Vec2| {
            if k == skip {
                f64::INFINITY
            } else {
                (q - p).length_squared()
            }
        };
        let mut d2 = found(i);
        if d2 > reached {
            d2 = if of.len() <= SCAN_FAR_UP_TO {
                (0..of.len())
                    .map(|k| distance(k as u32, of[k]))
                    .fold(f64::INFINITY, f64::min)
            } else {
                if !binned {
                    binned = true;
                    far.bin(Layout::sparse(of, range, FAR_PER_CELL), of);
                }
                far.nearest(p, distance)
            };
        }
        let d = d2.sqrt();
        let is_apart = d.is_nan() || d > range - skin;
        nearest.apart.push(is_apart);
        if is_apart && d.is_finite() {
            let reach = (d + 2.0 * skin) * WIDER;
            let r2 = reach * reach;
            let among = &mut nearest.among;
            let mut take = |k: u32, q: Vec2| {
                if k != skip && within(p, q, r2) {
                    among.push(k);
                }
            };
            if of.len() <= SCAN_FAR_UP_TO {
                for (k, &q) in of.iter().enumerate() {
                    take(k as u32, q);
                }
            } else {
                if !binned {
                    binned = true;
                    far.bin(Layout::sparse(of, range, FAR_PER_CELL), of);
                }
                far.within(p, reach, take);
            }
        }
        nearest.among.end_row();
    }
}

/// The squared distances the lists are made to: each range plus the skin, a little wider.
struct Wide {
    dog_dog: f64,
    dog_sheep: f64,
    sheep_sheep: f64,
}

impl Wide {
    fn of(ranges: Ranges, skin: f64) -> Wide {
        let wide = |range: f64| ((range + skin) * WIDER).powi(2);
        Wide {
            dog_dog: wide(ranges.dog_dog),
            dog_sheep: wide(ranges.dog_sheep),
            sheep_sheep: wide(ranges.sheep_sheep),
        }
    }
}

#[inline(always)]
fn within(p: Vec2, q: Vec2, r2: f64) -> bool {
    (q - p).length_squared() <= r2
}

/// The farthest any point has moved from where it was (∞ if the counts differ or a
/// position is not a number).
fn farthest_move(then: &[Vec2], now: &[Vec2]) -> f64 {
    if then.len() != now.len() {
        return f64::INFINITY;
    }
    let mut farthest = 0.0_f64;
    let mut lost = false;
    for (&a, &b) in then.iter().zip(now) {
        let d2 = (b - a).length_squared();
        lost |= d2.is_nan();
        farthest = if d2 > farthest { d2 } else { farthest };
    }
    if lost { f64::INFINITY } else { farthest.sqrt() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::rng::Rng;

    fn rows_of(rows: &Rows, n: usize) -> Vec<Vec<u32>> {
        (0..n).map(|i| rows.row(i).to_vec()).collect()
    }

    #[test]
    fn cells_make_the_lists_every_pair_makes() {
        let mut rng = Rng::new(5);
        for round in 0..200 {
            let (n_dogs, n_sheep) = (rng.below(300) as usize, rng.below(300) as usize);
            let side = rng.uniform(50.0, 2000.0);
            let mut place = || Vec2::new(rng.uniform(0.0, side), rng.uniform(0.0, side));
            let dogs: Vec<Vec2> = (0..n_dogs).map(|_| place()).collect();
            let sheep: Vec<Vec2> = (0..n_sheep).map(|_| place()).collect();
            let ranges = Ranges {
                dog_dog: rng.uniform(1.0, 200.0),
                dog_sheep: rng.uniform(1.0, 200.0),
                sheep_sheep: rng.uniform(1.0, 200.0),
            };
            let skin = rng.uniform(0.0, 30.0);
            let wide = Wide::of(ranges, skin);
            let (mut pairs, mut cells) = (Candidates::default(), Candidates::default());
            pairs.make_by_pairs(&dogs, &sheep, &wide);
            // Twice, so that used memory is checked too.
            cells.make_by_cells(&sheep, &dogs, &wide);
            cells.make_by_cells(&dogs, &sheep, &wide);
            for (a, b, n) in [
                (&pairs.later_dogs, &cells.later_dogs, n_dogs),
                (&pairs.sheep_of_dog, &cells.sheep_of_dog, n_dogs),
                (&pairs.later_sheep, &cells.later_sheep, n_sheep),
            ] {
                assert_eq!(rows_of(a, n), rows_of(b, n), "round {round}");
            }
        }
    }

    #[test]
    fn the_lists_last_until_an_agent_has_moved_half_the_skin() {
        let ranges = Ranges {
            dog_dog: 100.0,
            dog_sheep: 100.0,
            sheep_sheep: 50.0,
        };
        let dogs = [Vec2::new(0.0, 0.0), Vec2::new(115.0, 0.0)];
        let sheep = [Vec2::new(300.0, 0.0), Vec2::new(20.0, 0.0)];
        let mut c = Candidates::default();
        c.refresh(&dogs, &sheep, ranges, 20.0);
        // The dogs are 115 apart, within 100 + 20: candidates. Nearer than 100 − 20 they
        // would stay so; they are not, so each one's nearest dog is among the dogs within
        // 115 + 2 · 20 of it.
        assert_eq!(c.later_dogs.row(0), &[1]);
        assert_eq!(c.nearest_dog.apart, vec![true, true]);
        assert_eq!(c.nearest_dog.among.row(0), &[1]);
        assert_eq!(c.nearest_dog.among.row(1), &[0]);
        // Dog 0's nearest sheep, 20 away, stays among its candidates; dog 1's is 95 away,
        // and the other sheep, 185 away, farther than 95 + 40.
        assert_eq!(c.sheep_of_dog.row(0), &[1]);
        assert_eq!(c.nearest_sheep.apart, vec![false, true]);
        assert_eq!(c.nearest_sheep.among.row(1), &[1]);
        // Each dog moves 10 towards the other: kept.
        let moved = [Vec2::new(10.0, 0.0), Vec2::new(105.0, 0.0)];
        c.refresh(&moved, &sheep, ranges, 20.0);
        assert_eq!(c.dogs_at[0], dogs[0], "not made again");
        // A little more: made again from where they are.
        let moved = [Vec2::new(10.5, 0.0), Vec2::new(105.0, 0.0)];
        c.refresh(&moved, &sheep, ranges, 20.0);
        assert_eq!(c.dogs_at[0], moved[0], "made again");
        // A sheep fewer, other ranges, or a position not a number: made again.
        c.refresh(&moved, &[], ranges, 20.0);
        assert!(c.sheep_at.is_empty());
        let wider = Ranges {
            dog_dog: 200.0,
            ..ranges
        };
        c.refresh(&moved, &[], wider, 20.0);
        assert_eq!(c.made_for, Some((wider, 20.0)));
        let lost = [Vec2::new(f64::NAN, 0.0), moved[1]];
        c.refresh(&lost, &[], wider, 20.0);
        assert!(c.dogs_at[0].x.is_nan());
    }
}

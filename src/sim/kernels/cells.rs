//! A uniform grid of square cells over a set of points, so that the points within a reach
//! of any place are found among the few cells around it, however many points there are.
//!
//! A point within a reach of a place is at most `radius_for(reach)` cells from the place's
//! cell along x and along y (one, for cells at least the reach wide). Within a cell the
//! points keep their index order (the grid is a counting sort by cell), and the cells are
//! stored row by row, so the cells of a row around a place are one run of the store.

use super::vec2::Vec2;

/// Where the cells are: the same for every set of points binned in one step, so that a
/// place's cell in one set is its cell in the other.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Layout {
    origin: Vec2,
    /// The side of a cell.
    side: f64,
    inverse_side: f64,
    columns: usize,
    rows: usize,
    /// The last column and row, as numbers.
    last: Vec2,
}

/// A cell's column and row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cell {
    pub column: usize,
    pub row: usize,
}

/// A cell is this much wider than the reach asked for, so that rounding in finding a cell
/// can never put two points within the reach two cells apart.
const MARGIN: f64 = 1.0 + 1e-6;

impl Layout {
    /// Cells at least `reach` wide covering every point (their bounding box), no more of
    /// them than a few per point: a reach tiny against the spread of the points widens the
    /// cells instead.
    pub fn covering(points: &[Vec2], reach: f64) -> Layout {
        let (low, high) = bounding_box(points);
        Self::over(low, high, points.len(), reach)
    }

    /// Cells at least `reach` wide over the points of `set`, wide enough that they would
    /// hold about `per_cell` points each if the points were spread evenly over their
    /// bounding box: for searching far (`Cells::nearest`) through few points.
    pub fn sparse(set: &[Vec2], reach: f64, per_cell: f64) -> Layout {
        let (low, high) = bounding_box(set);
        let span = high - low;
        let even = (span.x.max(0.0) * span.y.max(0.0) * per_cell / set.len().max(1) as f64).sqrt();
        Self::over(low, high, set.len(), reach.max(even))
    }

    fn over(low: Vec2, high: Vec2, points: usize, reach: f64) -> Layout {
        if points == 0 {
            return Layout {
                origin: Vec2::ZERO,
                side: 1.0,
                inverse_side: 1.0,
                columns: 1,
                rows: 1,
                last: Vec2::ZERO,
            };
        }
        let most = 4 * points + 64;
        let mut side = reach.max(f64::MIN_POSITIVE) * MARGIN;
        let span = high - low;
        let count = |extent: f64, side: f64| (extent / side) as usize + 1;
        while count(span.x, side).saturating_mul(count(span.y, side)) > most {
            side *= 2.0;
        }
        let (columns, rows) = (count(span.x, side), count(span.y, side));
        Layout {
            origin: low,
            side,
            inverse_side: 1.0 / side,
            columns,
            rows,
            last: Vec2::new((columns - 1) as f64, (rows - 1) as f64),
        }
    }

    /// How many cells from a place's cell, along x and along y, a point within `reach` of
    /// it can be: |Δcell| ≤ ⌈|Δx| / side⌉, with room for rounding.
    pub fn radius_for(&self, reach: f64) -> usize {
        ((reach * self.inverse_side + 1e-9).ceil() as usize).max(1)
    }

    pub fn side(&self) -> f64 {
        self.side
    }

    pub fn cell_count(&self) -> usize {
        self.columns * self.rows
    }

    /// The cell holding `p` (a place outside the box is taken to the nearest cell; a
    /// point is then found only farther than its cell suggests, never nearer).
    #[inline(always)]
    pub fn cell_of(&self, p: Vec2) -> Cell {
        // `max` takes NaN to 0, so that any place has a cell.
        let column = ((p.x - self.origin.x) * self.inverse_side)
            .max(0.0)
            .min(self.last.x);
        let row = ((p.y - self.origin.y) * self.inverse_side)
            .max(0.0)
            .min(self.last.y);
        Cell {
            column: whole(column),
            row: whole(row),
        }
    }

    /// How near, squared, a point in a cell more than `ring` cells from `cell` along x or
    /// y can be to `from` (a little less, on the safe side of rounding; ∞ when no cell is
    /// that far). Those cells are the columns left and right of the ring's and the rows
    /// below and above its, each a box; so a place far outside the grid is bounded by its
    /// distance to the grid, not by how many rings were searched.
    #[inline(always)]
    pub fn beyond_squared(&self, from: Vec2, cell: Cell, ring: usize) -> f64 {
        let (o, side) = (self.origin, self.side);
        let pad = 1e-6 * side;
        // The edges of column or row `k` (k may be the count: the grid's far edge).
        let x = |k: usize| o.x + k as f64 * side;
        let y = |k: usize| o.y + k as f64 * side;
        let (width, height) = (x(self.columns), y(self.rows));
        // From `from` to the box [x0, x1] × [y0, y1] widened by `pad`, squared.
        let to_box = |x0: f64, x1: f64, y0: f64, y1: f64| {
            let dx = (x0 - pad - from.x).max(from.x - x1 - pad).max(0.0);
            let dy = (y0 - pad - from.y).max(from.y - y1 - pad).max(0.0);
            dx * dx + dy * dy
        };
        let (c, r) = (cell.column, cell.row);
        let mut nearest = f64::INFINITY;
        if c > ring {
            nearest = nearest.min(to_box(o.x, x(c - ring), o.y, height));
        }
        if c + ring + 1 < self.columns {
            nearest = nearest.min(to_box(x(c + ring + 1), width, o.y, height));
        }
        if r > ring {
            nearest = nearest.min(to_box(o.x, width, o.y, y(r - ring)));
        }
        if r + ring + 1 < self.rows {
            nearest = nearest.min(to_box(o.x, width, y(r + ring + 1), height));
        }
        nearest * (1.0 - 1e-9)
    }

    fn index(&self, cell: Cell) -> usize {
        cell.row * self.columns + cell.column
    }
}

/// The whole part of a number in [0, a cell count), in the one instruction `as usize`
/// would need several to guard.
#[inline(always)]
fn whole(x: f64) -> usize {
    debug_assert!((0.0..u32::MAX as f64).contains(&x));
    // SAFETY: `cell_of` takes x into [0, columns − 1] or [0, rows − 1] first, NaN to 0,
    // and a grid has at most 4 n + 64 cells, far fewer than u32 holds.
    (unsafe { x.to_int_unchecked::<u32>() }) as usize
}

/// The corners of the box around every point.
fn bounding_box(points: &[Vec2]) -> (Vec2, Vec2) {
    let (mut low, mut high) = (Vec2::new(f64::MAX, f64::MAX), Vec2::new(f64::MIN, f64::MIN));
    for p in points {
        low = Vec2::new(low.x.min(p.x), low.y.min(p.y));
        high = Vec2::new(high.x.max(p.x), high.y.max(p.y));
    }
    (low, high)
}

/// Points binned by cell.
#[derive(Clone, Debug, Default)]
pub struct Cells {
    layout: Layout,
    /// Cell c holds `members[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    /// Point indices, cell by cell, ascending within a cell.
    members: Vec<u32>,
    /// The points, in `members`' order.
    positions: Vec<Vec2>,
    /// Each point's cell, while binning.
    cell: Vec<u32>,
}

impl Cells {
    /// Bins `points` into the cells of `layout`, reusing this grid's memory.
    pub fn bin(&mut self, layout: Layout, points: &[Vec2]) {
        self.layout = layout;
        let cells = layout.cell_count();
        self.start.clear();
        self.start.resize(cells + 1, 0);
        self.cell.clear();
        for &p in points {
            let c = layout.index(layout.cell_of(p));
            self.cell.push(c as u32);
            self.start[c] += 1;
        }
        // Each cell's end, then each point placed from the end of its cell down, the last
        // point first: the cells end where they start, in index order.
        let mut end = 0;
        for s in &mut self.start[..cells] {
            end += *s;
            *s = end;
        }
        self.start[cells] = end;
        self.members.clear();
        self.members.resize(points.len(), 0);
        self.positions.clear();
        self.positions.resize(points.len(), Vec2::ZERO);
        for (i, (&c, &p)) in self.cell.iter().zip(points).enumerate().rev() {
            let slot = &mut self.start[c as usize];
            *slot -= 1;
            self.members[*slot as usize] = i as u32;
            self.positions[*slot as usize] = p;
        }
    }

    /// Every point in the cells at most `radius` cells from `cell` along x and y (fewer at
    /// the edges of the grid), with its index and position, cell row by cell row.
    #[inline(always)]
    pub fn around(&self, cell: Cell, radius: usize, mut each: impl FnMut(u32, Vec2)) {
        let l = &self.layout;
        let first = cell.column.saturating_sub(radius);
        let last = (cell.column + radius).min(l.columns - 1);
        for row in cell.row.saturating_sub(radius)..=(cell.row + radius).min(l.rows - 1) {
            self.run(row, first, last, &mut each);
        }
    }

    /// Every point that may be within `reach` of `from`, and others: the points of the
    /// cells around the cell of `from` (the nearest cell, from outside the grid, which is
    /// no farther from any point along x or y) as far as the reach can go.
    pub fn within(&self, from: Vec2, reach: f64, each: impl FnMut(u32, Vec2)) {
        let l = &self.layout;
        let radius = l.radius_for(reach).min(l.columns.max(l.rows));
        self.around(l.cell_of(from), radius, each);
    }

    /// Every point in the cells `first..=last` of `row`: one run of the store.
    #[inline(always)]
    fn run(&self, row: usize, first: usize, last: usize, each: &mut impl FnMut(u32, Vec2)) {
        let columns = self.layout.columns;
        let from = self.start[row * columns + first] as usize;
        let to = self.start[row * columns + last + 1] as usize;
        for (&m, &p) in self.members[from..to].iter().zip(&self.positions[from..to]) {
            each(m, p);
        }
    }

    /// The smallest of `distance_squared(i, q)` over every point i of the grid at q (∞ for
    /// none), searching out from the cell of `from` (the nearest cell, from outside the
    /// grid) ring by ring and stopping once no farther ring can hold a nearer point.
    /// `distance_squared` may return ∞ to pass a point over.
    pub fn nearest(&self, from: Vec2, mut distance_squared: impl FnMut(u32, Vec2) -> f64) -> f64 {
        let l = &self.layout;
        let cell = l.cell_of(from);
        let mut best = f64::INFINITY;
        for ring in 0..l.columns.max(l.rows) {
            self.ring(cell, ring, |m, p| {
                let d2 = distance_squared(m, p);
                if d2 < best {
                    best = d2;
                }
            });
            if best <= l.beyond_squared(from, cell, ring) {
                break;
            }
        }
        best
    }

    /// Every point in the cells exactly `ring` cells from `cell` along x or y (the larger).
    fn ring(&self, cell: Cell, ring: usize, mut each: impl FnMut(u32, Vec2)) {
        let l = &self.layout;
        let (c, r) = (cell.column as isize, cell.row as isize);
        let k = ring as isize;
        let (columns, rows) = (l.columns as isize, l.rows as isize);
        let first = (c - k).max(0);
        let last = (c + k).min(columns - 1);
        let mut run = |row: isize, from: isize, to: isize| {
            if row >= 0 && row < rows && from <= to {
                self.run(row as usize, from as usize, to as usize, &mut each);
            }
        };
        if k == 0 {
            run(r, c, c);
            return;
        }
        // The top and bottom rows whole, then the two side cells of the rows between.
        run(r - k, first, last);
        run(r + k, first, last);
        for row in (r - k + 1)..(r + k) {
            if c - k >= 0 {
                run(row, c - k, c - k);
            }
            if c + k < columns {
                run(row, c + k, c + k);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::rng::Rng;

    #[test]
    fn a_cell_is_found_by_its_corner_and_the_box_edge_belongs_to_the_last_cell() {
        let points = [Vec2::new(0.0, 0.0), Vec2::new(250.0, 100.0)];
        let l = Layout::covering(&points, 100.0);
        // 250 / (100 · (1 + 1e-6)) = 2.4999…: three columns; 100 / (100 · (1 + 1e-6)) is
        // just below 1: one row, whose cell is a little wider than the reach.
        assert_eq!((l.columns, l.rows), (3, 1));
        assert_eq!(l.cell_of(Vec2::new(99.0, 0.0)), Cell { column: 0, row: 0 });
        assert_eq!(l.cell_of(Vec2::new(101.0, 0.0)), Cell { column: 1, row: 0 });
        assert_eq!(l.cell_of(points[1]), Cell { column: 2, row: 0 });
        assert_eq!(
            l.cell_of(Vec2::new(-50.0, 900.0)),
            Cell { column: 0, row: 0 }
        );
        assert_eq!(l.radius_for(100.0), 1);
        assert_eq!(l.radius_for(150.0), 2);
        assert_eq!(l.radius_for(200.0), 2, "a cell is a little wider than 100");
        assert_eq!(l.radius_for(250.0), 3);
    }

    #[test]
    fn a_tiny_reach_over_a_wide_spread_widens_the_cells() {
        let points = [Vec2::new(0.0, 0.0), Vec2::new(1e6, 1e6)];
        let l = Layout::covering(&points, 1.0);
        assert!(l.cell_count() <= 4 * 2 + 64, "{}", l.cell_count());
        assert!(l.side() >= 1.0);
    }

    #[test]
    fn sparse_cells_hold_about_as_many_points_as_asked_and_are_never_narrower_than_the_reach() {
        let points: Vec<Vec2> = (0..400)
            .map(|i| Vec2::new((i % 20) as f64 * 50.0, (i / 20) as f64 * 50.0))
            .collect();
        // 950 × 950 px for 400 points: 4 a cell is cells of 95 px, 10 × 10 of them.
        let l = Layout::sparse(&points, 10.0, 4.0);
        assert_eq!((l.columns, l.rows), (10, 10));
        assert_eq!(Layout::sparse(&points, 300.0, 4.0).side(), 300.0 * MARGIN);
    }

    #[test]
    fn around_gives_every_point_within_the_reach_and_cells_keep_index_order() {
        let mut rng = Rng::new(5);
        for round in 0..100 {
            let n = rng.below(60) as usize;
            let reach = rng.uniform(5.0, 120.0);
            let points: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.uniform(0.0, 400.0), rng.uniform(0.0, 300.0)))
                .collect();
            // Cells as wide as the reach, or narrower: a wider stencil.
            let layout = Layout::covering(&points, reach / (1 + rng.below(3)) as f64);
            let radius = layout.radius_for(reach);
            let mut cells = Cells::default();
            cells.bin(layout, &points);
            for c in 0..layout.cell_count() {
                let run = &cells.members[cells.start[c] as usize..cells.start[c + 1] as usize];
                assert!(run.windows(2).all(|w| w[0] < w[1]), "{round}");
            }
            for (i, &p) in points.iter().enumerate() {
                let mut found = Vec::new();
                cells.around(layout.cell_of(p), radius, |m, q| {
                    assert_eq!(q, points[m as usize]);
                    found.push(m);
                });
                // From anywhere, inside the grid or outside it, for any reach.
                let from = p + Vec2::new(rng.uniform(-500.0, 500.0), rng.uniform(-500.0, 500.0));
                let far = rng.uniform(0.0, 600.0);
                let mut found_far = Vec::new();
                cells.within(from, far, |m, _| found_far.push(m));
                for (k, &q) in points.iter().enumerate() {
                    if (q - p).length_squared() <= reach * reach {
                        assert!(found.contains(&(k as u32)), "{round}: {k} near {i}");
                    }
                    if (q - from).length_squared() <= far * far {
                        assert!(
                            found_far.contains(&(k as u32)),
                            "{round}: {k} near {from:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn beyond_a_ring_is_the_distance_to_the_cells_outside_it() {
        // 5 × 3 cells of 100 px from (0, 0); from (250, 150) in cell (2, 1).
        let points = [Vec2::new(0.0, 0.0), Vec2::new(499.0, 299.0)];
        let l = Layout::covering(&points, 100.0 / MARGIN);
        assert_eq!((l.columns, l.rows), (5, 3));
        let near = |from: Vec2, ring: usize| l.beyond_squared(from, l.cell_of(from), ring).sqrt();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-3;
        // Inside: 50 px to the cells left and right, and to the rows below and above.
        assert!(close(near(Vec2::new(250.0, 150.0), 0), 50.0));
        // Ring 1 leaves columns 0 and 4: 150 px either way; no row is left.
        assert!(close(near(Vec2::new(250.0, 150.0), 1), 150.0));
        // Ring 2 covers the grid.
        assert_eq!(near(Vec2::new(250.0, 150.0), 2), f64::INFINITY);
        // From 1,000 px left of the grid, level with row 1: its cell is (0, 1). The cells
        // past ring 0 start 1,100 px to the right; the rows below and above it reach the
        // grid's left edge, 1,000 px away, 50 px down or up.
        let diagonal = (1000.0_f64.powi(2) + 50.0_f64.powi(2)).sqrt();
        assert!(close(near(Vec2::new(-1000.0, 150.0), 0), diagonal));
        assert!(close(near(Vec2::new(-1000.0, 150.0), 1), 1200.0));
    }

    #[test]
    fn a_search_from_far_outside_the_grid_stops_near_the_grid() {
        // 400 points in a 200 px square, cells of about one point each; from 5,000 px away
        // the search needs the edge cells facing it, not every ring.
        let mut rng = Rng::new(3);
        let points: Vec<Vec2> = (0..400)
            .map(|_| Vec2::new(rng.uniform(0.0, 200.0), rng.uniform(0.0, 200.0)))
            .collect();
        let mut cells = Cells::default();
        cells.bin(Layout::sparse(&points, 1.0, 1.0), &points);
        let from = Vec2::new(-5000.0, 100.0);
        let mut measured = 0;
        let got = cells.nearest(from, |_, q| {
            measured += 1;
            (q - from).length_squared()
        });
        let want = points
            .iter()
            .map(|&q| (q - from).length_squared())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(got, want);
        assert!(measured < 100, "{measured} of 400 measured");
    }

    #[test]
    fn nearest_is_the_smallest_distance_over_all_points() {
        let mut rng = Rng::new(9);
        for round in 0..200 {
            let n = rng.below(40) as usize;
            let points: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.uniform(0.0, 1000.0), rng.uniform(0.0, 200.0)))
                .collect();
            let reach = rng.uniform(5.0, 300.0);
            let layout = if round % 2 == 0 {
                Layout::covering(&points, reach)
            } else {
                Layout::sparse(&points, reach, 4.0)
            };
            let mut cells = Cells::default();
            cells.bin(layout, &points);
            // Inside the grid, at its edges, and far outside it.
            let spread = if round % 3 == 0 { 5000.0 } else { 10.0 };
            let from = Vec2::new(
                rng.uniform(-spread, 1000.0 + spread),
                rng.uniform(-spread, 200.0 + spread),
            );
            let skip = rng.below(n.max(1) as u64) as u32;
            let got = cells.nearest(from, |m, q| {
                if m == skip {
                    f64::INFINITY
                } else {
                    (q - from).length_squared()
                }
            });
            let want = (0..n as u32)
                .filter(|&m| m != skip)
                .map(|m| (points[m as usize] - from).length_squared())
                .fold(f64::INFINITY, f64::min);
            assert_eq!(got, want, "{round}");
        }
    }
}

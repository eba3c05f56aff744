//! Every agent's move four at a time (`F4` lanes): the motion rule of docs/MODEL.md §1 and
//! §5 (turn, then go along the new heading, the disc kept inside the walls), to the last
//! bit what `Pose::turned_and_moved` gives each agent alone, its twin in the tests.

use super::lanes::{F4, LANES, Real, lane_items};
use super::math::sin_cos_near;
use crate::sim::geometry::{Vec2, wrap_near};
use crate::sim::world::{Agents, Bounds};
use std::f64::consts::PI;

impl Agents {
    /// Every agent i turned and moved by `motion(i)` = (turn, distance): exactly
    /// `turn_and_move` of each, four agents at a time in lanes, in straight-line arithmetic
    /// and selects with no call and no branch (wrapping and sin and cos of angles within a
    /// turn and a half), so that the polynomials' chains of dependent operations of four
    /// agents overlap.
    #[inline(always)]
    pub fn turn_and_move_all(&mut self, motion: impl Fn(usize) -> (f64, f64), bounds: &Bounds) {
        let n = self.len();
        // Turns of more than a turn and a half (no scene has them) take the one-agent
        // path, whose wrapping handles any angle.
        let near = (0..n).all(|i| {
            let turned = self.heading[i] + motion(i).0;
            turned > -3.0 * PI && turned <= 3.0 * PI
        });
        if !near {
            for i in 0..n {
                let (turn, distance) = motion(i);
                self.turn_and_move(i, turn, distance, bounds);
            }
            return;
        }
        let (position, heading, direction) = (
            &mut self.position[..n],
            &mut self.heading[..n],
            &mut self.direction[..n],
        );
        // Four agents at a time in lanes (past the last agent, the last again, not stored).
        for first in (0..n).step_by(LANES) {
            let at = lane_items(first, n);
            let m = [motion(at[0]), motion(at[1]), motion(at[2]), motion(at[3])];
            let turn = F4([m[0].0, m[1].0, m[2].0, m[3].0]);
            let distance = F4([m[0].1, m[1].1, m[2].1, m[3].1]);
            // Wrapped, the heading is within ±π: in `sin_cos_near`'s range.
            let h = wrap_near(F4::from_fn(|l| heading[at[l]]) + turn);
            let (sin, cos) = sin_cos_near(h);
            let x = F4::from_fn(|l| position[at[l]].x) + cos * distance;
            let y = F4::from_fn(|l| position[at[l]].y) + sin * distance;
            let (x, y) = (
                clamp(x, bounds.min.x, bounds.max.x),
                clamp(y, bounds.min.y, bounds.max.y),
            );
            for l in 0..LANES.min(n - first) {
                position[first + l] = Vec2::new(x.0[l], y.0[l]);
                heading[first + l] = h.0[l];
                direction[first + l] = Vec2::new(cos.0[l], sin.0[l]);
            }
        }
    }
}

/// `f64::clamp` of each lane (none is NaN).
#[inline(always)]
fn clamp(x: F4, min: f64, max: f64) -> F4 {
    let (min, max) = (F4::splat(min), F4::splat(max));
    let x = F4::select(x.lt(min), min, x);
    F4::select(max.lt(x), max, x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::rng::Rng;

    #[test]
    fn moving_all_at_once_is_moving_each_alone() {
        let bounds = Bounds {
            min: Vec2::new(2.5, 2.5),
            max: Vec2::new(597.5, 597.5),
        };
        let mut rng = Rng::new(21);
        for (count, max_turn) in [(7, 0.5), (20, PI), (5, 3.0 * PI)] {
            let mut all = Agents::default();
            for _ in 0..count {
                // Some against the walls, so that the clamp acts.
                let p = Vec2::new(rng.uniform(-5.0, 605.0), rng.uniform(-5.0, 605.0));
                all.push(p, rng.uniform(-PI, PI));
            }
            let motions: Vec<(f64, f64)> = (0..count)
                .map(|_| (rng.uniform(-max_turn, max_turn), rng.uniform(-2.0, 2.0)))
                .collect();
            let mut each = all.clone();
            all.turn_and_move_all(|i| motions[i], &bounds);
            for (i, &(turn, distance)) in motions.iter().enumerate() {
                each.turn_and_move(i, turn, distance, &bounds);
            }
            // Debug prints every f64 exactly (and −0 apart from 0): the same bits.
            assert_eq!(
                format!("{all:?}"),
                format!("{each:?}"),
                "{count} agents, turns up to {max_turn}"
            );
        }
    }
}

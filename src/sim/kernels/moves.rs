//! Agents' moves four at a time (`F4` lanes): the motion rule of docs/MODEL.md §1 and §5
//! (turn, then go along the new heading, the disc kept inside the walls) in straight-line
//! arithmetic, to the last bit what the one-agent rule (`Pose::turned_and_moved`) gives
//! each agent alone; `Agents::turn_and_move_all` (in `world`), which calls it, is tested
//! against that twin.

use super::lanes::{F4, LANES, Real, lane_items};
use super::math::{sin_cos_near, wrap_near};
use super::vec2::Vec2;

/// Every agent i turned by `motion(i).0` and moved `motion(i).1` along its new heading,
/// the disc kept within `min` and `max`, four agents at a time in lanes, in straight-line
/// arithmetic and selects with no call and no branch, so that the polynomials' chains of
/// dependent operations of four agents overlap. Every heading turned must lie within
/// (−3π, 3π] (a turn and a half), where `wrap_near` and `sin_cos_near` hold.
#[inline(always)]
pub fn turn_and_move_near(
    position: &mut [Vec2],
    heading: &mut [f64],
    direction: &mut [Vec2],
    motion: impl Fn(usize) -> (f64, f64),
    min: Vec2,
    max: Vec2,
) {
    let n = position.len();
    let (heading, direction) = (&mut heading[..n], &mut direction[..n]);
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
        let (x, y) = (clamp(x, min.x, max.x), clamp(y, min.y, max.y));
        for l in 0..LANES.min(n - first) {
            position[first + l] = Vec2::new(x.0[l], y.0[l]);
            heading[first + l] = h.0[l];
            direction[first + l] = Vec2::new(cos.0[l], sin.0[l]);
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

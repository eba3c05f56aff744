//! Plane geometry in the arena's frame: x right, y down, so a positive angle turns
//! clockwise on screen. Angles are radians here; files and reports speak degrees. The
//! plain vector `Vec2` is the kernels' own type (`kernels::vec2`), which the model uses as
//! its points and directions.

pub use super::kernels::vec2::Vec2;

use super::kernels::math::{atan2, wrap_near};
use std::f64::consts::{PI, TAU};

/// An angle brought into (−π, π], the range every relative angle of the model is reported in.
pub fn wrap_angle(angle: f64) -> f64 {
    // Sums of two wrapped angles, the common case, need no division.
    if angle > -3.0 * PI && angle <= 3.0 * PI {
        wrap_near(angle)
    } else {
        let r = angle.rem_euclid(TAU);
        if r > PI { r - TAU } else { r }
    }
}

/// The angle of `target` seen from a body heading along the unit vector `heading`:
/// in (−π, π], positive to the right (clockwise); 0 for a target at the body's centre.
pub fn bearing(heading: Vec2, target: Vec2) -> f64 {
    let a = atan2(heading.cross(target), heading.dot(target));
    if a == -PI { PI } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_lands_in_half_open_range() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(-TAU - 0.25) + 0.25).abs() < 1e-12);
    }

    #[test]
    fn bearing_is_positive_clockwise_on_screen() {
        let east = Vec2::new(1.0, 0.0);
        // +y is down on screen, so a target below is on the right.
        assert!((bearing(east, Vec2::new(0.0, 1.0)) - PI / 2.0).abs() < 1e-12);
        assert!((bearing(east, Vec2::new(0.0, -1.0)) + PI / 2.0).abs() < 1e-12);
        assert_eq!(bearing(east, Vec2::new(-1.0, 0.0)), PI);
        assert_eq!(bearing(east, Vec2::new(-1.0, -0.0)), PI);
    }
}

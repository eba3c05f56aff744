//! Plane geometry in the arena's frame: x right, y down, so a positive angle turns
//! clockwise on screen. Angles are radians here; files and reports speak degrees.

use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};
use std::ops::{Add, AddAssign, Mul, Sub};

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    pub x: f64,
    pub y: f64,
}

impl Vec2 {
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }

    /// The unit vector of a heading.
    pub fn from_angle(angle: f64) -> Self {
        let (sin, cos) = angle.sin_cos();
        Vec2 { x: cos, y: sin }
    }

    pub fn dot(self, other: Vec2) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// Positive when `other` lies clockwise (on screen) of `self`.
    pub fn cross(self, other: Vec2) -> f64 {
        self.x * other.y - self.y * other.x
    }

    pub fn length_squared(self) -> f64 {
        self.dot(self)
    }

    pub fn length(self) -> f64 {
        self.length_squared().sqrt()
    }

    /// This vector turned by the angle whose cosine and sine are given.
    pub fn rotated(self, cos: f64, sin: f64) -> Vec2 {
        Vec2 {
            x: self.x * cos - self.y * sin,
            y: self.x * sin + self.y * cos,
        }
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}

impl AddAssign for Vec2 {
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}

impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}

impl Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, s: f64) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}

/// An angle brought into (−π, π], the range every relative angle of the model is reported in.
pub fn wrap_angle(angle: f64) -> f64 {
    // Sums of two wrapped angles, the common case, need no division.
    let r = if angle > -3.0 * PI && angle <= 3.0 * PI {
        if angle > PI {
            angle - TAU
        } else if angle <= -PI {
            angle + TAU
        } else {
            angle
        }
    } else {
        angle.rem_euclid(TAU)
    };
    if r > PI { r - TAU } else { r }
}

/// The angle of `target` seen from a body heading along the unit vector `heading`:
/// in (−π, π], positive to the right (clockwise).
pub fn bearing(heading: Vec2, target: Vec2) -> f64 {
    let a = heading.cross(target).atan2(heading.dot(target));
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

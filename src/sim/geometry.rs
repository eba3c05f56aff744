//! Plane geometry in the arena's frame: x right, y down, so a positive angle turns
//! clockwise on screen. Angles are radians here; files and reports speak degrees.

use super::kernels::lanes::Real;
use super::kernels::math::{atan2, sin_cos};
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
        let (sin, cos) = sin_cos(angle);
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
    if angle > -3.0 * PI && angle <= 3.0 * PI {
        wrap_near(angle)
    } else {
        let r = angle.rem_euclid(TAU);
        if r > PI { r - TAU } else { r }
    }
}

/// `wrap_angle` of an angle within (−3π, 3π] (of each lane): at most one turn to undo.
#[inline(always)]
pub fn wrap_near<T: Real>(angle: T) -> T {
    let (pi, tau) = (T::splat(PI), T::splat(TAU));
    let above = pi.lt(angle);
    let below = !(-pi).lt(angle);
    let r = T::select(above, angle - tau, T::select(below, angle + tau, angle));
    // Rounding can leave 3π − 2π a hair above π.
    T::select(pi.lt(r), r - tau, r)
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

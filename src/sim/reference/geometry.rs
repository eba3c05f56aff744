//! Plane geometry the plain way: angles brought into range, the angle between two
//! directions, and where the pen is. Shared by every other file of the reference.

use crate::sim::Scene;
use crate::sim::geometry::Vec2;
use std::f64::consts::{PI, TAU};

/// The centre of the pen.
pub(super) fn pen_centre(scene: &Scene) -> Vec2 {
    Vec2::new(scene.pen.x, scene.pen.y)
}

/// The distance from `p` to the pen's edge; 0 inside the pen.
pub fn pen_edge_distance(scene: &Scene, p: Vec2) -> f64 {
    ((p - pen_centre(scene)).length() - scene.pen.radius).max(0.0)
}

/// The angle that turns `from` towards `to`, in (−π, π], positive clockwise on screen.
pub(super) fn signed_angle(from: Vec2, to: Vec2) -> f64 {
    let a = from.cross(to).atan2(from.dot(to));
    if a == -PI { PI } else { a }
}

/// The unit vector of an angle.
pub(super) fn unit(angle: f64) -> Vec2 {
    Vec2::new(angle.cos(), angle.sin())
}

/// An angle brought into (−π, π].
pub fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(TAU);
    if a > PI { a - TAU } else { a }
}

/// An angle in degrees brought into (−180°, 180°].
pub(super) fn wrap_deg(angle: f64) -> f64 {
    let a = angle.rem_euclid(360.0);
    if a > 180.0 { a - 360.0 } else { a }
}

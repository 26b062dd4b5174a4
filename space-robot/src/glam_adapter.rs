//! The one place where nalgebra (our kinematics) meets glam (parry's and rapier's math types).

use crate::math::{Real, Vec2};
use parry2d_f64::math::{Pose, Vector};

/// nalgebra → glam vector.
#[inline]
pub fn to_glam(v: Vec2) -> Vector {
    Vector::new(v.x, v.y)
}

/// glam → nalgebra vector.
#[inline]
pub fn from_glam(v: Vector) -> Vec2 {
    Vec2::new(v.x, v.y)
}

/// The pose of a body whose centre is at `center` and angle `angle` (rad).
#[inline]
pub fn pose(center: Vec2, angle: Real) -> Pose {
    Pose::new(to_glam(center), angle)
}

/// (centre, angle) of a glam pose.
#[inline]
pub fn from_pose(p: &Pose) -> (Vec2, Real) {
    (from_glam(p.translation), p.rotation.angle())
}

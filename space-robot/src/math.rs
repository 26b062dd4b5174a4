//! The one place for the float type and the vector types used by every model.
//!
//! Kinematics and dynamics use nalgebra; parry and rapier use glam. The two meet only in
//! [`crate::glam_adapter`].

/// The scalar type of every computation.
pub type Real = f64;
/// A planar vector (m, m/s, N …).
pub type Vec2 = nalgebra::Vector2<Real>;
/// A 2×2 matrix (Jacobians of the two-joint arm).
pub type Mat2 = nalgebra::Matrix2<Real>;

/// `ẑ × v` for a planar vector: the velocity of a point at offset `v` on a body that turns
/// at unit rate.
///
/// ```
/// use space_robot::math::{perp, Vec2};
/// assert_eq!(perp(Vec2::new(1.0, 0.0)), Vec2::new(0.0, 1.0));
/// ```
#[inline]
pub fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// The planar cross product `a × b` (its z component).
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

/// The unit vector at angle `psi` (rad) from +x.
#[inline]
pub fn unit(psi: Real) -> Vec2 {
    Vec2::new(psi.cos(), psi.sin())
}

/// Rotates `v` by `angle` (rad).
#[inline]
pub fn rotate(v: Vec2, angle: Real) -> Vec2 {
    rotate_by(v, angle.sin_cos())
}

/// Rotates `v` by the angle whose `(sin, cos)` is given: [`rotate`] for an angle used twice.
#[inline]
pub fn rotate_by(v: Vec2, (s, c): (Real, Real)) -> Vec2 {
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

//! The paper's pseudo-distance (eq. 28): d = (x − x_c)² + (y − y_c)² − a², in m².
//! Positive is clear, zero touches the barrier circle, negative is a "serious collision".
//!
//! ```
//! use space_robot::{obstacles::pseudo_distance::at_point, math::Vec2};
//! assert_eq!(at_point(Vec2::new(1.0, 0.0), Vec2::zeros(), 0.5), 0.75);
//! ```

use super::obstacle::Obstacle;
use crate::math::{Real, Vec2};
use crate::robot::Kinematics;

/// Pseudo-distance of point `p` to a barrier of centre `c` and radius `a`, m².
#[inline]
pub fn at_point(p: Vec2, c: Vec2, a: Real) -> Real {
    (p - c).norm_squared() - a * a
}

/// The point of segment [p, q] closest to c.
pub fn closest_on_segment(p: Vec2, q: Vec2, c: Vec2) -> Vec2 {
    let d = q - p;
    let len2 = d.norm_squared();
    if len2 == 0.0 {
        return p;
    }
    p + ((c - p).dot(&d) / len2).clamp(0.0, 1.0) * d
}

/// Least pseudo-distance over the joint points j1..jn and the tip to the obstacle's
/// barrier at time t, m².
pub fn at_joints(kin: &Kinematics, obstacle: &Obstacle, t: Real) -> Real {
    let c = obstacle.center_at(t);
    kin.points.iter().map(|&p| at_point(p, c, obstacle.barrier_radius)).fold(Real::INFINITY, Real::min)
}

/// Pseudo-distance of one joint point (1-based j, or n + 1 for the tip) at time t, m².
pub fn at_joint(kin: &Kinematics, j: usize, obstacle: &Obstacle, t: Real) -> Real {
    at_point(kin.points[j - 1], obstacle.center_at(t), obstacle.barrier_radius)
}

/// Least pseudo-distance along the arm at time t: the closest point of any link
/// centreline (links 1..n) to the barrier centre, m².
pub fn along_arm(kin: &Kinematics, obstacle: &Obstacle, t: Real) -> Real {
    let c = obstacle.center_at(t);
    kin.points
        .windows(2)
        .map(|w| closest_on_segment(w[0], w[1], c))
        .map(|p| at_point(p, c, obstacle.barrier_radius))
        .fold(Real::INFINITY, Real::min)
}

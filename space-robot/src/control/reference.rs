//! The reference tip path: a cubic Bézier travelled in `travel_time` (paper eq. 35–38).
//!
//! ```
//! use space_robot::{control::Bezier3, math::Vec2};
//! let b = Bezier3::new([Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(3.0, 0.0)], 3.0);
//! assert!((b.position(1.5) - Vec2::new(1.5, 0.0)).norm() < 1e-12);
//! assert!((b.velocity(1.5) - Vec2::new(1.0, 0.0)).norm() < 1e-12);
//! ```

use crate::math::{Real, Vec2};

/// Cubic Bézier reference; before 0 it holds the first point, after `travel_time` the last,
/// both with zero velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bezier3 {
    /// Control points, m.
    pub points: [Vec2; 4],
    /// Travel time t_f, s.
    pub travel_time: Real,
}

impl Bezier3 {
    /// A path through `points` in `travel_time` seconds.
    pub fn new(points: [Vec2; 4], travel_time: Real) -> Self {
        Self { points, travel_time }
    }

    fn param(&self, t: Real) -> Option<Real> {
        let s = t / self.travel_time;
        (0.0..=1.0).contains(&s).then_some(s)
    }

    /// Reference position at time t, m (eq. 35–36).
    pub fn position(&self, t: Real) -> Vec2 {
        let [p0, p1, p2, p3] = self.points;
        match self.param(t) {
            Some(s) => {
                let r = 1.0 - s;
                r * r * r * p0 + 3.0 * r * r * s * p1 + 3.0 * r * s * s * p2 + s * s * s * p3
            }
            None if t < 0.0 => p0,
            None => p3,
        }
    }

    /// Reference velocity at time t, m/s (eq. 37–38).
    pub fn velocity(&self, t: Real) -> Vec2 {
        let [p0, p1, p2, p3] = self.points;
        match self.param(t) {
            Some(s) => {
                let r = 1.0 - s;
                (3.0 * r * r * (p1 - p0) + 6.0 * r * s * (p2 - p1) + 3.0 * s * s * (p3 - p2)) / self.travel_time
            }
            None => Vec2::zeros(),
        }
    }
}

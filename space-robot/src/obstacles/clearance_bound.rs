//! Cheap lower bounds on the signed clearances of [`Shapes`]: the gap between shapes that
//! hold the two (each body's bounding circle; a link's capsule of radius half its width
//! around its centreline; an obstacle's bounding circle), less a rounding margin. A query
//! that only needs to know that a clearance is above some value skips the exact distance
//! when the bound already is.
//!
//! They bound the signed clearance when the shapes overlap too: moving one convex hull away
//! from the other along the line of their closest points by s widens their gap by at least
//! s, so the overlap's depth is at most the hulls'.

use super::clearance::Shapes;
use super::pseudo_distance::closest_on_segment;
use crate::math::{Real, Vec2};
use crate::robot::Kinematics;

impl Shapes {
    /// A lower bound on [`Shapes::body_clearance`] of body k and obstacle i, whose centre
    /// is at `center`, m.
    pub fn body_clearance_bound(&self, kin: &Kinematics, k: usize, i: usize, center: Vec2) -> Real {
        let c = kin.body_pose(k).0;
        let mut body = (c - center).norm() - self.body_radii[k];
        if k > 0 {
            let axis = closest_on_segment(kin.points[k - 1], kin.points[k], center);
            body = body.max((axis - center).norm() - self.bodies[k].half_extents.y);
        }
        body - self.obstacle_radii[i] - margin(c, center)
    }

    /// A lower bound on [`Shapes::body_body_clearance`] of bodies a < b (b a link), m.
    pub fn body_body_clearance_bound(&self, kin: &Kinematics, a: usize, b: usize) -> Real {
        let (ca, cb) = (kin.body_pose(a).0, kin.body_pose(b).0);
        let circles = (ca - cb).norm() - self.body_radii[a] - self.body_radii[b];
        let (p, q) = (kin.points[b - 1], kin.points[b]);
        let half_b = self.bodies[b].half_extents.y;
        let axes = if a == 0 {
            (closest_on_segment(p, q, ca) - ca).norm() - self.body_radii[0] - half_b
        } else {
            segment_distance(kin.points[a - 1], kin.points[a], p, q) - self.bodies[a].half_extents.y - half_b
        };
        circles.max(axes) - margin(ca, cb)
    }
}

/// What a bound gives up for rounding, m: a nanometre, and a little more far from the
/// origin (a thousand times the rounding of a few operations on coordinates that large).
fn margin(a: Vec2, b: Vec2) -> Real {
    1e-9 + 1e-13 * (a.norm() + b.norm())
}

/// Distance between segments pq and rs; −∞ when they cross, touch or are collinear (two
/// crossing capsules can overlap by far more than their radii, so their gap bounds nothing).
fn segment_distance(p: Vec2, q: Vec2, r: Vec2, s: Vec2) -> Real {
    let side = |a: Vec2, b: Vec2, c: Vec2| (b - a).perp(&(c - a));
    if side(r, s, p) * side(r, s, q) <= 0.0 && side(p, q, r) * side(p, q, s) <= 0.0 {
        return Real::NEG_INFINITY;
    }
    let to = |c: Vec2, a: Vec2, b: Vec2| (closest_on_segment(a, b, c) - c).norm();
    to(p, r, s).min(to(q, r, s)).min(to(r, p, q)).min(to(s, p, q))
}

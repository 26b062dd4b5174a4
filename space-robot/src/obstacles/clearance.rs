//! Exact collision shapes (model.md §1, §5) and the signed clearance between them, with parry.
//!
//! Signed clearance: the gap when two shapes are apart, minus the penetration depth when
//! they overlap, zero when they touch.
//!
//! ```
//! use space_robot::{obstacles::Shapes, robot::Kinematics, robot::Robot, scenario::Scenario};
//! let s = Scenario::paper();
//! let robot = Robot::from_scenario(&s);
//! let shapes = Shapes::new(&robot, &space_robot::obstacles::Obstacle::all(&s));
//! let mut kin = Kinematics::new(robot.n);
//! kin.update(&robot, robot.initial_base, robot.initial_phi, &robot.initial_q);
//! assert!(shapes.robot_clearance(&kin, 0, 0.0) > 0.0);   // the arm starts clear of the hexagon
//! ```

use parry2d_f64::math::Pose;
use parry2d_f64::query;
use parry2d_f64::shape::{ConvexPolygon, Cuboid, Shape};

use super::obstacle::Motion;
use super::obstacle::Obstacle;
use crate::glam_adapter::{pose, to_glam};
use crate::math::{Real, Vec2};
use crate::robot::Kinematics;
use crate::robot::Robot;

/// The robot's bodies and the obstacles as parry shapes. Read-only.
#[derive(Debug, Clone)]
pub struct Shapes {
    /// Body 0 is the base square, bodies 1..=n the link rectangles; each centred on its CM.
    pub bodies: Vec<Cuboid>,
    /// Obstacle polygons, in their own frame (centre at the origin).
    pub obstacles: Vec<ConvexPolygon>,
    /// How each obstacle moves (its pose at a time).
    pub obstacle_motions: Vec<Motion>,
    /// Radius of each body's bounding circle about its CM, m.
    pub body_radii: Vec<Real>,
    /// Radius of each obstacle's bounding circle about its centre, m.
    pub obstacle_radii: Vec<Real>,
}

impl Shapes {
    /// Shapes of a robot and its obstacles (vertices counter-clockwise and convex, as
    /// scenario validation guarantees).
    pub fn new(robot: &Robot, obstacles: &[Obstacle]) -> Self {
        let mut bodies = vec![Cuboid::new(to_glam(Vec2::new(robot.base_size[0], robot.base_size[1]) / 2.0))];
        bodies.extend(robot.length.iter().map(|&l| Cuboid::new(to_glam(Vec2::new(l / 2.0, robot.link_width / 2.0)))));
        Self {
            body_radii: bodies.iter().map(|b| b.half_extents.length()).collect(),
            bodies,
            obstacles: obstacles.iter().map(|o| o.shape.clone()).collect(),
            obstacle_motions: obstacles.iter().map(|o| o.motion.clone()).collect(),
            obstacle_radii: obstacles.iter().map(Obstacle::radius).collect(),
        }
    }

    /// Pose of body k at `kin`.
    pub fn body_pose(&self, kin: &Kinematics, k: usize) -> Pose {
        let (c, a) = kin.body_pose(k);
        pose(c, a)
    }

    /// Pose of obstacle i at time t.
    pub fn obstacle_pose(&self, i: usize, t: Real) -> Pose {
        self.obstacle_motions[i].pose_at(t)
    }

    /// Signed clearance between body k and obstacle i at time t, m.
    pub fn body_clearance(&self, kin: &Kinematics, k: usize, i: usize, t: Real) -> Real {
        self.posed_body_clearance(&self.body_pose(kin, k), k, &self.obstacle_pose(i, t), i)
    }

    /// [`Shapes::body_clearance`] with the poses given (body k at `body`, obstacle i at
    /// `obstacle`), for callers that query one pose many times, m.
    pub fn posed_body_clearance(&self, body: &Pose, k: usize, obstacle: &Pose, i: usize) -> Real {
        let gap = query::details::distance_support_map_support_map(&body.inv_mul(obstacle), &self.bodies[k], &self.obstacles[i]);
        if gap > 0.0 { gap } else { penetration(body, &self.bodies[k], obstacle, &self.obstacles[i]) }
    }

    /// Signed clearance between bodies k1 and k2 at their poses `p1` and `p2`, m.
    pub fn posed_body_body_clearance(&self, p1: &Pose, k1: usize, p2: &Pose, k2: usize) -> Real {
        let gap = query::details::distance_cuboid_cuboid(&p1.inv_mul(p2), &self.bodies[k1], &self.bodies[k2]);
        if gap > 0.0 { gap } else { penetration(p1, &self.bodies[k1], p2, &self.bodies[k2]) }
    }

    /// Least signed clearance over every body (base and links) to obstacle i at time t, m.
    ///
    /// The gap between two shapes is at least the gap between shapes that hold them: the
    /// obstacle's bounding circle and, for a body, its bounding circle or (a link) the
    /// capsule around its centreline of radius half its width, whichever bound is larger
    /// ([`Shapes::body_clearance_bound`]).
    /// The body with the least bound is queried first, and any other whose bound is not
    /// below the least clearance found is skipped. The result is the exact least clearance,
    /// the same value as querying every body.
    pub fn robot_clearance(&self, kin: &Kinematics, i: usize, t: Real) -> Real {
        let center = self.obstacle_motions[i].center_at(t);
        let bound = |k: usize| self.body_clearance_bound(kin, k, i, center);
        // The bounds on the stack for up to 32 bodies.
        let (mut stack, mut heap) = ([0.0; 32], Vec::new());
        let bounds: &mut [Real] = if self.bodies.len() <= stack.len() {
            &mut stack[..self.bodies.len()]
        } else {
            heap.resize(self.bodies.len(), 0.0);
            &mut heap
        };
        bounds.iter_mut().enumerate().for_each(|(k, b)| *b = bound(k));
        let nearest = (0..bounds.len()).min_by(|&a, &b| bounds[a].total_cmp(&bounds[b])).unwrap_or(0);
        let mut least = self.body_clearance(kin, nearest, i, t);
        for k in (0..bounds.len()).filter(|&k| k != nearest) {
            if bounds[k] < least {
                least = least.min(self.body_clearance(kin, k, i, t));
            }
        }
        least
    }

    /// Signed clearance between two robot bodies, m.
    pub fn body_body_clearance(&self, kin: &Kinematics, k1: usize, k2: usize) -> Real {
        self.posed_body_body_clearance(&self.body_pose(kin, k1), k1, &self.body_pose(kin, k2), k2)
    }
}

/// Signed distance between two convex shapes: the gap when apart, minus the penetration
/// depth when overlapping, m. The [`Shapes`] queries call the same parry functions as
/// `query::distance` would pick for a cuboid and a polygon or two cuboids, without its
/// dispatch.
pub fn signed_distance(pos1: &Pose, g1: &dyn Shape, pos2: &Pose, g2: &dyn Shape) -> Real {
    let gap = query::distance(pos1, g1, pos2, g2).expect("convex shape pairs are supported").distance;
    if gap > 0.0 { gap } else { penetration(pos1, g1, pos2, g2) }
}

/// Minus the penetration depth of two convex shapes that touch or overlap (0 when they
/// only touch), m.
fn penetration(pos1: &Pose, g1: &dyn Shape, pos2: &Pose, g2: &dyn Shape) -> Real {
    match query::contact(pos1, g1, pos2, g2, 0.0) {
        Ok(Some(c)) => c.dist.min(0.0),
        _ => 0.0,
    }
}

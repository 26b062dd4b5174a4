//! Obstacles: a convex polygon and the paper's barrier circle (model.md §5), static or
//! moving; [`Motion::pose_at`] is the one source of an obstacle's pose at a time.

use parry2d_f64::math::Pose;
use parry2d_f64::shape::ConvexPolygon;

use crate::glam_adapter::{pose, to_glam};
use crate::math::{Real, Vec2, rotate, unit};
use crate::memory::OutOfMemory;
use crate::scenario::{MotionParams, ObstacleParams, Scenario};

/// The path of an obstacle's centre.
#[derive(Debug, Clone, PartialEq)]
pub enum Path {
    /// At the start position at every time.
    Static,
    /// start + v t; v in m/s.
    Linear {
        /// m/s.
        velocity: Vec2,
    },
    /// Rotation of the start position about `pivot` at `rate` rad/s (counter-clockwise > 0).
    Orbit {
        /// m.
        pivot: Vec2,
        /// rad/s.
        rate: Real,
    },
    /// Piecewise linear through (0, start) and the knots, held after the last.
    Waypoints {
        /// s, strictly increasing, the first > 0.
        times: Vec<Real>,
        /// m, one per time.
        points: Vec<Vec2>,
    },
}

/// How an obstacle moves: its centre's path and the rotation of its shape. Read-only.
///
/// ```
/// use space_robot::{math::Vec2, obstacles::{Motion, Path}};
/// let m = Motion { start: Vec2::new(1.0, 0.0), path: Path::Linear { velocity: Vec2::new(0.0, 0.5) }, rotation_rate: 0.0 };
/// assert_eq!(m.center_at(2.0), Vec2::new(1.0, 1.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Centre at t = 0, m.
    pub start: Vec2,
    /// The centre's path.
    pub path: Path,
    /// Rotation rate of the shape about its centre, rad/s (counter-clockwise > 0).
    pub rotation_rate: Real,
}

impl Motion {
    /// The motion of one scenario entry (`rotation_rate` there in deg/s).
    pub fn from_params(p: &ObstacleParams) -> Self {
        let start = Vec2::new(p.center[0], p.center[1]);
        let path = match &p.motion {
            None => Path::Static,
            Some(MotionParams::Linear { velocity }) => Path::Linear { velocity: Vec2::new(velocity[0], velocity[1]) },
            Some(MotionParams::Orbit { center, period }) => {
                Path::Orbit { pivot: Vec2::new(center[0], center[1]), rate: std::f64::consts::TAU / period }
            }
            Some(MotionParams::Waypoints { times, points }) => {
                Path::Waypoints { times: times.clone(), points: points.iter().map(|q| Vec2::new(q[0], q[1])).collect() }
            }
        };
        Self { start, path, rotation_rate: p.rotation_rate.unwrap_or(0.0).to_radians() }
    }

    /// Whether the obstacle never moves nor turns.
    pub fn is_static(&self) -> bool {
        self.path == Path::Static && self.rotation_rate == 0.0
    }

    /// Centre at time t, m.
    pub fn center_at(&self, t: Real) -> Vec2 {
        match &self.path {
            Path::Static => self.start,
            Path::Linear { velocity } => self.start + velocity * t,
            Path::Orbit { pivot, rate } => pivot + rotate(self.start - pivot, rate * t),
            Path::Waypoints { times, points } => {
                // The segment [k-1, k] holding t, knot 0 being (0, start).
                let k = times.partition_point(|&x| x <= t);
                if k == times.len() {
                    return points[k - 1];
                }
                let (t0, p0) = if k == 0 { (0.0, self.start) } else { (times[k - 1], points[k - 1]) };
                let s = ((t - t0) / (times[k] - t0)).clamp(0.0, 1.0);
                p0 + s * (points[k] - p0)
            }
        }
    }

    /// Angle of the shape at time t, rad.
    pub fn angle_at(&self, t: Real) -> Real {
        self.rotation_rate * t
    }

    /// Pose of the shape (its frame: centre at the origin) at time t.
    pub fn pose_at(&self, t: Real) -> Pose {
        pose(self.center_at(t), self.angle_at(t))
    }

    /// Bound on the speed of any point within `radius` of the centre, at any time, m/s.
    pub fn max_point_speed(&self, radius: Real) -> Real {
        let centre = match &self.path {
            Path::Static => 0.0,
            Path::Linear { velocity } => velocity.norm(),
            Path::Orbit { pivot, rate } => rate.abs() * (self.start - pivot).norm(),
            Path::Waypoints { times, points } => {
                let mut prev = (0.0, self.start);
                let mut top: Real = 0.0;
                for (&t, &p) in times.iter().zip(points) {
                    top = top.max((p - prev.1).norm() / (t - prev.0));
                    prev = (t, p);
                }
                top
            }
        };
        centre + self.rotation_rate.abs() * radius
    }
}

/// One obstacle. Read-only.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// Name from the scenario.
    pub name: String,
    /// Centre, m.
    pub center: Vec2,
    /// Barrier radius a, m.
    pub barrier_radius: Real,
    /// Vertices relative to the centre at angle 0, counter-clockwise, m.
    pub vertices: Vec<Vec2>,
    /// The exact shape in the obstacle's frame (centre at the origin): the one shape every
    /// model, the clearance columns and the audit use.
    pub shape: ConvexPolygon,
    /// How it moves ([`Motion::is_static`] for the paper's obstacles).
    pub motion: Motion,
}

impl Obstacle {
    /// The obstacle of one scenario entry, or why its shape cannot be built.
    pub fn from_params(p: &ObstacleParams) -> Result<Self, ShapeError> {
        let vertices = match (&p.polygon, &p.vertices) {
            (Some(poly), _) => try_regular_polygon(poly.sides, poly.side, poly.rotation.to_radians())
                .map_err(|e| OutOfMemory { what: format!("obstacle {:?}: polygon.sides = {}", p.name, poly.sides), ..e })?,
            (None, Some(v)) => v.iter().map(|v| Vec2::new(v[0], v[1])).collect(),
            (None, None) => return Err(ShapeError::Refused("has neither polygon nor vertices")),
        };
        let mut glam_vertices = crate::memory::vec_with_capacity(vertices.len(), || format!("obstacle {:?}: its shape", p.name))?;
        glam_vertices.extend(vertices.iter().map(|&v| to_glam(v)));
        let shape = ConvexPolygon::from_convex_polyline_unmodified(glam_vertices)
            .ok_or(ShapeError::Refused("the vertices do not form a convex polygon that the collision library accepts"))?;
        Ok(Self {
            name: p.name.clone(),
            center: Vec2::new(p.center[0], p.center[1]),
            barrier_radius: p.barrier_radius,
            vertices,
            shape,
            motion: Motion::from_params(p),
        })
    }

    /// Every obstacle of a validated scenario, in order.
    pub fn all(s: &Scenario) -> Vec<Self> {
        s.obstacles.iter().map(|p| Self::from_params(p).expect("validation builds every obstacle shape")).collect()
    }

    /// Vertices in world coordinates at t = 0, m.
    pub fn world_vertices(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.world_vertices_at(0.0)
    }

    /// Vertices in world coordinates at time t, m.
    pub fn world_vertices_at(&self, t: Real) -> impl Iterator<Item = Vec2> + '_ {
        let (c, a) = (self.motion.center_at(t), self.motion.angle_at(t));
        self.vertices.iter().map(move |&v| c + rotate(v, a))
    }

    /// Centre at time t, m.
    pub fn center_at(&self, t: Real) -> Vec2 {
        self.motion.center_at(t)
    }

    /// Pose of the exact shape at time t (see [`Motion::pose_at`]).
    pub fn pose_at(&self, t: Real) -> Pose {
        self.motion.pose_at(t)
    }

    /// Radius of the bounding circle about the centre, m.
    pub fn radius(&self) -> Real {
        self.vertices.iter().map(|v| v.norm()).fold(0.0, Real::max)
    }
}

/// Vertices of a regular polygon of `sides` sides of length `side`, the first at angle
/// `rotation` (rad) from +x, counter-clockwise, centred on the origin.
///
/// ```
/// let hex = space_robot::obstacles::regular_polygon(6, 0.2, 0.0);
/// assert!((hex[0] - nalgebra::Vector2::new(0.2, 0.0)).norm() < 1e-15);
/// ```
pub fn regular_polygon(sides: usize, side: Real, rotation: Real) -> Vec<Vec2> {
    try_regular_polygon(sides, side, rotation).expect("memory for the polygon's vertices")
}

/// [`regular_polygon`], failing instead of aborting when its vertices cannot be allocated.
pub fn try_regular_polygon(sides: usize, side: Real, rotation: Real) -> Result<Vec<Vec2>, OutOfMemory> {
    let n = sides as Real;
    let circumradius = side / (2.0 * (std::f64::consts::PI / n).sin());
    let mut v = crate::memory::vec_with_capacity(sides, || format!("a polygon of {sides} sides"))?;
    v.extend((0..sides).map(|k| circumradius * unit(rotation + 2.0 * std::f64::consts::PI * k as Real / n)));
    Ok(v)
}

/// Why an obstacle's shape cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    /// The shape is not one the collision library takes. Bad input.
    #[error("{0}")]
    Refused(&'static str),
    /// Its vertices cannot be allocated. A runtime failure.
    #[error(transparent)]
    Memory(#[from] OutOfMemory),
}

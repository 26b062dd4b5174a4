//! Static obstacles: a convex polygon and the paper's barrier circle (model.md §5).

use parry2d_f64::shape::ConvexPolygon;

use crate::glam_adapter::to_glam;
use crate::math::{Real, Vec2, unit};
use crate::scenario::{ObstacleParams, Scenario};

/// One static obstacle. Read-only.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// Name from the scenario.
    pub name: String,
    /// Centre, m.
    pub center: Vec2,
    /// Barrier radius a, m.
    pub barrier_radius: Real,
    /// Vertices relative to the centre, counter-clockwise, m.
    pub vertices: Vec<Vec2>,
    /// The exact shape in the obstacle's frame (centre at the origin): the one shape every
    /// model, the clearance columns and the audit use.
    pub shape: ConvexPolygon,
}

impl Obstacle {
    /// The obstacle of one scenario entry, or why its shape cannot be built.
    pub fn from_params(p: &ObstacleParams) -> Result<Self, String> {
        let vertices = match (&p.polygon, &p.vertices) {
            (Some(poly), _) => regular_polygon(poly.sides, poly.side, poly.rotation.to_radians()),
            (None, Some(v)) => v.iter().map(|v| Vec2::new(v[0], v[1])).collect(),
            (None, None) => return Err("has neither polygon nor vertices".into()),
        };
        let shape = ConvexPolygon::from_convex_polyline_unmodified(vertices.iter().map(|&v| to_glam(v)).collect())
            .ok_or("the vertices do not form a convex polygon that the collision library accepts")?;
        Ok(Self { name: p.name.clone(), center: Vec2::new(p.center[0], p.center[1]), barrier_radius: p.barrier_radius, vertices, shape })
    }

    /// Every obstacle of a validated scenario, in order.
    pub fn all(s: &Scenario) -> Vec<Self> {
        s.obstacles.iter().map(|p| Self::from_params(p).expect("validation builds every obstacle shape")).collect()
    }

    /// Vertices in world coordinates, m.
    pub fn world_vertices(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.vertices.iter().map(|v| self.center + v)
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
    let n = sides as Real;
    let circumradius = side / (2.0 * (std::f64::consts::PI / n).sin());
    (0..sides).map(|k| circumradius * unit(rotation + 2.0 * std::f64::consts::PI * k as Real / n)).collect()
}

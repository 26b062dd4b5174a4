//! Static obstacles: a convex polygon and the paper's barrier circle (SPEC §5).

use crate::math::{Real, Vec2, unit};
use crate::scenario::{ObstacleParams, Scenario};

/// One static obstacle. Read-only.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Name from the scenario.
    pub name: String,
    /// Centre, m.
    pub center: Vec2,
    /// Barrier radius a, m.
    pub barrier_radius: Real,
    /// Vertices relative to the centre, counter-clockwise, m.
    pub vertices: Vec<Vec2>,
}

impl Obstacle {
    /// The obstacle of one scenario entry (validated: exactly one of polygon / vertices).
    pub fn from_params(p: &ObstacleParams) -> Self {
        let vertices = match (&p.polygon, &p.vertices) {
            (Some(poly), _) => regular_polygon(poly.sides, poly.side, poly.rotation.to_radians()),
            (None, Some(v)) => v.iter().map(|v| Vec2::new(v[0], v[1])).collect(),
            (None, None) => Vec::new(),
        };
        Self { name: p.name.clone(), center: Vec2::new(p.center[0], p.center[1]), barrier_radius: p.barrier_radius, vertices }
    }

    /// Every obstacle of a scenario, in order.
    pub fn all(s: &Scenario) -> Vec<Self> {
        s.obstacles.iter().map(Self::from_params).collect()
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
/// let hex = space_robot::obstacle::regular_polygon(6, 0.2, 0.0);
/// assert!((hex[0] - nalgebra::Vector2::new(0.2, 0.0)).norm() < 1e-15);
/// ```
pub fn regular_polygon(sides: usize, side: Real, rotation: Real) -> Vec<Vec2> {
    let n = sides as Real;
    let circumradius = side / (2.0 * (std::f64::consts::PI / n).sin());
    (0..sides).map(|k| circumradius * unit(rotation + 2.0 * std::f64::consts::PI * k as Real / n)).collect()
}

//! The obstacles and every distance to them: each obstacle's one exact shape ([`Obstacle`]),
//! the paper's barrier ([`pseudo_distance`]) and the exact signed clearance of every body
//! ([`Shapes`]).

mod clearance;
mod clearance_bound;
mod obstacle;
pub mod pseudo_distance;

pub use clearance::{Shapes, signed_distance};
pub use obstacle::{Motion, Obstacle, Path, ShapeError, regular_polygon, try_regular_polygon};

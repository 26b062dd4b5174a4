//! The obstacles as the exported files show them: visual only, never touching the robot
//! (model.md §5: obstacles never act on it), each a body named `obstacle/NAME` at its
//! centre at t = 0, its exact polygon (`space_robot::obstacles::Obstacle`) in the body frame.
//!
//! Certified: the shape and the position at t = 0 are the ones every model and the audit use.
//! Not certified: any motion — a file cannot carry the scenario's motion laws, so a moving
//! obstacle is marked with a description of its motion, and whoever runs the file moves it
//! (MuJoCo: a mocap body; URDF: fixed at its t = 0 pose).

use space_robot::Scenario;
use space_robot::math::Real;
use space_robot::obstacles::{Obstacle, Path};

use crate::export_error::ExportError;
use crate::format_numbers::num;

/// One obstacle of the exported files.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ExportedObstacle {
    /// `obstacle/` and the scenario's name.
    pub body_name: String,
    /// Centre at t = 0, m.
    pub center: [Real; 2],
    /// Vertices relative to the centre at t = 0, counter-clockwise, m.
    pub vertices: Vec<[Real; 2]>,
    /// None for a static obstacle; for a moving one, its motion in words (with no `--`, so
    /// that it can stand in an XML comment).
    pub motion: Option<String>,
}

/// Every obstacle of a checked scenario, in order.
pub(crate) fn describe_obstacles(s: &Scenario) -> Result<Vec<ExportedObstacle>, ExportError> {
    s.obstacles
        .iter()
        .map(|p| {
            let o = Obstacle::from_params(p).map_err(|e| ExportError::Obstacle { name: p.name.clone(), reason: e.to_string() })?;
            if let Some(v) = o.vertices.iter().flat_map(|v| [v.x, v.y]).find(|v| !v.is_finite()) {
                return Err(ExportError::Value { key: format!("obstacle {:?}: a vertex", o.name), value: v, expected: "a finite number" });
            }
            Ok(ExportedObstacle {
                body_name: format!("obstacle/{}", o.name),
                center: [o.center.x, o.center.y],
                vertices: o.vertices.iter().map(|v| [v.x, v.y]).collect(),
                motion: (!o.motion.is_static()).then(|| motion_in_words(&o)),
            })
        })
        .collect()
}

/// The motion of a moving obstacle in words, for the comment beside its body.
fn motion_in_words(o: &Obstacle) -> String {
    let path = match &o.motion.path {
        Path::Static => "its centre stays put".to_string(),
        Path::Linear { velocity } => format!("its centre moves at ({}, {}) m/s", num(velocity.x), num(velocity.y)),
        Path::Orbit { pivot, rate } => format!("its centre orbits ({}, {}) at {} rad/s", num(pivot.x), num(pivot.y), num(*rate)),
        Path::Waypoints { times, .. } => {
            format!("its centre follows {} waypoints up to t = {} s", times.len(), num(times.last().copied().unwrap_or(0.0)))
        }
    };
    format!("{path}, its shape turns at {} rad/s", num(o.motion.rotation_rate))
}

//! Total linear momentum and angular momentum about the system CM: the free-floating
//! robot's conserved quantities (model.md §1, §7).
//!
//! ```
//! use space_robot::{robot::{BodyMotion, SystemMomentum}, math::Vec2};
//! // Two equal bodies moving apart: zero linear momentum, zero angular momentum.
//! let b = [BodyMotion { mass: 1.0, inertia: 0.0, position: Vec2::new(-1.0, 0.0), velocity: Vec2::new(-1.0, 0.0), omega: 0.0 },
//!          BodyMotion { mass: 1.0, inertia: 0.0, position: Vec2::new(1.0, 0.0), velocity: Vec2::new(1.0, 0.0), omega: 0.0 }];
//! let m = SystemMomentum::of_bodies(b.iter().copied());
//! assert_eq!(m.linear, Vec2::zeros());
//! assert_eq!(m.angular, 0.0);
//! ```

use super::geometry::Robot;
use super::kinematics::Kinematics;
use crate::math::{Real, Vec2, cross};

/// Motion of one rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// kg.
    pub mass: Real,
    /// About the body's CM, kg m².
    pub inertia: Real,
    /// CM, m.
    pub position: Vec2,
    /// CM velocity, m/s.
    pub velocity: Vec2,
    /// rad/s.
    pub omega: Real,
}

/// Total momenta of the system.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SystemMomentum {
    /// Σ m v, kg m/s.
    pub linear: Vec2,
    /// Σ (m (r − r_cm) × v + I ω), about the system CM, kg m²/s.
    pub angular: Real,
}

impl SystemMomentum {
    /// The momenta of a set of bodies.
    pub fn of_bodies(bodies: impl Iterator<Item = BodyMotion> + Clone) -> Self {
        let (mut m_tot, mut first) = (0.0, Vec2::zeros());
        for b in bodies.clone() {
            m_tot += b.mass;
            first += b.mass * b.position;
        }
        let cm = first / m_tot;
        let mut out = Self::default();
        for b in bodies {
            out.linear += b.mass * b.velocity;
            out.angular += b.mass * cross(b.position - cm, b.velocity) + b.inertia * b.omega;
        }
        out
    }

    /// The momenta of the rigid robot at `kin` (which must be up to date) moving with base
    /// velocity `v_base`, base rate `omega` and joint rates `qdot`.
    pub fn of_rigid_robot(robot: &Robot, kin: &Kinematics, v_base: Vec2, omega: Real, qdot: &[Real]) -> Self {
        Self::of_bodies((0..=robot.n).map(|k| {
            let (position, _) = kin.body_pose(k);
            let (velocity, w) = kin.body_velocity(k, v_base, omega, qdot);
            BodyMotion { mass: robot.body_mass(k), inertia: robot.body_inertia(k), position, velocity, omega: w }
        }))
    }
}

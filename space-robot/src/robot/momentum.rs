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
use crate::math::{Real, Vec2, cross, perp};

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
    /// velocity `v_base`, base rate `omega` and joint rates `qdot`, in O(n).
    ///
    /// Link k's CM velocity v_base + Σ_{j ≤ k} w_j perp(c_k − p_j) (w_0 = ω about the base
    /// CM p_0, w_j = θ̇_j about joint j) is written W_k perp(c_k) − S_k with the running sums
    /// W_k = Σ w_j (the link's rate) and S_k = Σ w_j perp(p_j).
    pub fn of_rigid_robot(robot: &Robot, kin: &Kinematics, v_base: Vec2, omega: Real, qdot: &[Real]) -> Self {
        let (mut w, mut s) = (omega, omega * perp(kin.base));
        let mut bodies = Vec::with_capacity(robot.n + 1);
        bodies.push(BodyMotion { mass: robot.body_mass(0), inertia: robot.body_inertia(0), position: kin.base, velocity: v_base, omega });
        for k in 1..=robot.n {
            w += qdot[k - 1];
            s += qdot[k - 1] * perp(kin.joint(k));
            let c = kin.link_cm[k - 1];
            bodies.push(BodyMotion {
                mass: robot.body_mass(k),
                inertia: robot.body_inertia(k),
                position: c,
                velocity: v_base + w * perp(c) - s,
                omega: w,
            });
        }
        Self::of_bodies(bodies.into_iter())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The O(n) running sums give the momenta of the per-body velocities
    /// ([`Kinematics::body_velocity`]) on a 24-link arm in motion.
    #[test]
    fn running_sums_equal_per_body_velocities() {
        let s = Scenario::paper_links(24).unwrap();
        let robot = Robot::from_scenario(&s);
        let mut kin = Kinematics::new(robot.n);
        let q: Vec<Real> = (0..robot.n).map(|j| 0.3 * (j as Real * 0.7).sin()).collect();
        let qdot: Vec<Real> = (0..robot.n).map(|j| 0.2 * (j as Real * 1.3).cos()).collect();
        let (base, v_base, omega) = (Vec2::new(0.3, -0.2), Vec2::new(0.01, -0.02), 0.05);
        kin.update(&robot, base, 0.1, &q);
        let fast = SystemMomentum::of_rigid_robot(&robot, &kin, v_base, omega, &qdot);
        let slow = SystemMomentum::of_bodies((0..=robot.n).map(|k| {
            let (velocity, w) = kin.body_velocity(k, v_base, omega, &qdot);
            BodyMotion { mass: robot.body_mass(k), inertia: robot.body_inertia(k), position: kin.body_pose(k).0, velocity, omega: w }
        }));
        // Momenta of order 1 kg m/s: both sums round at ~1e-16 per term over 25 bodies.
        assert!(fast.linear.norm() > 0.1, "the test needs a moving arm");
        assert!((fast.linear - slow.linear).norm() < 1e-13 && (fast.angular - slow.angular).abs() < 1e-13, "{fast:?} vs {slow:?}");
    }
}

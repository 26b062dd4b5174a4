//! The controller of model.md §2, one function both models call.
//!
//! * Tip PID: F = K_P e_p + K_I z + K_D e_v, ż = e_p, with e_p = p_ref − p_tip and
//!   e_v = v_ref − v_tip; the tip is the rigid forward kinematics of the measured base pose
//!   and joint angles (what encoders and a base sensor would give).
//! * Active pair (a, b): [τ_a, τ_b]ᵀ = J_abᵀ F.
//! * Locked joint j: τ_j = K_p,lock (θ_lock,j − θ_j) − K_d,lock θ̇_j.
//!
//! Joint damping b is not the controller's: each model applies it as a physical element.
//!
//! ```
//! use space_robot::{control::{Controller, Measured}, robot::Kinematics,
//!     control::JointModes, robot::Robot, scenario::Scenario, math::Vec2};
//! let s = Scenario::paper();
//! let robot = Robot::from_scenario(&s);
//! let ctrl = Controller::from_scenario(&s);
//! let modes = JointModes::initial([1, 4], &robot.initial_q);
//! let qdot = vec![0.0; robot.n];
//! let m = Measured { base: robot.initial_base, phi: 0.0, v_base: Vec2::zeros(), omega: 0.0,
//!     q: &robot.initial_q, qdot: &qdot };
//! let mut kin = Kinematics::new(robot.n);
//! let mut tau = vec![0.0; robot.n];
//! let out = ctrl.joint_torques(&robot, 0.0, &m, Vec2::zeros(), &modes, &mut kin, &mut tau);
//! assert!(out.tracking_error < 1e-3);   // the paper's start is 0.4 mm off the path
//! assert_eq!(tau[1], 0.0);              // joint 2 is locked at its own angle
//! ```

use super::reference::Bezier3;
use super::schedule::JointModes;
use crate::math::{Real, Vec2};
use crate::robot::Kinematics;
use crate::robot::Robot;
use crate::scenario::{LockGains, Scenario, TipPid};

/// Gains and reference: read-only during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    /// Tip PID gains.
    pub pid: TipPid,
    /// Locked-joint PD gains.
    pub lock: LockGains,
    /// The reference tip path.
    pub reference: Bezier3,
}

/// What the controller measures.
#[derive(Debug, Clone, Copy)]
pub struct Measured<'a> {
    /// Base CM, m.
    pub base: Vec2,
    /// Base angle φ, rad.
    pub phi: Real,
    /// Base CM velocity, m/s.
    pub v_base: Vec2,
    /// Base rate φ̇, rad/s.
    pub omega: Real,
    /// Relative joint angles θ, rad.
    pub q: &'a [Real],
    /// Joint rates θ̇, rad/s.
    pub qdot: &'a [Real],
}

/// What the controller computed besides the torques.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// ż = e_p, the PID integrator's rate, m.
    pub z_dot: Vec2,
    /// Tip force F of the PID, N.
    pub force: Vec2,
    /// Torques on the active pair (τ_a, τ_b), N m.
    pub active_torque: [Real; 2],
    /// The reference position, m.
    pub reference: Vec2,
    /// |e_p|, m.
    pub tracking_error: Real,
}

impl Controller {
    /// Gains and reference of a scenario.
    pub fn from_scenario(s: &Scenario) -> Self {
        let c = &s.trajectory.control_points;
        let p = |i: usize| Vec2::new(c[i][0], c[i][1]);
        Self { pid: s.tip_pid, lock: s.lock, reference: Bezier3::new([p(0), p(1), p(2), p(3)], s.trajectory.travel_time) }
    }

    /// The PD torque that holds a locked joint at `theta_lock`, N m.
    #[inline]
    pub fn lock_torque(&self, theta_lock: Real, q: Real, qdot: Real) -> Real {
        self.lock.kp * (theta_lock - q) - self.lock.kd * qdot
    }

    /// The tip PID and its mapping to the active pair. Reads `kin`, which must hold the
    /// forward kinematics of `m`; allocates nothing.
    pub fn active_torques(&self, t: Real, m: &Measured, z: Vec2, active: [usize; 2], kin: &Kinematics) -> ControlOutput {
        let tip = kin.tip();
        let v_tip = kin.tip_velocity(m.v_base, m.omega, m.qdot);
        let reference = self.reference.position(t);
        let e_p = reference - tip;
        let e_v = self.reference.velocity(t) - v_tip;
        let force = self.pid.kp * e_p + self.pid.ki * z + self.pid.kd * e_v;
        let tau = kin.two_joint_arm(active).jacobian().transpose() * force;
        ControlOutput { z_dot: e_p, force, active_torque: [tau.x, tau.y], reference, tracking_error: e_p.norm() }
    }

    /// Every joint's control torque into `torques` (`torques[j - 1]` for joint j): the
    /// active pair's from the tip PID, the locked ones' from their PD servo. Writes `kin`
    /// (the forward kinematics of `m`) and `torques`; allocates nothing.
    #[allow(clippy::too_many_arguments)]
    pub fn joint_torques(
        &self,
        robot: &Robot,
        t: Real,
        m: &Measured,
        z: Vec2,
        modes: &JointModes,
        kin: &mut Kinematics,
        torques: &mut [Real],
    ) -> ControlOutput {
        kin.update(robot, m.base, m.phi, m.q);
        let out = if modes.has_active() {
            self.active_torques(t, m, z, modes.active, kin)
        } else {
            let reference = self.reference.position(t);
            let e_p = reference - kin.tip();
            ControlOutput { z_dot: e_p, force: Vec2::zeros(), active_torque: [0.0; 2], reference, tracking_error: e_p.norm() }
        };
        for j in 1..=robot.n {
            torques[j - 1] = if modes.is_locked(j) {
                self.lock_torque(modes.theta_lock[j - 1], m.q[j - 1], m.qdot[j - 1])
            } else if j == modes.active[0] {
                out.active_torque[0]
            } else {
                out.active_torque[1]
            };
        }
        out
    }
}

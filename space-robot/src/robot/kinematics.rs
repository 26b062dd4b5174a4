//! Planar forward kinematics (paper eq. 1–6), the tip Jacobian and the reconfigured
//! two-joint arm (eq. 7–18, generalised to any active pair).
//!
//! [`Kinematics`] is a workspace: allocate it once with [`Kinematics::new`], then
//! [`Kinematics::update`] overwrites it without allocating.
//!
//! ```
//! use space_robot::{robot::Kinematics, robot::Robot, scenario::Scenario};
//! let robot = Robot::from_scenario(&Scenario::paper());
//! let mut kin = Kinematics::new(robot.n);
//! kin.update(&robot, robot.initial_base, robot.initial_phi, &robot.initial_q);
//! assert!((kin.tip() - nalgebra::Vector2::new(2.8917, 1.1153)).norm() < 1e-4);
//! ```

use super::geometry::Robot;
use crate::math::{Mat2, Real, Vec2, perp, rotate, unit};

/// Positions and angles of every body at one configuration. Written by [`Kinematics::update`].
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// Base CM, m.
    pub base: Vec2,
    /// Base angle φ, rad.
    pub phi: Real,
    /// Joint points j1..jn then the tip: `points[j - 1]` is joint j, `points[n]` the tip, m.
    pub points: Vec<Vec2>,
    /// Absolute link angles ψ_i = φ + θ_1 + … + θ_i, rad; `psi[i - 1]` is link i.
    pub psi: Vec<Real>,
    /// Link CMs (midpoints), m; `link_cm[i - 1]` is link i.
    pub link_cm: Vec<Vec2>,
}

impl Kinematics {
    /// A workspace for `n` links.
    pub fn new(n: usize) -> Self {
        Self { base: Vec2::zeros(), phi: 0.0, points: vec![Vec2::zeros(); n + 1], psi: vec![0.0; n], link_cm: vec![Vec2::zeros(); n] }
    }

    /// The rigid forward kinematics of base pose (`base`, `phi`) and joint angles `q`.
    /// Reads `robot`; writes every field of `self`.
    pub fn update(&mut self, robot: &Robot, base: Vec2, phi: Real, q: &[Real]) {
        debug_assert_eq!(q.len(), robot.n);
        self.base = base;
        self.phi = phi;
        let mut p = base + rotate(Vec2::new(robot.joint1_offset, 0.0), phi);
        let mut psi = phi;
        for i in 0..robot.n {
            psi += q[i];
            let u = unit(psi);
            self.points[i] = p;
            self.psi[i] = psi;
            self.link_cm[i] = p + 0.5 * robot.length[i] * u;
            p += robot.length[i] * u;
        }
        self.points[robot.n] = p;
    }

    /// Makes this workspace a copy of `other`, of as many links, without allocating.
    pub fn copy_from(&mut self, other: &Kinematics) {
        (self.base, self.phi) = (other.base, other.phi);
        self.points.copy_from_slice(&other.points);
        self.psi.copy_from_slice(&other.psi);
        self.link_cm.copy_from_slice(&other.link_cm);
    }

    /// Number of links.
    pub fn n(&self) -> usize {
        self.psi.len()
    }

    /// The tip (distal end of link n), m.
    pub fn tip(&self) -> Vec2 {
        self.points[self.n()]
    }

    /// Joint j (1-based), m.
    pub fn joint(&self, j: usize) -> Vec2 {
        self.points[j - 1]
    }

    /// Column j (1-based) of the tip Jacobian with respect to θ: ẑ × (p_tip − p_j).
    pub fn jacobian_column(&self, j: usize) -> Vec2 {
        perp(self.tip() - self.joint(j))
    }

    /// Tip velocity from the base CM velocity `v_base`, base rate `omega` and joint rates
    /// `qdot` (paper eq. 4–5), m/s.
    pub fn tip_velocity(&self, v_base: Vec2, omega: Real, qdot: &[Real]) -> Vec2 {
        let mut v = v_base + omega * perp(self.tip() - self.base);
        for (j, &qd) in qdot.iter().enumerate() {
            v += qd * self.jacobian_column(j + 1);
        }
        v
    }

    /// Pose (CM, angle) of body `k`: 0 is the base, 1..=n the links.
    pub fn body_pose(&self, k: usize) -> (Vec2, Real) {
        if k == 0 { (self.base, self.phi) } else { (self.link_cm[k - 1], self.psi[k - 1]) }
    }

    /// Velocity of the CM of body `k` given the base CM velocity, base rate and joint rates.
    pub fn body_velocity(&self, k: usize, v_base: Vec2, omega: Real, qdot: &[Real]) -> (Vec2, Real) {
        if k == 0 {
            return (v_base, omega);
        }
        let c = self.link_cm[k - 1];
        let mut v = v_base + omega * perp(c - self.base);
        let mut w = omega;
        for j in 1..=k {
            v += qdot[j - 1] * perp(c - self.joint(j));
            w += qdot[j - 1];
        }
        (v, w)
    }

    /// The reconfigured two-joint arm of active pair (a, b), either order.
    pub fn two_joint_arm(&self, pair: [usize; 2]) -> TwoJointArm {
        let (a, b) = (pair[0].min(pair[1]), pair[0].max(pair[1]));
        let (pa, pb, tip) = (self.joint(a), self.joint(b), self.tip());
        let (dab, dbt) = (pb - pa, tip - pb);
        TwoJointArm { a, b, origin: pa, l_ab: dab.norm(), l_bt: dbt.norm(), alpha: dab.y.atan2(dab.x), beta: dbt.y.atan2(dbt.x) }
    }
}

/// The arm as seen by the tip controller when only joints a < b move: a virtual link from
/// joint a to joint b (length `l_ab`, absolute angle `alpha`) and one from joint b to the
/// tip (`l_bt`, `beta`). For (1, 4) these are the paper's l14, l47, α and β (eq. 9–18).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoJointArm {
    /// The proximal active joint (1-based).
    pub a: usize,
    /// The distal active joint (1-based).
    pub b: usize,
    /// Position of joint a, m.
    pub origin: Vec2,
    /// Length from joint a to joint b, m.
    pub l_ab: Real,
    /// Length from joint b to the tip, m.
    pub l_bt: Real,
    /// Absolute angle of the a→b virtual link, rad.
    pub alpha: Real,
    /// Absolute angle of the b→tip virtual link, rad.
    pub beta: Real,
}

impl TwoJointArm {
    /// The tip, m (eq. 7–8).
    pub fn tip(&self) -> Vec2 {
        self.origin + self.l_ab * unit(self.alpha) + self.l_bt * unit(self.beta)
    }

    /// J_ab = [ẑ × (p_tip − p_a), ẑ × (p_tip − p_b)]: the tip's rates per unit rate of joint a
    /// and of joint b (eq. 24, the base held still).
    pub fn jacobian(&self) -> Mat2 {
        let ca = perp(self.l_ab * unit(self.alpha) + self.l_bt * unit(self.beta));
        let cb = perp(self.l_bt * unit(self.beta));
        Mat2::from_columns(&[ca, cb])
    }

    /// Manipulability |det J_ab| = l_ab l_bt |sin(β − α)|, m².
    pub fn manipulability(&self) -> Real {
        (self.l_ab * self.l_bt * (self.beta - self.alpha).sin()).abs()
    }
}

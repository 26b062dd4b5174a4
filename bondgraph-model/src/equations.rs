//! The state equations, derived by hand from the bond graph of [`crate::graph`] and written
//! out in three stages that say what they read and write:
//!
//! 1. [`flows`]: I elements → body velocities; MTFs (moduli set by the body angles) →
//!    velocities of the joint attachment points; 1-junctions of the pads → pad rates δ̇;
//!    0-junctions of the joints → relative rates θ̇.
//! 2. [`efforts`]: C and R of every pad → pad force; the controller's Se and the joint R →
//!    net joint torque.
//! 3. [`rates`]: the bodies' 1-junctions sum the efforts into momentum rates; integrated
//!    flows give the angle, position and PID-integral rates.
//!
//! Sign conventions: the pad of joint j carries δ_j = (attachment point on body j − 1) −
//! (proximal end of link j), in world axes; the joint torque acts + on link j and − on
//! body j − 1.
//!
//! The pad is a bushing fixed to the parent body j − 1: its C and R act in the parent's
//! axes, so its R sees the deflection rate relative to the parent,
//! δ̇ʳ_j = δ̇_j − ω_{j−1} ẑ × δ_j (an MTF modulated by δ_j). Its force F_j = K δ_j + R δ̇ʳ_j acts
//! +F_j on link j and −F_j on body j − 1, and that MTF returns the couple δ_j × F_j to the
//! parent. Then the pad exerts no net moment and the free robot's angular momentum is
//! conserved exactly, while the power balance stays exact. (A world-axes R, whose force is
//! not central, leaks 2e-6 kg m²/s over the paper's stage I, as measured.)
//!
//! The right-hand side allocates nothing: every buffer lives in [`Workspace`].

use space_robot::control::JointModes;
use space_robot::control::{ControlOutput, Measured};
use space_robot::math::{Real, Vec2, cross, perp, rotate, rotate_by};
use space_robot::robot::Kinematics;
use space_robot::robot::{BodyMotion, SystemMomentum};
use space_robot::{Model, Scenario};

use crate::state::Layout;

/// The read-only bond-graph model: the shared model plus the pad parameters.
#[derive(Debug, Clone)]
pub struct BondGraphModel {
    /// Robot, controller, obstacles.
    pub model: Model,
    /// State layout.
    pub layout: Layout,
    /// Pad stiffness K_s, N/m (C element).
    pub pad_stiffness: Real,
    /// Pad damping R_d, N s/m (R element).
    pub pad_damping: Real,
    /// A constant torque added to each joint's Se, N m (`[j - 1]` for joint j); zero by
    /// default. For reference problems such as [`crate::reference::locked_joint_deflection`].
    pub disturbance_torque: Vec<Real>,
}

/// Mutable buffers of one right-hand-side evaluation, allocated once.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Rigid forward kinematics of the measured base pose and joint angles (controller).
    pub kin: Kinematics,
    /// Body CM velocities, m/s (index k = 0..=n).
    pub v: Vec<Vec2>,
    /// Body angular rates, rad/s.
    pub omega: Vec<Real>,
    /// Joint j − 1 entry: offset from body j − 1's CM to joint j's attachment point, m.
    pub r_parent: Vec<Vec2>,
    /// Joint j − 1 entry: offset from link j's CM to its proximal end, m.
    pub r_child: Vec<Vec2>,
    /// Pad rates δ̇_j, m/s.
    pub pad_rate: Vec<Vec2>,
    /// Pad rates relative to the parent body, δ̇ʳ_j = δ̇_j − ω_{j−1} ẑ × δ_j, m/s.
    pub pad_rate_rel: Vec<Vec2>,
    /// Pad forces F_j, N.
    pub pad_force: Vec<Vec2>,
    /// Measured relative joint angles θ_j = ψ_j − ψ_{j−1}, rad.
    pub q: Vec<Real>,
    /// Relative joint rates θ̇_j, rad/s.
    pub qdot: Vec<Real>,
    /// Control torques τ_j (Se), N m.
    pub tau: Vec<Real>,
    /// Net joint torques τ_j − b θ̇_j, N m.
    pub joint_torque: Vec<Real>,
    /// Body CMs with the pad deflections, m (written by [`positions`] only).
    pub cm: Vec<Vec2>,
}

impl Workspace {
    /// Buffers for `n` links.
    pub fn new(n: usize) -> Self {
        Self {
            kin: Kinematics::new(n),
            v: vec![Vec2::zeros(); n + 1],
            omega: vec![0.0; n + 1],
            r_parent: vec![Vec2::zeros(); n],
            r_child: vec![Vec2::zeros(); n],
            pad_rate: vec![Vec2::zeros(); n],
            pad_rate_rel: vec![Vec2::zeros(); n],
            pad_force: vec![Vec2::zeros(); n],
            q: vec![0.0; n],
            qdot: vec![0.0; n],
            tau: vec![0.0; n],
            joint_torque: vec![0.0; n],
            cm: vec![Vec2::zeros(); n + 1],
        }
    }
}

impl BondGraphModel {
    /// The model of a validated scenario.
    pub fn new(scenario: &Scenario) -> Self {
        let model = Model::new(scenario);
        let layout = Layout::new(model.robot.n);
        Self {
            disturbance_torque: vec![0.0; layout.n],
            model,
            layout,
            pad_stiffness: scenario.pads.stiffness,
            pad_damping: scenario.pads.damping,
        }
    }

    /// A workspace sized for this model.
    pub fn workspace(&self) -> Workspace {
        Workspace::new(self.layout.n)
    }

    /// The initial state (at rest, pads relaxed).
    pub fn initial_state(&self) -> Vec<Real> {
        self.layout.initial_state(&self.model.robot)
    }

    /// dx/dt at (t, x) with joint modes `modes`. Writes `ws` and `dx`; allocates nothing.
    pub fn rhs(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace, dx: &mut [Real]) -> ControlOutput {
        flows(self, x, ws);
        let out = efforts(self, t, x, modes, ws);
        rates(self, x, ws, &out, dx);
        out
    }

    /// The physical tip: distal end of link n, pads included, m. Writes `ws`.
    pub fn tip(&self, x: &[Real], ws: &mut Workspace) -> Vec2 {
        positions(self, x, ws);
        self.tip_at_positions(x, ws)
    }

    /// [`Self::tip`] from the centres of mass [`positions`] wrote in `ws`.
    pub fn tip_at_positions(&self, x: &[Real], ws: &Workspace) -> Vec2 {
        let n = self.layout.n;
        ws.cm[n] + rotate(Vec2::new(0.5 * self.model.robot.length[n - 1], 0.0), x[self.layout.angle(n)])
    }

    /// Total linear momentum and angular momentum about the system CM. Writes `ws`.
    pub fn momentum(&self, x: &[Real], ws: &mut Workspace) -> SystemMomentum {
        positions(self, x, ws);
        self.momentum_at_positions(x, ws)
    }

    /// [`Self::momentum`] from the centres of mass [`positions`] wrote in `ws`.
    pub fn momentum_at_positions(&self, x: &[Real], ws: &Workspace) -> SystemMomentum {
        let robot = &self.model.robot;
        SystemMomentum::of_bodies((0..=self.layout.n).map(|k| {
            let i = self.layout.momentum(k);
            BodyMotion {
                mass: robot.body_mass(k),
                inertia: robot.body_inertia(k),
                position: ws.cm[k],
                velocity: Layout::vec2(x, i) / robot.body_mass(k),
                omega: x[i + 2] / robot.body_inertia(k),
            }
        }))
    }

    /// Power delivered by the controller's Se elements, W (needs a prior [`Self::rhs`]).
    pub fn control_power(&self, ws: &Workspace) -> Real {
        ws.tau.iter().zip(&ws.qdot).map(|(t, w)| t * w).sum()
    }

    /// Power dissipated by the pads' and the joints' R elements, W (needs a prior [`Self::rhs`]).
    pub fn dissipation(&self, ws: &Workspace) -> Real {
        let b = self.model.robot.joint_damping;
        ws.pad_rate_rel.iter().map(|d| self.pad_damping * d.norm_squared()).sum::<Real>() + ws.qdot.iter().map(|w| b * w * w).sum::<Real>()
    }
}

/// Stage 1. Reads the momenta, pads and angles of `x`; writes `ws.v`, `ws.omega`,
/// `ws.r_parent`, `ws.r_child`, `ws.pad_rate`, `ws.pad_rate_rel`, `ws.q`, `ws.qdot`.
pub fn flows(m: &BondGraphModel, x: &[Real], ws: &mut Workspace) {
    let (l, robot) = (&m.layout, &m.model.robot);
    for k in 0..=l.n {
        // I elements: flow = momentum / inertia.
        let i = l.momentum(k);
        ws.v[k] = Layout::vec2(x, i) / robot.body_mass(k);
        ws.omega[k] = x[i + 2] / robot.body_inertia(k);
    }
    // Each body's angle is a child's and a parent's: its sine and cosine once.
    let mut turn_p = x[l.angle(0)].sin_cos();
    for j in 1..=l.n {
        let (psi_p, psi_c) = (x[l.angle(j - 1)], x[l.angle(j)]);
        let turn_c = psi_c.sin_cos();
        // MTF moduli: the lever arms, set by the body angles.
        let arm_p = if j == 1 { robot.joint1_offset } else { 0.5 * robot.length[j - 2] };
        ws.r_parent[j - 1] = rotate_by(Vec2::new(arm_p, 0.0), turn_p);
        ws.r_child[j - 1] = rotate_by(Vec2::new(-0.5 * robot.length[j - 1], 0.0), turn_c);
        turn_p = turn_c;
        // Pad 1-junction: δ̇_j = v(parent point) − v(child point).
        let v_parent = ws.v[j - 1] + ws.omega[j - 1] * perp(ws.r_parent[j - 1]);
        let v_child = ws.v[j] + ws.omega[j] * perp(ws.r_child[j - 1]);
        ws.pad_rate[j - 1] = v_parent - v_child;
        // MTF into the parent's axes: the rate the pad's R sees.
        ws.pad_rate_rel[j - 1] = ws.pad_rate[j - 1] - ws.omega[j - 1] * perp(Layout::vec2(x, l.pad(j)));
        // Joint 0-junction: relative rotation.
        ws.q[j - 1] = psi_c - psi_p;
        ws.qdot[j - 1] = ws.omega[j] - ws.omega[j - 1];
    }
}

/// Stage 2. Reads `ws` (from [`flows`]), the pads, base position and PID integral of `x`;
/// writes `ws.kin`, `ws.tau`, `ws.joint_torque`, `ws.pad_force`.
pub fn efforts(m: &BondGraphModel, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace) -> ControlOutput {
    let l = &m.layout;
    for j in 1..=l.n {
        // Pad C on δ_j and R on the parent-relative rate δ̇ʳ_j.
        ws.pad_force[j - 1] = m.pad_stiffness * Layout::vec2(x, l.pad(j)) + m.pad_damping * ws.pad_rate_rel[j - 1];
    }
    let measured = Measured {
        base: Layout::vec2(x, l.base_position()),
        phi: x[l.angle(0)],
        v_base: ws.v[0],
        omega: ws.omega[0],
        q: &ws.q,
        qdot: &ws.qdot,
    };
    let z = Layout::vec2(x, l.integral());
    let out = m.model.controller.joint_torques(&m.model.robot, t, &measured, z, modes, &mut ws.kin, &mut ws.tau);
    let b = m.model.robot.joint_damping;
    for j in 0..l.n {
        ws.tau[j] += m.disturbance_torque[j];
        // Joint 1-junction on the relative rotation: Se (control) and R (joint damping b).
        ws.joint_torque[j] = ws.tau[j] - b * ws.qdot[j];
    }
    out
}

/// Stage 3. Reads the pads of `x`, `ws` and the controller output; writes every entry of `dx`.
pub fn rates(m: &BondGraphModel, x: &[Real], ws: &Workspace, ctrl: &ControlOutput, dx: &mut [Real]) {
    let l = &m.layout;
    for k in 0..=l.n {
        let i = l.momentum(k);
        let (mut f, mut tq) = (Vec2::zeros(), 0.0);
        if k >= 1 {
            // Proximal joint k: the pad pulls link k at its proximal end; the joint torque turns it.
            f += ws.pad_force[k - 1];
            tq += cross(ws.r_child[k - 1], ws.pad_force[k - 1]) + ws.joint_torque[k - 1];
        }
        if k < l.n {
            // Distal joint k + 1: reaction on body k at the attachment point, plus the
            // couple δ × F returned by the pad's parent-axes MTF.
            let (delta, force) = (Layout::vec2(x, l.pad(k + 1)), ws.pad_force[k]);
            f -= force;
            tq += cross(delta, force) - cross(ws.r_parent[k], force) - ws.joint_torque[k];
        }
        dx[i] = f.x;
        dx[i + 1] = f.y;
        dx[i + 2] = tq;
        dx[l.angle(k)] = ws.omega[k];
    }
    for j in 1..=l.n {
        let i = l.pad(j);
        dx[i] = ws.pad_rate[j - 1].x;
        dx[i + 1] = ws.pad_rate[j - 1].y;
    }
    let ib = l.base_position();
    dx[ib] = ws.v[0].x;
    dx[ib + 1] = ws.v[0].y;
    let iz = l.integral();
    dx[iz] = ctrl.z_dot.x;
    dx[iz + 1] = ctrl.z_dot.y;
}

/// Body CMs from the base position, the lever arms and the pad deflections: link j's
/// proximal end sits at its parent's attachment point minus δ_j. Reads `x`; writes `ws`
/// (through [`flows`]) and `ws.cm`.
pub fn positions(m: &BondGraphModel, x: &[Real], ws: &mut Workspace) {
    flows(m, x, ws);
    let l = &m.layout;
    ws.cm[0] = Layout::vec2(x, l.base_position());
    for j in 1..=l.n {
        ws.cm[j] = ws.cm[j - 1] + ws.r_parent[j - 1] - Layout::vec2(x, l.pad(j)) - ws.r_child[j - 1];
    }
}

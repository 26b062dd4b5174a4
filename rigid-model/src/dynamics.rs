//! The rigid model's equations of motion, M(q) q̈ + c(q, q̇) = Q, in planar spatial vectors
//! (Featherstone) in world axes.
//!
//! The robot is a serial chain of n + 3 joints: prismatic x and y (massless bodies), a
//! revolute φ about the base CM carrying the base, then the n revolute joints, each carrying
//! its link. A motion vector is (ω, v_O): angular rate and the velocity of the body point at
//! the world origin; a force vector is (moment about the origin, force).
//!
//! * Right-hand side: the articulated-body algorithm ([`RigidModel::accelerations`]), O(n):
//!   velocities and velocity-product accelerations outward, articulated inertias and bias
//!   forces inward, accelerations outward. No mass matrix is formed.
//! * Base rates from the conserved momenta h = (P, L_O): p_base = (P_x, P_y, L_O − r_b × P)
//!   = M_bb v_b + M_bθ θ̇, where M_bb and M_bθ θ̇ come from the composite inertias, O(n).
//! * Reference: the composite-rigid-body mass matrix ([`RigidModel::mass_matrix`],
//!   M_ij = S_iᵀ I^c_max(i,j) S_j with I^c_d the summed inertia of every body at or beyond
//!   joint d) with the bias c = RNEA(q, q̇, q̈ = 0), solved by Cholesky, O(n³):
//!   [`RigidModel::accelerations_crba`]. The kinetic energy and the momenta of a state given
//!   by its rates use M; a test checks that both algorithms give the same q̈.
//!
//! The right-hand side allocates nothing: every buffer lives in [`Workspace`].

use space_robot::control::JointModes;
use space_robot::control::Measured;
use space_robot::math::{Real, Vec2, cross};
use space_robot::robot::Kinematics;
use space_robot::robot::SystemMomentum;
use space_robot::{Model, Scenario};

use crate::state::Layout;

/// A motion vector (ω, v_x, v_y) or force vector (n_O, f_x, f_y) in world axes.
pub type Spatial = [Real; 3];
/// A spatial inertia in world axes (symmetric 3 × 3).
pub type Inertia = [[Real; 3]; 3];

/// The read-only rigid model: the shared model plus its state layout.
#[derive(Debug, Clone)]
pub struct RigidModel {
    /// Robot, controller, obstacles.
    pub model: Model,
    /// State layout.
    pub layout: Layout,
    /// A constant torque added to each joint's control torque, N m (`[j - 1]` for joint j);
    /// zero by default. For reference problems such as
    /// [`crate::reference::locked_joint_deflection`].
    pub disturbance_torque: Vec<Real>,
}

/// Mutable buffers of one right-hand-side evaluation, allocated once.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Forward kinematics of the current configuration.
    pub kin: Kinematics,
    /// Motion subspace S_d of every coordinate d = 0..n+3.
    pub axis: Vec<Spatial>,
    /// Spatial inertia of the body carried by coordinate d (zero for x and y).
    pub body: Vec<Inertia>,
    /// Composite inertia of every body at or beyond coordinate d.
    pub composite: Vec<Inertia>,
    /// M(q), row-major (n + 3)²; overwritten by its Cholesky factor in [`RigidModel::accelerations_crba`].
    pub mass_matrix: Vec<Real>,
    /// q̇: base rates ẋ, ẏ, φ̇ (from the momenta), then θ̇.
    pub qdot: Vec<Real>,
    /// Bias forces c(q, q̇), then Q − c, then q̈.
    pub qddot: Vec<Real>,
    /// Body velocities (RNEA).
    pub vel: Vec<Spatial>,
    /// Body velocity-product accelerations (RNEA).
    pub acc: Vec<Spatial>,
    /// Forces transmitted across each joint (RNEA).
    pub force: Vec<Spatial>,
    /// Articulated inertia of the subtree at each coordinate (ABA).
    pub articulated: Vec<Inertia>,
    /// Articulated bias force of the subtree at each coordinate (ABA).
    pub bias_force: Vec<Spatial>,
    /// U_d = I^A_d S_d (ABA).
    pub u_vec: Vec<Spatial>,
    /// D_d = S_dᵀ U_d (ABA).
    pub d_inv: Vec<Real>,
    /// u_d = Q_d − S_dᵀ p^A_d (ABA).
    pub u_force: Vec<Real>,
    /// Control torques of the shared controller, N m.
    pub tau: Vec<Real>,
    /// z rate ż = e_p, m.
    pub z_dot: Vec2,
}

impl Workspace {
    /// Buffers for `n` links.
    pub fn new(n: usize) -> Self {
        let d = n + 3;
        Self {
            kin: Kinematics::new(n),
            axis: vec![[0.0; 3]; d],
            body: vec![[[0.0; 3]; 3]; d],
            composite: vec![[[0.0; 3]; 3]; d],
            mass_matrix: vec![0.0; d * d],
            qdot: vec![0.0; d],
            qddot: vec![0.0; d],
            vel: vec![[0.0; 3]; d],
            acc: vec![[0.0; 3]; d],
            force: vec![[0.0; 3]; d],
            articulated: vec![[[0.0; 3]; 3]; d],
            bias_force: vec![[0.0; 3]; d],
            u_vec: vec![[0.0; 3]; d],
            d_inv: vec![0.0; d],
            u_force: vec![0.0; d],
            tau: vec![0.0; n],
            z_dot: Vec2::zeros(),
        }
    }
}

/// Spatial inertia of a body of `mass` (kg) and `inertia` about its CM (kg m²) at `c` (m).
pub fn body_inertia(mass: Real, inertia: Real, c: Vec2) -> Inertia {
    [[inertia + mass * c.norm_squared(), -mass * c.y, mass * c.x], [-mass * c.y, mass, 0.0], [mass * c.x, 0.0, mass]]
}

/// Motion subspace of a revolute joint at `p`: unit rate about p.
pub fn revolute(p: Vec2) -> Spatial {
    [1.0, p.y, -p.x]
}

pub(crate) fn mul(i: &Inertia, v: &Spatial) -> Spatial {
    [0, 1, 2].map(|r| i[r][0] * v[0] + i[r][1] * v[1] + i[r][2] * v[2])
}

pub(crate) fn dot(a: &Spatial, b: &Spatial) -> Real {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn add(a: &Spatial, b: &Spatial, s: Real) -> Spatial {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// The articulated inertia a subtree passes across its joint: I^A − U Uᵀ / D, with U = I^A S
/// and `d_inv` = 1 / D.
pub(crate) fn transmitted(ia: &Inertia, u: &Spatial, d_inv: Real) -> Inertia {
    let mut t = *ia;
    for r in 0..3 {
        for c in 0..3 {
            t[r][c] -= u[r] * u[c] * d_inv;
        }
    }
    t
}

/// `into` += `i`.
pub(crate) fn add_inertia(into: &mut Inertia, i: &Inertia) {
    for r in 0..3 {
        for c in 0..3 {
            into[r][c] += i[r][c];
        }
    }
}

/// v ×ₘ m (motion cross product).
fn cross_motion(v: &Spatial, m: &Spatial) -> Spatial {
    [0.0, v[2] * m[0] - v[0] * m[2], v[0] * m[1] - v[1] * m[0]]
}

/// v ×* f (force cross product, −(v ×ₘ)ᵀ).
fn cross_force(v: &Spatial, f: &Spatial) -> Spatial {
    [v[1] * f[2] - v[2] * f[1], -v[0] * f[2], v[0] * f[1]]
}

impl RigidModel {
    /// The model of a validated scenario.
    pub fn new(scenario: &Scenario) -> Self {
        let model = Model::new(scenario);
        let layout = Layout::new(model.robot.n);
        Self { disturbance_torque: vec![0.0; layout.n], model, layout }
    }

    /// A workspace sized for this model.
    pub fn workspace(&self) -> Workspace {
        Workspace::new(self.layout.n)
    }

    /// The initial state (at rest, z = 0).
    pub fn initial_state(&self) -> Vec<Real> {
        self.layout.initial_state(&self.model.robot)
    }

    /// Kinematics, joint axes, body and composite inertias of the coordinates in `x`, O(n).
    /// Writes `ws.kin`, `ws.axis`, `ws.body`, `ws.composite`.
    pub fn inertias(&self, x: &[Real], ws: &mut Workspace) {
        let (n, robot) = (self.layout.n, &self.model.robot);
        let d = n + 3;
        let base = Vec2::new(x[0], x[1]);
        ws.kin.update(robot, base, x[2], &x[3..3 + n]);
        ws.axis[0] = [0.0, 1.0, 0.0];
        ws.axis[1] = [0.0, 0.0, 1.0];
        ws.axis[2] = revolute(base);
        ws.body[2] = body_inertia(robot.base_mass, robot.base_inertia, base);
        for j in 1..=n {
            ws.axis[2 + j] = revolute(ws.kin.joint(j));
            ws.body[2 + j] = body_inertia(robot.mass[j - 1], robot.inertia[j - 1], ws.kin.link_cm[j - 1]);
        }
        ws.composite[d - 1] = ws.body[d - 1];
        for k in (2..d - 1).rev() {
            for r in 0..3 {
                for c in 0..3 {
                    ws.composite[k][r][c] = ws.composite[k + 1][r][c] + ws.body[k][r][c];
                }
            }
        }
        ws.composite[1] = ws.composite[2];
        ws.composite[0] = ws.composite[2];
    }

    /// [`Self::inertias`] and M(q), O(n²). Writes what [`Self::inertias`] writes and
    /// `ws.mass_matrix`.
    pub fn mass_matrix(&self, x: &[Real], ws: &mut Workspace) {
        self.inertias(x, ws);
        let d = self.layout.n + 3;
        for j in 0..d {
            let f = mul(&ws.composite[j], &ws.axis[j]);
            for i in 0..=j {
                let v = dot(&ws.axis[i], &f);
                ws.mass_matrix[i * d + j] = v;
                ws.mass_matrix[j * d + i] = v;
            }
        }
    }

    /// q̇ of a state: θ̇ from `x`, the base rates from the momenta, O(n). Needs a prior
    /// [`Self::inertias`]; writes `ws.qdot`.
    pub fn rates(&self, x: &[Real], ws: &mut Workspace) {
        let (n, l) = (self.layout.n, &self.layout);
        let h = &x[l.momentum()..l.momentum() + 3];
        let theta_dot = &x[l.joint_rate(1)..l.joint_rate(1) + n];
        // M_bθ θ̇ = S_bᵀ Σ_k I^c_k S_k θ̇_k, M_bb = S_bᵀ I^c_total S_b.
        let mut w = [0.0; 3];
        for k in 0..n {
            w = add(&w, &mul(&ws.composite[3 + k], &ws.axis[3 + k]), theta_dot[k]);
        }
        let r_cross_p = x[0] * h[1] - x[1] * h[0];
        let mut b = [h[0], h[1], h[2] - r_cross_p];
        let mut a = [0.0; 9];
        for i in 0..3 {
            let f = mul(&ws.composite[2], &ws.axis[i]);
            for j in 0..3 {
                a[3 * i + j] = dot(&ws.axis[j], &f);
            }
            b[i] -= dot(&ws.axis[i], &w);
        }
        cholesky_solve(&mut a, 3, &mut b);
        ws.qdot[..3].copy_from_slice(&b);
        ws.qdot[3..].copy_from_slice(theta_dot);
    }

    /// Bias forces c(q, q̇) by recursive Newton–Euler with q̈ = 0. Needs prior
    /// [`Self::inertias`] and [`Self::rates`]; writes `ws.vel`, `ws.acc`, `ws.force`, `ws.qddot`.
    pub fn bias(&self, ws: &mut Workspace) {
        let d = self.layout.n + 3;
        let (mut v, mut a) = ([0.0; 3], [0.0; 3]);
        for k in 0..d {
            v = add(&v, &ws.axis[k], ws.qdot[k]);
            a = add(&a, &cross_motion(&v, &ws.axis[k]), ws.qdot[k]);
            ws.vel[k] = v;
            ws.acc[k] = a;
        }
        let mut f = [0.0; 3];
        for k in (0..d).rev() {
            let iv = mul(&ws.body[k], &ws.vel[k]);
            let fk = add(&mul(&ws.body[k], &ws.acc[k]), &cross_force(&ws.vel[k], &iv), 1.0);
            f = add(&f, &fk, 1.0);
            ws.force[k] = f;
            ws.qddot[k] = dot(&ws.axis[k], &f);
        }
    }

    /// The generalised forces Q into `ws.u_force` (zero on the base, the controller's
    /// torques minus the joint damping on the joints) and ż into `ws.z_dot`. Needs prior
    /// [`Self::inertias`] and [`Self::rates`]; writes `ws.kin`, `ws.tau`, `ws.u_force`, `ws.z_dot`.
    fn generalised_forces(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace) {
        let (n, l, robot) = (self.layout.n, &self.layout, &self.model.robot);
        let measured = Measured {
            base: Vec2::new(x[0], x[1]),
            phi: x[2],
            v_base: Vec2::new(ws.qdot[0], ws.qdot[1]),
            omega: ws.qdot[2],
            q: &x[3..3 + n],
            qdot: &ws.qdot[3..],
        };
        let z = Vec2::new(x[l.integral()], x[l.integral() + 1]);
        let out = self.model.controller.joint_torques(robot, t, &measured, z, modes, &mut ws.kin, &mut ws.tau);
        ws.z_dot = out.z_dot;
        ws.u_force[..3].fill(0.0);
        for j in 0..n {
            ws.u_force[3 + j] = ws.tau[j] + self.disturbance_torque[j] - robot.joint_damping * ws.qdot[3 + j];
        }
    }

    /// q̈ of a state under joint modes `modes` at time `t` by the articulated-body
    /// algorithm, O(n), into `ws.qddot`. Writes every buffer of `ws` but the mass matrix;
    /// allocates nothing.
    pub fn accelerations(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace) {
        self.inertias(x, ws);
        self.rates(x, ws);
        self.generalised_forces(t, x, modes, ws);
        self.articulated_body_pass(ws);
    }

    /// The three passes of the articulated-body algorithm: q̈ into `ws.qddot` for the
    /// generalised forces in `ws.u_force` (overwritten). Needs prior [`Self::inertias`] and
    /// the rates in `ws.qdot`; allocates nothing.
    pub(crate) fn articulated_body_pass(&self, ws: &mut Workspace) {
        let d = self.layout.n + 3;
        // Outward: velocities v_k, velocity-product accelerations c_k = v_k ×ₘ S_k q̇_k,
        // and each body's own inertia and bias force v ×* I v.
        let mut v = [0.0; 3];
        for k in 0..d {
            v = add(&v, &ws.axis[k], ws.qdot[k]);
            ws.vel[k] = v;
            let s_qd = [ws.axis[k][0] * ws.qdot[k], ws.axis[k][1] * ws.qdot[k], ws.axis[k][2] * ws.qdot[k]];
            ws.acc[k] = cross_motion(&v, &s_qd);
            ws.articulated[k] = ws.body[k];
            ws.bias_force[k] = cross_force(&v, &mul(&ws.body[k], &v));
        }
        // Inward: articulated inertias and bias forces.
        for k in (0..d).rev() {
            let s = ws.axis[k];
            let u = mul(&ws.articulated[k], &s);
            let d_k = dot(&s, &u);
            let d_inv = 1.0 / d_k;
            let uf = ws.u_force[k] - dot(&s, &ws.bias_force[k]);
            ws.u_vec[k] = u;
            ws.d_inv[k] = d_inv;
            ws.u_force[k] = uf;
            if k > 0 {
                let ia = transmitted(&ws.articulated[k], &u, d_inv);
                let pa = add(&add(&ws.bias_force[k], &mul(&ia, &ws.acc[k]), 1.0), &u, uf * d_inv);
                add_inertia(&mut ws.articulated[k - 1], &ia);
                ws.bias_force[k - 1] = add(&ws.bias_force[k - 1], &pa, 1.0);
            }
        }
        // Outward: accelerations.
        let mut a = [0.0; 3];
        for k in 0..d {
            let a_in = add(&a, &ws.acc[k], 1.0);
            let qdd = (ws.u_force[k] - dot(&ws.u_vec[k], &a_in)) * ws.d_inv[k];
            ws.qddot[k] = qdd;
            a = add(&a_in, &ws.axis[k], qdd);
        }
    }

    /// q̈ as [`Self::accelerations`] gives it, by the reference algorithm instead: the
    /// composite-rigid-body mass matrix, the Newton–Euler bias and a Cholesky solve, O(n³).
    /// Writes every buffer of `ws` (the mass matrix becomes its Cholesky factor).
    pub fn accelerations_crba(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace) {
        let n = self.layout.n;
        self.mass_matrix(x, ws);
        self.rates(x, ws);
        self.bias(ws);
        self.generalised_forces(t, x, modes, ws);
        for k in 0..n + 3 {
            ws.qddot[k] = ws.u_force[k] - ws.qddot[k];
        }
        cholesky_solve(&mut ws.mass_matrix, n + 3, &mut ws.qddot);
    }

    /// dx/dt at (t, x) with joint modes `modes`. Writes `ws` and `dx`; allocates nothing.
    pub fn rhs(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace, dx: &mut [Real]) {
        let (n, l) = (self.layout.n, &self.layout);
        self.accelerations(t, x, modes, ws);
        dx[..n + 3].copy_from_slice(&ws.qdot);
        dx[l.joint_rate(1)..l.joint_rate(1) + n].copy_from_slice(&ws.qddot[3..]);
        dx[l.momentum()..l.momentum() + 3].fill(0.0);
        dx[l.integral()] = ws.z_dot.x;
        dx[l.integral() + 1] = ws.z_dot.y;
    }

    /// Kinetic energy ½ q̇ᵀ M q̇, J. Writes `ws`.
    pub fn kinetic_energy(&self, x: &[Real], ws: &mut Workspace) -> Real {
        self.mass_matrix(x, ws);
        self.rates(x, ws);
        let d = self.layout.n + 3;
        let mut e = 0.0;
        for i in 0..d {
            for j in 0..d {
                e += 0.5 * ws.qdot[i] * ws.mass_matrix[i * d + j] * ws.qdot[j];
            }
        }
        e
    }

    /// Total linear momentum and angular momentum about the system CM, from the body
    /// velocities (not from the stored momenta). Writes `ws`.
    pub fn momentum(&self, x: &[Real], ws: &mut Workspace) -> SystemMomentum {
        self.inertias(x, ws);
        self.rates(x, ws);
        let q = &ws.qdot;
        SystemMomentum::of_rigid_robot(&self.model.robot, &ws.kin, Vec2::new(q[0], q[1]), q[2], &q[3..])
    }

    /// A state with the given coordinates `q` (n + 3), rates `qdot` (n + 3) and PID integral
    /// `z`: the momenta are computed from M(q) q̇.
    pub fn state_from_rates(&self, q: &[Real], qdot: &[Real], z: Vec2) -> Vec<Real> {
        let (l, d) = (&self.layout, self.layout.n + 3);
        let mut x = vec![0.0; l.len()];
        x[..d].copy_from_slice(q);
        x[l.joint_rate(1)..l.joint_rate(1) + l.n].copy_from_slice(&qdot[3..]);
        let mut ws = self.workspace();
        self.mass_matrix(&x, &mut ws);
        let p: Vec<Real> = (0..3).map(|i| (0..d).map(|j| ws.mass_matrix[i * d + j] * qdot[j]).sum()).collect();
        // p = (P_x, P_y, p_φ) and L_O = p_φ + r_b × P.
        let i = l.momentum();
        x[i] = p[0];
        x[i + 1] = p[1];
        x[i + 2] = p[2] + cross(Vec2::new(q[0], q[1]), Vec2::new(p[0], p[1]));
        x[l.integral()] = z.x;
        x[l.integral() + 1] = z.y;
        x
    }
}

/// Solves A y = b for symmetric positive-definite A (row-major n × n, overwritten by its
/// Cholesky factor L in the lower triangle); b becomes y. Allocates nothing.
pub(crate) fn cholesky_solve(a: &mut [Real], n: usize, b: &mut [Real]) {
    for j in 0..n {
        let mut s = a[j * n + j];
        for k in 0..j {
            s -= a[j * n + k] * a[j * n + k];
        }
        let d = s.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
}

//! The rigid model's Newton systems (I − c J̃) y = b in O(n): an articulated-body pass with
//! the implicit joint terms as armature, and a rank-2 update for the tip controller.
//!
//! J̃ keeps every stiff term of the Jacobian and drops the slow ones:
//!
//! * kept: q̇ = (q̇_b, θ̇) with ∂q̇_b/∂θ̇ = G = −M_bb⁻¹ M_bθ and ∂q̇_b/∂h = M_bb⁻¹ R (the
//!   base rates from the momenta); θ̈ = (M*)⁻¹ ∂Q_θ with M* = M_θθ + M_θb G (the joints'
//!   inertia with the base free); the locks' −K_p,lock, −(K_d,lock + b) and the damping
//!   −b; the tip PID's −K_P J, −K_D J* (J* = J_θ + J_b G, the tip's rates per joint rate
//!   with the base free), K_I, mapped by J_abᵀ; ż = e_p with ∂/∂q = −J.
//! * dropped: ∂M/∂q, the velocity-product forces, ∂J/∂q (F and q̇ times a length, against
//!   gains times a length squared).
//!
//! Eliminating y_θ = b_θ + c y_θ̇, y_b, y_h, y_z leaves, for the joint rates,
//! (M* + Δ + c κ U J*) y_θ̇ = g with Δ = c (c K_lock + D) diagonal, κ = c (K_P + c K_I) + K_D
//! and U the n × 2 matrix whose rows a and b are J_ab's columns. (M* + Δ) y = g is M's
//! forward dynamics with armature Δ on the joints, at rest: one O(n) articulated-body pass,
//! whose articulated inertias are computed once per factorisation. The rank-2 term goes
//! through the Woodbury identity with two more passes.

use engine::integrate::NewtonSystem;
use space_robot::control::JointModes;
use space_robot::math::{Real, Vec2, perp};

use crate::dynamics::{Inertia, RigidModel, Spatial, Workspace, add, add_inertia, cholesky_solve, dot, mul, transmitted};

/// [`NewtonSystem`] of a [`RigidModel`].
pub struct RigidNewton {
    model: RigidModel,
    ws: Workspace,
    modes: JointModes,
    /// M_bb⁻¹, row-major 3 × 3.
    mbb_inv: [Real; 9],
    /// G columns: ∂q̇_b/∂θ̇_j.
    g: Vec<[Real; 3]>,
    /// ∂q̇_b/∂h, row-major 3 × 3.
    b_h: [Real; 9],
    /// ∂p_tip/∂(x, y, φ).
    j_b: [Vec2; 3],
    /// ∂p_tip/∂θ_j.
    j_t: Vec<Vec2>,
    /// J* columns.
    j_star: Vec<Vec2>,
    /// K_p,lock on locked joints, 0 on active ones, N m/rad.
    k_lock: Vec<Real>,
    /// K_d,lock on locked joints plus b, N m s/rad.
    d_joint: Vec<Real>,
    /// Factorisation: c, κ, Δ, U_k = I^A_k S_k and D_k of every coordinate.
    c: Real,
    kappa: Real,
    delta: Vec<Real>,
    u_vec: Vec<Spatial>,
    d: Vec<Real>,
    articulated: Vec<Inertia>,
    /// Z = (M* + Δ)⁻¹ c κ U, two columns.
    z: [Vec<Real>; 2],
    /// (I + J* Z)⁻¹.
    s_inv: [[Real; 2]; 2],
    /// Scratch: an n-vector and the articulated bias forces' pass.
    gvec: Vec<Real>,
    uf: Vec<Real>,
}

impl RigidNewton {
    /// The Newton systems of `model`.
    pub fn new(model: RigidModel) -> Self {
        let n = model.layout.n;
        let d = n + 3;
        Self {
            ws: model.workspace(),
            modes: JointModes::all_locked(&vec![0.0; n]),
            mbb_inv: [0.0; 9],
            g: vec![[0.0; 3]; n],
            b_h: [0.0; 9],
            j_b: [Vec2::zeros(); 3],
            j_t: vec![Vec2::zeros(); n],
            j_star: vec![Vec2::zeros(); n],
            k_lock: vec![0.0; n],
            d_joint: vec![0.0; n],
            c: 0.0,
            kappa: 0.0,
            delta: vec![0.0; n],
            u_vec: vec![[0.0; 3]; d],
            d: vec![0.0; d],
            articulated: vec![[[0.0; 3]; 3]; d],
            z: [vec![0.0; n], vec![0.0; n]],
            s_inv: [[1.0, 0.0], [0.0, 1.0]],
            gvec: vec![0.0; n],
            uf: vec![0.0; d],
            model,
        }
    }

    /// y ← (M* + Δ)⁻¹ y (n joint entries), by the factorisation's articulated-body pass.
    fn solve_joints(&mut self, y: &mut [Real]) {
        let d = self.d.len();
        let axis = &self.ws.axis;
        let mut p = [0.0; 3];
        for k in (0..d).rev() {
            let q = if k >= 3 { y[k - 3] } else { 0.0 };
            let uf = q - dot(&axis[k], &p);
            self.uf[k] = uf;
            p = add(&p, &self.u_vec[k], uf / self.d[k]);
        }
        let mut a = [0.0; 3];
        for k in 0..d {
            let qdd = (self.uf[k] - dot(&self.u_vec[k], &a)) / self.d[k];
            a = add(&a, &axis[k], qdd);
            if k >= 3 {
                y[k - 3] = qdd;
            }
        }
    }

    /// G y (3-vector) for joint-rate entries y.
    fn g_mul(&self, y: &[Real]) -> [Real; 3] {
        let mut r = [0.0; 3];
        for (gj, yj) in self.g.iter().zip(y) {
            r = add(&r, gj, *yj);
        }
        r
    }

    /// The active pair, if one is driven.
    fn active(&self) -> Option<[usize; 2]> {
        self.modes.has_active().then_some(self.modes.active)
    }
}

fn mat3_vec(m: &[Real; 9], v: &[Real; 3]) -> [Real; 3] {
    [0, 1, 2].map(|r| m[3 * r] * v[0] + m[3 * r + 1] * v[1] + m[3 * r + 2] * v[2])
}

fn tip_of(j_b: &[Vec2; 3], v: &[Real; 3]) -> Vec2 {
    j_b[0] * v[0] + j_b[1] * v[1] + j_b[2] * v[2]
}

impl NewtonSystem for RigidNewton {
    fn linearise(&mut self, _t: Real, x: &[Real], modes: &JointModes) {
        let (n, robot) = (self.model.layout.n, &self.model.model.robot);
        self.modes.clone_from(modes);
        self.model.inertias(x, &mut self.ws);
        let ws = &self.ws;
        let mut mbb = [0.0; 9];
        for i in 0..3 {
            let f = mul(&ws.composite[2], &ws.axis[i]);
            for j in 0..3 {
                mbb[3 * i + j] = dot(&ws.axis[j], &f);
            }
        }
        for col in 0..3 {
            let mut e = [0.0; 3];
            e[col] = 1.0;
            let mut a = mbb;
            cholesky_solve(&mut a, 3, &mut e);
            for row in 0..3 {
                self.mbb_inv[3 * row + col] = e[row];
            }
        }
        let r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, x[1], -x[0], 1.0];
        for i in 0..3 {
            for j in 0..3 {
                self.b_h[3 * i + j] = (0..3).map(|k| self.mbb_inv[3 * i + k] * r[3 * k + j]).sum();
            }
        }
        let tip = ws.kin.tip();
        self.j_b = [Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0), perp(tip - Vec2::new(x[0], x[1]))];
        for j in 0..n {
            let f = mul(&ws.composite[3 + j], &ws.axis[3 + j]);
            let m = [0, 1, 2].map(|i| dot(&ws.axis[i], &f));
            let g = mat3_vec(&self.mbb_inv, &m).map(|v| -v);
            self.g[j] = g;
            self.j_t[j] = ws.kin.jacobian_column(j + 1);
            self.j_star[j] = self.j_t[j] + tip_of(&self.j_b, &g);
            let locked = modes.is_locked(j + 1);
            let lock = &self.model.model.controller.lock;
            self.k_lock[j] = if locked { lock.kp } else { 0.0 };
            self.d_joint[j] = if locked { lock.kd } else { 0.0 } + robot.joint_damping;
        }
    }

    fn factor(&mut self, c: Real) -> bool {
        let (n, d) = (self.model.layout.n, self.d.len());
        let pid = self.model.model.controller.pid;
        self.c = c;
        self.kappa = c * (pid.kp + c * pid.ki) + pid.kd;
        for j in 0..n {
            self.delta[j] = c * (c * self.k_lock[j] + self.d_joint[j]);
        }
        let ws = &self.ws;
        self.articulated.copy_from_slice(&ws.body);
        for k in (0..d).rev() {
            let s = ws.axis[k];
            let u = mul(&self.articulated[k], &s);
            let dk = dot(&s, &u) + if k >= 3 { self.delta[k - 3] } else { 0.0 };
            if !(dk.is_finite() && dk > 0.0) {
                return false;
            }
            self.u_vec[k] = u;
            self.d[k] = dk;
            if k > 0 {
                let ia = transmitted(&self.articulated[k], &u, 1.0 / dk);
                add_inertia(&mut self.articulated[k - 1], &ia);
            }
        }
        let Some([a, b]) = self.active() else { return true };
        let mut s = [[1.0, 0.0], [0.0, 1.0]];
        for i in 0..2 {
            let mut zi = std::mem::take(&mut self.z[i]);
            zi.fill(0.0);
            zi[a - 1] = c * self.kappa * self.j_t[a - 1][i];
            zi[b - 1] = c * self.kappa * self.j_t[b - 1][i];
            self.solve_joints(&mut zi);
            for (r, row) in s.iter_mut().enumerate() {
                row[i] += self.j_star.iter().zip(&zi).map(|(js, zk)| js[r] * zk).sum::<Real>();
            }
            self.z[i] = zi;
        }
        let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
        if !(det.is_finite() && det != 0.0) {
            return false;
        }
        self.s_inv = [[s[1][1] / det, -s[0][1] / det], [-s[1][0] / det, s[0][0] / det]];
        true
    }

    fn solve(&mut self, y: &mut [Real]) -> bool {
        let l = self.model.layout;
        let (n, c) = (l.n, self.c);
        let pid = self.model.model.controller.pid;
        let (iq, iw, ih, iz) = (l.joint(1), l.joint_rate(1), l.momentum(), l.integral());
        let b_qb = [y[0], y[1], y[2]];
        let b_h = [y[ih], y[ih + 1], y[ih + 2]];
        let b_z = Vec2::new(y[iz], y[iz + 1]);
        let bh_rates = mat3_vec(&self.b_h, &b_h);
        // The joint-rate equation's right-hand side g.
        let mut g = std::mem::take(&mut self.gvec);
        for j in 0..n {
            g[j] = -self.delta[j] * y[iw + j] - c * self.k_lock[j] * y[iq + j];
        }
        if let Some([a, b]) = self.active() {
            let qb = [0, 1, 2].map(|i| b_qb[i] + c * bh_rates[i]);
            let mut t0 = tip_of(&self.j_b, &qb);
            let mut js_bw = Vec2::zeros();
            for j in 0..n {
                t0 += self.j_t[j] * y[iq + j];
                js_bw += self.j_star[j] * y[iw + j];
            }
            let f0 = -(pid.kp + c * pid.ki) * t0 - pid.kd * tip_of(&self.j_b, &bh_rates) + pid.ki * b_z;
            let f = c * (f0 - self.kappa * js_bw);
            g[a - 1] += self.j_t[a - 1].dot(&f);
            g[b - 1] += self.j_t[b - 1].dot(&f);
        }
        self.solve_joints(&mut g);
        if self.active().is_some() {
            let mut js = Vec2::zeros();
            for j in 0..n {
                js += self.j_star[j] * g[j];
            }
            let w = [self.s_inv[0][0] * js.x + self.s_inv[0][1] * js.y, self.s_inv[1][0] * js.x + self.s_inv[1][1] * js.y];
            for j in 0..n {
                g[j] -= self.z[0][j] * w[0] + self.z[1][j] * w[1];
            }
        }
        for j in 0..n {
            y[iw + j] += g[j];
            y[iq + j] += c * y[iw + j];
        }
        self.gvec = g;
        let gw = self.g_mul(&y[iw..iw + n]);
        for i in 0..3 {
            y[i] = b_qb[i] + c * (gw[i] + bh_rates[i]);
        }
        let mut tip = tip_of(&self.j_b, &[y[0], y[1], y[2]]);
        for j in 0..n {
            tip += self.j_t[j] * y[iq + j];
        }
        y[iz] = b_z.x - c * tip.x;
        y[iz + 1] = b_z.y - c * tip.y;
        y.iter().all(|v| v.is_finite())
    }
}

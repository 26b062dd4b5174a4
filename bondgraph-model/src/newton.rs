//! The bond graph's Jacobian split for [`LowRankNewton`]: every element acts between
//! neighbouring bodies except the tip controller, whose driven-joint torques τ_a, τ_b and
//! integrator rate ż = e_p read the whole chain. Those four signals are held in the sparse
//! part, and their gradients are written out here, O(n), in the bodies' absolute angles:
//! the measured tip is p_tip = X + Σ_k s_k with s_k the segment body k spans (base CM to
//! joint 1, joint k to joint k + 1), so ∂p_tip/∂ψ_k = ẑ × s_k, and its rate is
//! v_tip = v_0 + Σ_k ω_k ẑ × s_k.

use engine::integrate::{MAX_SIGNALS, SplitJacobian};
use space_robot::control::JointModes;
use space_robot::math::{Real, Vec2, perp};

use crate::equations::{BondGraphModel, Workspace, efforts, flows, rates};

impl SplitJacobian for BondGraphModel {
    type Workspace = Workspace;

    fn state_len(&self) -> usize {
        self.layout.len()
    }

    fn split_workspace(&self) -> Workspace {
        self.workspace()
    }

    fn rhs_held(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace, held: &[Real], dx: &mut [Real]) {
        flows(self, x, ws);
        let mut out = efforts(self, t, x, modes, ws);
        let b = self.model.robot.joint_damping;
        let ep = if modes.has_active() {
            for (i, &j) in modes.active.iter().enumerate() {
                ws.tau[j - 1] = held[i];
                ws.joint_torque[j - 1] = held[i] - b * ws.qdot[j - 1];
            }
            2
        } else {
            0
        };
        out.z_dot = Vec2::new(held[ep], held[ep + 1]);
        rates(self, x, ws, &out, dx);
    }

    /// τ_a, τ_b (N m, with any disturbance torque), then e_p (m); e_p alone with no pair.
    fn signals(
        &self,
        t: Real,
        x: &[Real],
        modes: &JointModes,
        ws: &mut Workspace,
        s: &mut [Real; MAX_SIGNALS],
        grad: &mut [Vec<Real>],
        enters: &mut Vec<(usize, usize, Real)>,
    ) -> usize {
        let l = &self.layout;
        let n = l.n;
        flows(self, x, ws);
        let out = efforts(self, t, x, modes, ws);
        for g in grad.iter_mut() {
            g.fill(0.0);
        }
        enters.clear();
        let (ib, iz) = (l.base_position(), l.integral());
        let pts = &ws.kin.points;
        let base = Vec2::new(x[ib], x[ib + 1]);
        let ep = if modes.has_active() {
            let [a, b] = modes.active;
            *s = [ws.tau[a - 1], ws.tau[b - 1], out.z_dot.x, out.z_dot.y];
            2
        } else {
            s[0] = out.z_dot.x;
            s[1] = out.z_dot.y;
            0
        };
        // e_p = p_ref − p_tip.
        for d in 0..2 {
            grad[ep + d][ib + d] = -1.0;
            for k in 0..=n {
                grad[ep + d][l.angle(k)] = -perp(segment(pts, base, k))[d];
            }
            enters.push((ep + d, iz + d, 1.0));
        }
        if !modes.has_active() {
            return 2;
        }
        self.torque_gradients(ws, base, out.force, modes.active, grad, enters);
        4
    }
}

/// The segment s_k body k spans: base CM to joint 1, joint k to joint k + 1.
fn segment(pts: &[Vec2], base: Vec2, k: usize) -> Vec2 {
    if k == 0 { pts[0] - base } else { pts[k] - pts[k - 1] }
}

impl BondGraphModel {
    /// The gradients of the driven-joint torques τ_a, τ_b (rows 0 and 1 of `grad`), each
    /// turning its link and reacting on the body before, given the controller's force `f`.
    fn torque_gradients(
        &self,
        ws: &Workspace,
        base: Vec2,
        f: Vec2,
        active: [usize; 2],
        grad: &mut [Vec<Real>],
        enters: &mut Vec<(usize, usize, Real)>,
    ) {
        let (l, robot, pid) = (&self.layout, &self.model.robot, &self.model.controller.pid);
        let (ib, iz) = (l.base_position(), l.integral());
        // τ = c · F with c = ẑ × (p_tip − p_j) = Σ_{k ≥ j} ẑ × s_k and
        // F = K_P (p_ref − p_tip) + K_I z + K_D (v_ref − v_tip).
        let tip = ws.kin.tip();
        for (i, &j) in active.iter().enumerate() {
            let c = perp(tip - ws.kin.joint(j));
            let g = &mut grad[i];
            for d in 0..2 {
                g[ib + d] = -pid.kp * c[d];
                g[iz + d] = pid.ki * c[d];
                g[l.momentum(0) + d] = -pid.kd / robot.body_mass(0) * c[d];
            }
            for k in 0..=l.n {
                let s = segment(&ws.kin.points, base, k);
                let df_dpsi = -pid.kp * perp(s) + pid.kd * ws.omega[k] * s;
                g[l.angle(k)] = c.dot(&df_dpsi) - if k >= j { s.dot(&f) } else { 0.0 };
                g[l.momentum(k) + 2] = -pid.kd / robot.body_inertia(k) * c.dot(&perp(s));
            }
            // The torque turns link j and reacts on body j − 1.
            enters.push((i, l.momentum(j) + 2, 1.0));
            enters.push((i, l.momentum(j - 1) + 2, -1.0));
        }
    }
}

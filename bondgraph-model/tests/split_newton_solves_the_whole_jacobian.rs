//! The bond graph's split Newton solve (a sparse part plus the controller's low rank) solves
//! the system of the right-hand side's whole Jacobian, taken by central differences.

use engine::integrate::{LowRankNewton, NewtonSystem, OdeModel};
use nalgebra::{DMatrix, DVector};
use space_robot::Scenario;
use space_robot::control::JointModes;
use space_robot::math::Real;

use bondgraph_model::BondGraphModel;

/// The paper's robot moving: every body turned off its start and moving, every pad
/// deflected, the integral non-zero.
fn moving(m: &BondGraphModel) -> Vec<Real> {
    let l = m.layout;
    let mut x = m.initial_state();
    for (i, v) in x.iter_mut().enumerate() {
        let w = (1.7 * i as Real + 0.3).sin();
        *v += if (l.pad(1)..l.angle(0)).contains(&i) { 1e-5 * w } else { 0.05 * w };
    }
    x
}

/// The Newton solve with J_s + E Gᵀ against I − c J, J the right-hand side's own
/// Jacobian by central differences: this checks the split, the held right-hand side and
/// the signals' hand-written gradients together.
#[test]
fn the_split_newton_solve_solves_the_whole_jacobians_system() {
    let mut s = Scenario::paper();
    s.links.joint_damping = 0.3;
    let m = BondGraphModel::new(&s);
    let (x, t, len) = (moving(&m), 0.5, m.layout.len());
    let q = m.joint_angles(&x);
    let mut ws = m.workspace();
    let b = DVector::from_fn(len, |i, _| (1.3 * i as Real).sin() + 0.2);
    let shifted: Vec<Real> = q.iter().map(|v| v + 0.01).collect();
    for modes in [JointModes::initial([2, 5], &shifted), JointModes::all_locked(&shifted)] {
        let mut jac = DMatrix::zeros(len, len);
        let (mut fp, mut fm) = (vec![0.0; len], vec![0.0; len]);
        for k in 0..len {
            let h = 1e-6 * x[k].abs().max(1e-3);
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += h;
            xm[k] -= h;
            m.rhs(t, &xp, &modes, &mut ws, &mut fp);
            m.rhs(t, &xm, &modes, &mut ws, &mut fm);
            for i in 0..len {
                jac[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let mut sys = LowRankNewton::new(m.clone());
        sys.linearise(t, &x, &modes);
        for c in [1e-6, 1e-3, 0.05, 0.3] {
            let a = DMatrix::identity(len, len) - c * &jac;
            assert!(sys.factor(c));
            let mut y = b.as_slice().to_vec();
            assert!(sys.solve(&mut y));
            let y = DVector::from_vec(y);
            // Componentwise backward error (Oettli–Prager), row by row: A is stiff
            // (entries to 1e5 c), so a forward comparison would measure cond(A).
            let r = &a * &y - &b;
            let err =
                (0..len).map(|i| r[i].abs() / ((0..len).map(|j| (a[(i, j)] * y[j]).abs()).sum::<Real>() + b[i].abs())).fold(0.0, Real::max);
            // Measured at most 4.1e-5 (J_s is a forward difference, step √ε |x|);
            // dropping either term of ∂τ/∂ψ_k gives at least 1.3e-4.
            assert!(err < 1e-4, "active {}, c {c}: backward error {err:.2e}", modes.has_active());
        }
    }
}

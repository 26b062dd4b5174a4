//! The rigid model's O(n) Newton solve (`RigidNewton`) is the dense solve of the same
//! approximate Jacobian, written out independently: the mass matrix from the
//! composite-rigid-body algorithm, the tip Jacobian by central differences.

use engine::integrate::{NewtonSystem, OdeModel};
use nalgebra::{DMatrix, DVector, Matrix3};
use space_robot::Scenario;
use space_robot::control::JointModes;
use space_robot::math::{Real, Vec2};
use space_robot::robot::Kinematics;

use rigid_model::RigidModel;
use rigid_model::RigidNewton;

/// The paper's robot moving: every coordinate off its start, every rate, momentum and
/// the integral non-zero.
fn moving(m: &RigidModel) -> Vec<Real> {
    let d = m.layout.n + 3;
    let x0 = m.initial_state();
    let q: Vec<Real> = (0..d).map(|i| x0[i] + 0.05 * (i as Real + 1.0).sin()).collect();
    let qdot: Vec<Real> = (0..d).map(|i| 0.1 * (7.0 * i as Real).cos()).collect();
    m.state_from_rates(&q, &qdot, Vec2::new(1e-3, -2e-3))
}

fn modes(m: &RigidModel, x: &[Real], active: bool) -> JointModes {
    let q = m.joint_angles(x);
    if active { JointModes::initial([2, 5], &q.iter().map(|v| v + 0.01).collect::<Vec<_>>()) } else { JointModes::all_locked(&q) }
}

/// J̃ written out densely, independently of the O(n) algebra: M from the
/// composite-rigid-body algorithm, inverted; the tip Jacobian by central differences.
fn dense_approximate_jacobian(m: &RigidModel, x: &[Real], modes: &JointModes) -> DMatrix<Real> {
    let (l, robot, ctrl) = (m.layout, &m.model.robot, &m.model.controller);
    let (n, d, len) = (l.n, l.n + 3, l.len());
    let (iw, ih, iz) = (l.joint_rate(1), l.momentum(), l.integral());
    let mut ws = m.workspace();
    m.mass_matrix(x, &mut ws);
    let mass = DMatrix::from_row_slice(d, d, &ws.mass_matrix);
    let mbb_inv = mass.view((0, 0), (3, 3)).clone_owned().try_inverse().unwrap();
    let g = -&mbb_inv * mass.view((0, 3), (3, n));
    let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, x[1], -x[0], 1.0);
    let b_h = &mbb_inv * DMatrix::from_row_slice(3, 3, r.transpose().as_slice());
    let m_star = mass.view((3, 3), (n, n)) + mass.view((3, 0), (n, 3)) * &g;
    let w = m_star.try_inverse().unwrap();
    let mut kin = Kinematics::new(n);
    let mut tip = |q: &[Real]| {
        kin.update(robot, Vec2::new(q[0], q[1]), q[2], &q[3..]);
        kin.tip()
    };
    let mut j_tip = DMatrix::zeros(2, d);
    for k in 0..d {
        let (mut qp, mut qm) = (x[..d].to_vec(), x[..d].to_vec());
        qp[k] += 1e-6;
        qm[k] -= 1e-6;
        let col = (tip(&qp) - tip(&qm)) / 2e-6;
        j_tip[(0, k)] = col.x;
        j_tip[(1, k)] = col.y;
    }
    let j_b = j_tip.columns(0, 3).clone_owned();
    let j_star = j_tip.columns(3, n) + &j_b * &g;
    let mut dq = DMatrix::zeros(n, len);
    for j in 0..n {
        if modes.is_locked(j + 1) {
            dq[(j, 3 + j)] -= ctrl.lock.kp;
            dq[(j, iw + j)] -= ctrl.lock.kd;
        }
        dq[(j, iw + j)] -= robot.joint_damping;
    }
    if modes.has_active() {
        let mut df = DMatrix::zeros(2, len);
        df.columns_mut(0, d).copy_from(&(-ctrl.pid.kp * &j_tip));
        df.columns_mut(iw, n).copy_from(&(-ctrl.pid.kd * &j_star));
        df.columns_mut(ih, 3).copy_from(&(-ctrl.pid.kd * &j_b * &b_h));
        df[(0, iz)] = ctrl.pid.ki;
        df[(1, iz + 1)] = ctrl.pid.ki;
        let mut u = DMatrix::zeros(n, 2);
        for a in modes.active {
            u.row_mut(a - 1).copy_from(&j_tip.column(2 + a).transpose());
        }
        dq += u * df;
    }
    let mut jac = DMatrix::zeros(len, len);
    jac.view_mut((0, iw), (3, n)).copy_from(&g);
    jac.view_mut((0, ih), (3, 3)).copy_from(&b_h);
    for j in 0..n {
        jac[(3 + j, iw + j)] = 1.0;
    }
    jac.rows_mut(iw, n).copy_from(&(w * dq));
    jac.view_mut((iz, 0), (2, d)).copy_from(&(-j_tip));
    jac
}

#[test]
fn the_linear_time_solve_is_the_dense_solve_of_the_same_approximate_jacobian() {
    let mut s = Scenario::paper();
    s.links.joint_damping = 0.3;
    let m = RigidModel::new(&s);
    let x = moving(&m);
    let len = m.layout.len();
    let b = DVector::from_fn(len, |i, _| (1.3 * i as Real).sin() + 0.2);
    for active in [true, false] {
        let md = modes(&m, &x, active);
        let jac = dense_approximate_jacobian(&m, &x, &md);
        let mut sys = RigidNewton::new(m.clone());
        sys.linearise(0.5, &x, &md);
        // c from BDF's first steps (1e-6 s) to its longest (about 0.3 s).
        for c in [1e-6, 1e-3, 0.05, 0.3] {
            let a = DMatrix::identity(len, len) - c * &jac;
            let want = a.lu().solve(&b).unwrap();
            assert!(sys.factor(c));
            let mut got = b.as_slice().to_vec();
            assert!(sys.solve(&mut got));
            let err = (DVector::from_vec(got) - &want).amax() / want.amax();
            // The dense route's own rounding: cond(A) ε with cond up to about 1e6, plus
            // the tip Jacobian's central differences (1e-12 relative).
            assert!(err < 1e-8, "active {active}, c {c}: relative difference {err:.2e}");
        }
    }
}

/// ρ((I − c J̃)⁻¹ c (J − J̃)): the rate at which the modified Newton iteration with J̃
/// converges, J the right-hand side's own Jacobian (central differences).
fn contraction(m: &RigidModel, t: Real, x: &[Real], md: &JointModes, c: Real) -> Real {
    let len = m.layout.len();
    let mut ws = m.workspace();
    let approx = dense_approximate_jacobian(m, x, md);
    let mut exact = DMatrix::zeros(len, len);
    let (mut fp, mut fm) = (vec![0.0; len], vec![0.0; len]);
    for k in 0..len {
        let h = 1e-6 * (1.0 + x[k].abs());
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[k] += h;
        xm[k] -= h;
        m.rhs(t, &xp, md, &mut ws, &mut fp);
        m.rhs(t, &xm, md, &mut ws, &mut fm);
        for i in 0..len {
            exact[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let a = (DMatrix::identity(len, len) - c * &approx).try_inverse().unwrap();
    (a * (c * (exact - approx))).complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, Real::max)
}

/// What J̃ drops is slow: Newton's iteration still contracts fast, both while the tip
/// tracks its path and far off it. c spans BDF's steps (its longest reach c ≈ 0.3 s).
#[test]
fn the_approximate_jacobian_keeps_newtons_contraction_small() {
    let s = Scenario::paper();
    let m = RigidModel::new(&s);
    let schedule = space_robot::control::Schedule::from_stage(&s.stages[0]).unwrap();
    let ic = engine::integrate::InitialCondition::start(&m, &schedule);
    let method = engine::integrate::Method::default();
    let (_, tracking) = engine::integrate::simulate_span(&m, &ic, &schedule, 20.0, method, &space_robot::run::NoProgress).unwrap();
    for c in [1e-3, 0.05, 0.3] {
        let rho = contraction(&m, tracking.t, &tracking.x, &tracking.modes, c);
        // Measured at most 1.6e-3.
        assert!(rho < 1e-2, "tracking, c = {c}: ρ = {rho:.2e}");
        // 10 cm off the path, the tip force near 1 kN (J̃ drops ∂J_ab/∂q F): measured at
        // most 0.49, still a contraction.
        let x = moving(&m);
        for active in [true, false] {
            let rho = contraction(&m, 0.5, &x, &modes(&m, &x, active), c);
            assert!(rho < 0.6, "off the path, active {active}, c = {c}: ρ = {rho:.2e}");
        }
    }
}

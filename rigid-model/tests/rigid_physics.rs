//! Guards the rigid model's physics: momentum conserved to round-off, energy conserved
//! without control and damping, accelerations equal to an independent Euler–Lagrange
//! computation and to the mass-matrix algorithm, and the locked-joint reference problem.

use engine::integrate::{InitialCondition, Method, Tolerances, simulate, simulate_span};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::control::{JointModes, Schedule};
use space_robot::math::{Real, Vec2};
use space_robot::robot::Kinematics;
use space_robot::robot::SystemMomentum;
use space_robot::run::NoProgress;

/// Largest deviation of the rows' momenta (from body velocities, about the system CM) from
/// the first row's: (linear kg m/s, angular kg m²/s).
fn momentum_drift(rows: &[space_robot::trajectory::Row]) -> (Real, Real) {
    let (p0, l0) = (rows[0].momentum.unwrap(), rows[0].angular_momentum.unwrap());
    rows.iter().fold((0.0, 0.0), |(p, l), r| (p.max((r.momentum.unwrap() - p0).norm()), l.max((r.angular_momentum.unwrap() - l0).abs())))
}

#[test]
fn momentum_stays_at_round_off_over_stage_one() {
    let s = Scenario::paper();
    let m = RigidModel::new(&s);
    let out = simulate(&m, &s.stages[0], Method::default(), &NoProgress).unwrap();
    let (p, l) = momentum_drift(&out.trajectory.rows);
    // Measured 3.5e-16 kg m/s and 1.2e-15 kg m²/s: the momenta are states with zero rate,
    // so only the base-rate solve's round-off shows (M ~ 200 kg, q̇ ~ 0.1 rad/s).
    assert!(p < 1e-12 && l < 1e-12, "drift P {p:e}, L {l:e}");
}

#[test]
fn momentum_stays_at_round_off_when_the_base_drifts() {
    // With P ≠ 0 the base angle is not cyclic (∂T/∂φ ≠ 0): storing (P, L_O) must still conserve
    // the angular momentum about the moving system CM.
    let mut s = Scenario::paper();
    s.duration = 10.0;
    let m = RigidModel::new(&s);
    let robot = &m.model.robot;
    let mut q = vec![robot.initial_base.x, robot.initial_base.y, robot.initial_phi];
    q.extend(&robot.initial_q);
    let qdot = [0.05, -0.03, 0.02, 0.1, -0.1, 0.05, 0.0, 0.2, -0.05];
    let x = m.state_from_rates(&q, &qdot, Vec2::zeros());
    let ic = InitialCondition { t: 0.0, x, modes: JointModes::initial([1, 4], &robot.initial_q) };
    let schedule = Schedule { switches: vec![(0.0, [1, 4]), (5.0, [4, 6])] };
    let (out, _) = simulate_span(&m, &ic, &schedule, s.duration, Method::default(), &NoProgress).unwrap();
    let rows = &out.trajectory.rows;
    assert!(rows[0].momentum.unwrap().norm() > 1.0, "the test needs a moving system");
    let (p, l) = momentum_drift(rows);
    // P is a state with zero rate: round-off (measured 9e-15 kg m/s). L about the system CM is
    // L_O − r_cm × P with L_O exact, so it inherits the integrated CM position's error times
    // |P| ≈ 10 kg m/s: measured 4e-10 kg m²/s, i.e. r_cm within 4e-11 m (rtol 1e-8).
    assert!(p < 1e-12, "drift P {p:e}");
    assert!(l < 1e-8, "drift L {l:e}");
}

/// The paper robot with no control torque and no damping (every lock gain 0, b = 0), moving
/// from a given state.
fn free_robot() -> (RigidModel, InitialCondition) {
    let mut s = Scenario::paper();
    s.duration = 10.0;
    s.links.joint_damping = 0.0;
    let mut m = RigidModel::new(&s);
    m.model.controller.lock.kp = 0.0;
    m.model.controller.lock.kd = 0.0;
    let robot = &m.model.robot;
    let mut q = vec![0.3, -0.2, 0.4];
    q.extend(&robot.initial_q);
    let qdot = [0.02, 0.01, -0.05, 0.3, -0.2, 0.4, 0.1, -0.3, 0.5];
    let x = m.state_from_rates(&q, &qdot, Vec2::zeros());
    let ic = InitialCondition { t: 0.0, x, modes: JointModes::all_locked(&robot.initial_q) };
    (m, ic)
}

fn energy_drift(method: Method) -> Real {
    let (m, ic) = free_robot();
    let mut ws = m.workspace();
    let e0 = m.kinetic_energy(&ic.x, &mut ws);
    let schedule = Schedule { switches: vec![(0.0, [0, 0])] };
    let mut worst: Real = 0.0;
    let mut c = ic;
    for k in 1..=10 {
        c = simulate_span(&m, &c, &schedule, k as Real, method, &NoProgress).unwrap().1;
        worst = worst.max((m.kinetic_energy(&c.x, &mut ws) - e0).abs() / e0);
    }
    worst
}

#[test]
fn energy_is_conserved_without_control_and_damping() {
    // Measured relative drifts over 10 s: BDF at rtol 1e-8 1.2e-8 (about rtol), RK4 at 1 ms
    // 1.9e-14 (error ∝ dt⁴ with the motion's time scale ~1 s). Bounds: ten times the measured.
    let bdf = energy_drift(Method::Bdf(Tolerances::default()));
    assert!(bdf < 1e-7, "BDF relative energy drift {bdf:e}");
    let rk4 = energy_drift(Method::Rk4 { dt: 1e-3 });
    assert!(rk4 < 2e-13, "RK4 relative energy drift {rk4:e}");
}

#[test]
fn a_locked_joint_under_constant_torque_settles_at_tau_over_kp() {
    let s = Scenario::paper();
    for joint in [1, 3, 6] {
        let d = rigid_model::reference::locked_joint_deflection(&s, joint, 100.0, 8.0, Method::default()).unwrap();
        // Final value τ/K_p = 2e-3 rad; after 8 time constants within e^-8 ≈ 3.4e-4 of it.
        let want = 100.0 / s.lock.kp;
        for (j, dj) in d.iter().enumerate() {
            let target = if j + 1 == joint { want } else { 0.0 };
            assert!((dj - target).abs() < 5e-4 * want, "joint {joint} loaded: joint {} deflects {dj:e}", j + 1);
        }
    }
}

/// Kinetic energy from the shared body velocities: T = Σ ½ m |v|² + ½ I ω².
fn kinetic(m: &RigidModel, kin: &mut Kinematics, q: &[Real], qdot: &[Real]) -> Real {
    let robot = &m.model.robot;
    kin.update(robot, Vec2::new(q[0], q[1]), q[2], &q[3..]);
    (0..=robot.n)
        .map(|k| {
            let (v, w) = kin.body_velocity(k, Vec2::new(qdot[0], qdot[1]), qdot[2], &qdot[3..]);
            0.5 * robot.body_mass(k) * v.norm_squared() + 0.5 * robot.body_inertia(k) * w * w
        })
        .sum()
}

/// M(q) from T by polarisation (T is exactly quadratic in q̇).
fn mass_by_polarisation(m: &RigidModel, kin: &mut Kinematics, q: &[Real]) -> DMatrix<Real> {
    let d = q.len();
    let e = |i: usize, j: usize| {
        let mut v = vec![0.0; d];
        v[i] += 1.0;
        v[j] += 1.0;
        v
    };
    let t: Vec<Real> = (0..d).map(|i| kinetic(m, kin, q, &e(i, i)) / 4.0).collect();
    DMatrix::from_fn(d, d, |i, j| if i == j { 2.0 * t[i] } else { kinetic(m, kin, q, &e(i, j)) - t[i] - t[j] })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// q̈ from the articulated-body algorithm equals M⁻¹ (Q − Ṁ q̇ + ∂T/∂q), with M and the derivatives of T
    /// taken by polarisation and central differences of the shared body velocities.
    #[test]
    fn accelerations_equal_a_finite_difference_lagrangian(
        q in proptest::collection::vec(-1.5..1.5f64, 9),
        qdot in proptest::collection::vec(-1.0..1.0f64, 9),
        lock_offset in proptest::collection::vec(-0.05..0.05f64, 6),
        b in 0.0..5.0f64,
    ) {
        let mut s = Scenario::paper();
        s.links.joint_damping = b;
        let mut m = RigidModel::new(&s);
        (m.model.controller.lock.kp, m.model.controller.lock.kd) = (10.0, 10.0);
        let lock: Vec<Real> = q[3..].iter().zip(&lock_offset).map(|(a, o)| a + o).collect();
        let modes = JointModes::all_locked(&lock);
        let x = m.state_from_rates(&q, &qdot, Vec2::zeros());
        let mut ws = m.workspace();
        let mut dx = vec![0.0; m.layout.len()];
        m.rhs(0.0, &x, &modes, &mut ws, &mut dx);
        let got = ws.qddot.clone();
        // The stored momenta give back the base rates.
        for i in 0..3 {
            prop_assert!((dx[i] - qdot[i]).abs() < 1e-12, "base rate {i}: {} vs {}", dx[i], qdot[i]);
        }
        // The same momenta from the body velocities (about the system CM).
        let mut kin = Kinematics::new(6);
        kin.update(&m.model.robot, Vec2::new(q[0], q[1]), q[2], &q[3..]);
        let mom = SystemMomentum::of_rigid_robot(&m.model.robot, &kin, Vec2::new(qdot[0], qdot[1]), qdot[2], &qdot[3..]);
        prop_assert!((mom.linear - Vec2::new(x[15], x[16])).norm() < 1e-11);

        let h = 1e-5;
        let shifted = |s: Real| -> Vec<Real> { q.iter().zip(&qdot).map(|(a, v)| a + s * h * v).collect() };
        let mdot = (mass_by_polarisation(&m, &mut kin, &shifted(1.0)) - mass_by_polarisation(&m, &mut kin, &shifted(-1.0))) / (2.0 * h);
        let mass = mass_by_polarisation(&m, &mut kin, &q);
        let qd = DVector::from_column_slice(&qdot);
        let mut rhs = -(&mdot * &qd);
        for k in 0..9 {
            let mut qp = q.clone();
            qp[k] += h;
            let mut qm = q.clone();
            qm[k] -= h;
            rhs[k] += (kinetic(&m, &mut kin, &qp, &qdot) - kinetic(&m, &mut kin, &qm, &qdot)) / (2.0 * h);
        }
        for j in 0..6 {
            let (kp, kd) = (m.model.controller.lock.kp, m.model.controller.lock.kd);
            rhs[3 + j] += kp * (lock[j] - q[3 + j]) - (kd + b) * qdot[3 + j];
        }
        let want = mass.cholesky().unwrap().solve(&rhs);
        // Central differences at h = 1e-5: truncation ~h² |∂³T| ~ 1e-10 and round-off
        // ~ε T / h ~ 1e-10 on terms of order 1–10; divided by the arm's smallest effective
        // inertia (~0.05 kg m²) that is ~1e-8 in q̈, whose size here is up to ~100 rad/s².
        let scale = 1.0 + want.amax();
        for i in 0..9 {
            prop_assert!((got[i] - want[i]).abs() < 1e-6 * scale, "q̈[{i}]: ABA {} vs Lagrangian {}", got[i], want[i]);
        }
    }

    /// The O(n) articulated-body algorithm and the O(n³) composite-rigid-body mass matrix
    /// with Newton–Euler bias and Cholesky give the same q̈, on the paper's arm and on a
    /// 24-link one, with an active pair and locks.
    #[test]
    fn articulated_body_equals_mass_matrix_accelerations(
        links in prop_oneof![Just(6usize), Just(24usize)],
        seed_q in proptest::collection::vec(-1.0..1.0f64, 27),
        seed_qdot in proptest::collection::vec(-1.0..1.0f64, 27),
        z in proptest::collection::vec(-0.01..0.01f64, 2),
        t in 0.0..60.0f64,
    ) {
        let s = Scenario::paper_links(links).unwrap();
        let m = RigidModel::new(&s);
        let d = links + 3;
        let q: Vec<Real> = (0..d).map(|i| seed_q[i % 27] * if i < 3 { 1.0 } else { 0.5 }).collect();
        let qdot: Vec<Real> = (0..d).map(|i| 0.3 * seed_qdot[(i * 7) % 27]).collect();
        let lock: Vec<Real> = q[3..].iter().map(|a| a + 0.01).collect();
        let mut modes = JointModes::all_locked(&lock);
        modes.active = [1, links / 2 + 1];
        let x = m.state_from_rates(&q, &qdot, Vec2::new(z[0], z[1]));
        let (mut ws, mut ws_ref) = (m.workspace(), m.workspace());
        m.accelerations(t, &x, &modes, &mut ws);
        m.accelerations_crba(t, &x, &modes, &mut ws_ref);
        // Both are exact algorithms; they differ by round-off: the Cholesky solve of an M
        // whose condition number is below 1e6 here loses at most ~1e-10 relative.
        let scale = 1.0 + ws_ref.qddot.iter().fold(0.0, |a: Real, v| a.max(v.abs()));
        for i in 0..d {
            prop_assert!((ws.qddot[i] - ws_ref.qddot[i]).abs() < 1e-9 * scale, "{links} links, q̈[{i}]: ABA {} vs CRBA {}", ws.qddot[i], ws_ref.qddot[i]);
        }
    }
}

//! Guards the bond-graph state equations' physics: power balance, momentum conservation,
//! static deflection of a locked joint, pad stiffness.

use bondgraph_model::{BondGraphModel, Method, Tolerances, simulate};
use proptest::prelude::*;
use space_robot::Scenario;
use space_robot::control::JointModes;
use space_robot::math::Real;
use space_robot::run::NoProgress;

fn model() -> BondGraphModel {
    let mut s = Scenario::paper();
    s.links.joint_damping = 3.0; // exercise the joint R element too
    BondGraphModel::new(&s)
}

fn random_state(m: &BondGraphModel, seed: &[Real]) -> Vec<Real> {
    let mut x = m.initial_state();
    for (i, v) in x.iter_mut().enumerate() {
        let r = seed[i % seed.len()] * (1.0 + i as Real).sin();
        *v += if i >= m.layout.pad(1) && i < m.layout.angle(0) { 1e-5 * r } else { r };
    }
    x
}

proptest! {
    /// d/dt (kinetic + pad energy) = controller power − R dissipation, to round-off.
    #[test]
    fn power_balances_at_random_states(seed in proptest::collection::vec(-1.0..1.0f64, 7), t in 0.0..60.0f64, pair in (1usize..=6, 1usize..=6)) {
        prop_assume!(pair.0 != pair.1);
        let m = model();
        let x = random_state(&m, &seed);
        let mut modes = JointModes::initial([pair.0, pair.1], &m.model.robot.initial_q);
        modes.theta_lock.iter_mut().for_each(|q| *q += 0.01);
        let mut ws = m.workspace();
        let mut dx = vec![0.0; x.len()];
        m.rhs(t, &x, &modes, &mut ws, &mut dx);
        // Rate of stored energy from the state equations: ∂H/∂x · ẋ.
        let (l, robot) = (&m.layout, &m.model.robot);
        let mut de = 0.0;
        for k in 0..=l.n {
            let i = l.momentum(k);
            de += (x[i] * dx[i] + x[i + 1] * dx[i + 1]) / robot.body_mass(k) + x[i + 2] * dx[i + 2] / robot.body_inertia(k);
        }
        for j in 1..=l.n {
            let i = l.pad(j);
            de += m.pad_stiffness * (x[i] * dx[i] + x[i + 1] * dx[i + 1]);
        }
        let balance = m.control_power(&ws) - m.dissipation(&ws);
        let scale = m.control_power(&ws).abs() + m.dissipation(&ws) + 1.0;
        prop_assert!((de - balance).abs() < 1e-12 * scale * 1e3, "dE/dt {de} vs {balance}");
    }
}

#[test]
fn momentum_is_conserved_over_stage_one() {
    let m = BondGraphModel::new(&Scenario::paper());
    let stage = m.model.scenario.stage("I").unwrap().clone();
    let out = simulate(&m, &stage, Method::Bdf(Tolerances::default()), &NoProgress).unwrap();
    let p = out.trajectory.rows.iter().map(|r| r.momentum.unwrap().norm()).fold(0.0, Real::max);
    let l = out.trajectory.rows.iter().map(|r| r.angular_momentum.unwrap().abs()).fold(0.0, Real::max);
    assert!(p < 1e-6, "max |P| = {p:e}");
    assert!(l < 1e-6, "max |L| = {l:e}");
}

/// An all-locked robot under a constant torque τ on one joint settles at θ_lock + τ/K_p.
/// The slow mode has time constant K_d/K_p = 1 s, so after 8 s the deflection is within
/// e^-8 = 0.03 % of its final value; 0.1 % is asserted. RK4 (our own integrator) and BDF
/// (diffsol) must both get it.
#[test]
fn locked_joint_deflects_tau_over_kp() {
    let s = Scenario::paper();
    let (joint, tau) = (3, 100.0);
    let expected = tau / s.lock.kp;
    // The stiffest eigenvalue of the locked robot is about -3.8e5 1/s: RK4 needs h < 7e-6 s.
    for method in [Method::Rk4 { dt: 5e-6 }, Method::Bdf(Tolerances::default())] {
        let d = bondgraph_model::reference::locked_joint_deflection(&s, joint, tau, 8.0, method).unwrap();
        for j in 1..=6 {
            if j == joint {
                assert!((d[j - 1] - expected).abs() < 1e-3 * expected, "{}: joint {j}: {:e} vs {expected:e}", method.label(), d[j - 1]);
            } else {
                assert!(d[j - 1].abs() < 1e-3 * expected, "{}: joint {j} moved {:e}", method.label(), d[j - 1]);
            }
        }
    }
}

/// The pads stand for rigid joints: their deflection must stay small. The reference starts
/// moving at 0.067 m/s while the arm is at rest, so K_D e_v kicks the tip with 134 N at
/// t = 0; the pads take that transient and then settle.
#[test]
fn pads_stay_stiff_in_the_paper_run() {
    let m = BondGraphModel::new(&Scenario::paper());
    for name in ["I", "III"] {
        let stage = m.model.scenario.stage(name).unwrap().clone();
        let out = simulate(&m, &stage, Method::Bdf(Tolerances::default()), &NoProgress).unwrap();
        assert_eq!(out.trajectory.extra_columns, [bondgraph_model::integrate::PAD_COLUMN]);
        let max_after = |t0: Real| out.trajectory.rows.iter().filter(|r| r.t >= t0).map(|r| r.extra[0]).fold(0.0, Real::max);
        let (all, settled) = (max_after(0.0), max_after(0.5));
        eprintln!("stage {name}: max pad deflection {all:e} m overall, {settled:e} m after 0.5 s");
        assert!(all < 1e-4, "stage {name}: {all:e}");
        assert!(settled < 1e-5, "stage {name}: {settled:e} after the start transient");
    }
}

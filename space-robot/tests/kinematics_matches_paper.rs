//! Guards the shared kinematics against the paper's equations (1)–(18) and finite differences.

use approx::assert_abs_diff_eq;
use proptest::prelude::*;
use space_robot::control::Bezier3;
use space_robot::math::{Real, Vec2};
use space_robot::robot::Kinematics;
use space_robot::robot::Robot;
use space_robot::{Model, Scenario};

fn paper_robot() -> Robot {
    Robot::from_scenario(&Scenario::paper())
}

#[test]
fn initial_tip_is_the_papers() {
    let r = paper_robot();
    let mut k = Kinematics::new(r.n);
    k.update(&r, r.initial_base, r.initial_phi, &r.initial_q);
    assert_abs_diff_eq!(k.tip().x, 2.8917, epsilon = 1e-4);
    assert_abs_diff_eq!(k.tip().y, 1.1153, epsilon = 1e-4);
    // model.md §1: 0.4 mm from the first control point.
    let d = (k.tip() - Vec2::new(2.892, 1.115)).norm();
    assert!((d - 4e-4).abs() < 0.5e-4, "start offset {d}");
}

/// Paper eq. (1)–(2) written out literally for six links.
fn paper_tip(r: &Robot, base: Vec2, phi: Real, q: &[Real]) -> Vec2 {
    let mut p = base + r.joint1_offset * Vec2::new(phi.cos(), phi.sin());
    let mut psi = phi;
    for i in 0..6 {
        psi += q[i];
        p += r.length[i] * Vec2::new(psi.cos(), psi.sin());
    }
    p
}

fn config() -> impl Strategy<Value = (Vec2, Real, Vec<Real>)> {
    (-1.0..1.0f64, -1.0..1.0f64, -3.0..3.0f64, proptest::collection::vec(-3.0..3.0f64, 6))
        .prop_map(|(x, y, phi, q)| (Vec2::new(x, y), phi, q))
}

proptest! {
    #[test]
    fn tip_is_paper_eq_1_2((base, phi, q) in config()) {
        let r = paper_robot();
        let mut k = Kinematics::new(r.n);
        k.update(&r, base, phi, &q);
        prop_assert!((k.tip() - paper_tip(&r, base, phi, &q)).norm() < 1e-12);
    }

    #[test]
    fn jacobian_equals_finite_differences((base, phi, q) in config()) {
        let r = paper_robot();
        let mut k = Kinematics::new(r.n);
        k.update(&r, base, phi, &q);
        let h = 1e-6;
        for j in 1..=r.n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[j - 1] += h;
            qm[j - 1] -= h;
            let mut kp = Kinematics::new(r.n);
            let mut km = Kinematics::new(r.n);
            kp.update(&r, base, phi, &qp);
            km.update(&r, base, phi, &qm);
            let fd = (kp.tip() - km.tip()) / (2.0 * h);
            // Central differences: error ~ h² |d³p/dθ³| ≤ 1e-12 × 3 m; round-off ~ 1e-16 / 1e-6.
            prop_assert!((fd - k.jacobian_column(j)).norm() < 1e-8, "joint {j}: fd {fd:?} vs {:?}", k.jacobian_column(j));
        }
    }

    #[test]
    fn tip_velocity_equals_finite_differences((base, phi, q) in config(), qd in proptest::collection::vec(-1.0..1.0f64, 6), vb in (-0.1..0.1f64, -0.1..0.1f64), w in -0.5..0.5f64) {
        let r = paper_robot();
        let v_base = Vec2::new(vb.0, vb.1);
        let h = 1e-6;
        let at = |s: Real| {
            let qs: Vec<Real> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
            let mut k = Kinematics::new(r.n);
            k.update(&r, base + s * v_base, phi + s * w, &qs);
            k.tip()
        };
        let mut k = Kinematics::new(r.n);
        k.update(&r, base, phi, &q);
        let fd = (at(h) - at(-h)) / (2.0 * h);
        prop_assert!((fd - k.tip_velocity(v_base, w, &qd)).norm() < 1e-8);
    }

    #[test]
    fn every_two_joint_arm_reaches_the_same_tip((base, phi, q) in config(), a in 1usize..=6, b in 1usize..=6) {
        prop_assume!(a != b);
        let r = paper_robot();
        let mut k = Kinematics::new(r.n);
        k.update(&r, base, phi, &q);
        let arm = k.two_joint_arm([a, b]);
        prop_assert!((arm.tip() - k.tip()).norm() < 1e-12);
        // J_ab columns are the full Jacobian's columns a and b.
        let j = arm.jacobian();
        prop_assert!((j.column(0) - k.jacobian_column(a.min(b))).norm() < 1e-12);
        prop_assert!((j.column(1) - k.jacobian_column(a.max(b))).norm() < 1e-12);
    }
}

#[test]
fn alpha_beta_are_paper_eq_17_18_for_pair_1_4() {
    let r = paper_robot();
    let (base, phi) = (Vec2::new(0.1, -0.2), 0.3);
    let q = [0.2, 0.5, -0.4, 0.7, -0.3, 0.9];
    let mut k = Kinematics::new(r.n);
    k.update(&r, base, phi, &q);
    let arm = k.two_joint_arm([4, 1]);
    let th: Vec<Real> = (1..=6).map(|i| phi + q[..i].iter().sum::<Real>()).collect();
    let l = &r.length;
    let (s3, c3) = ((0..3).map(|i| l[i] * th[i].sin()).sum::<Real>(), (0..3).map(|i| l[i] * th[i].cos()).sum::<Real>());
    let alpha = s3.atan2(c3); // eq. 17
    let x1 = base + r.joint1_offset * Vec2::new(phi.cos(), phi.sin()); // eq. 11–12
    let x4 = x1 + Vec2::new(c3, s3); // eq. 13–14
    let l14 = (x4 - x1).norm(); // eq. 10
    let (s6, c6) = ((0..6).map(|i| l[i] * th[i].sin()).sum::<Real>(), (0..6).map(|i| l[i] * th[i].cos()).sum::<Real>());
    let beta = (s6 - l14 * alpha.sin()).atan2(c6 - l14 * alpha.cos()); // eq. 18
    let l47 = (Vec2::new(c6, s6) - l14 * Vec2::new(alpha.cos(), alpha.sin())).norm();
    assert_eq!((arm.a, arm.b), (1, 4));
    assert_abs_diff_eq!(arm.alpha, alpha, epsilon = 1e-12);
    assert_abs_diff_eq!(arm.beta, beta, epsilon = 1e-12);
    assert_abs_diff_eq!(arm.l_ab, l14, epsilon = 1e-12);
    assert_abs_diff_eq!(arm.l_bt, l47, epsilon = 1e-12);
    // eq. 7–8: the reconfigured arm's tip is the six-link tip.
    assert!((arm.tip() - paper_tip(&r, base, phi, &q)).norm() < 1e-12);
}

#[test]
fn bezier_velocity_is_the_derivative_of_its_position() {
    let m = Model::new(&Scenario::paper());
    let b: Bezier3 = m.controller.reference;
    for k in 1..600 {
        let t = k as Real * 0.1;
        let h = 1e-5;
        let fd = (b.position(t + h) - b.position(t - h)) / (2.0 * h);
        // Central differences on a cubic: error h²/6 |p'''| ~ 1e-10 × 1e-4 m/s³.
        assert!((fd - b.velocity(t)).norm() < 1e-9, "t = {t}");
    }
    assert_eq!(b.position(0.0), Vec2::new(2.892, 1.115));
    assert!((b.position(60.0) - Vec2::new(2.35, 0.3674)).norm() < 1e-15);
    assert_eq!(b.velocity(61.0), Vec2::zeros());
    assert_eq!(b.position(70.0), b.position(60.0));
}

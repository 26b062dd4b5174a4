//! Guards the rigid model against the paper's results (stage I's barrier interval and
//! tracking, stage II's loss of tracking) and its BDF run against RK4.

use engine::integrate::{Method, simulate};
use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::intervals::Interval;
use space_robot::math::Real;
use space_robot::run::{NoProgress, RunOutput};
use space_robot::summary::{RunSummary, joint_barrier_intervals};

fn run(s: &Scenario, stage: &str, method: Method) -> (RigidModel, RunOutput) {
    let m = RigidModel::new(s);
    let out = simulate(&m, s.stage(stage).unwrap(), method, &NoProgress).unwrap();
    (m, out)
}

fn summary(m: &RigidModel, out: &RunOutput) -> RunSummary {
    RunSummary::for_model(&m.model, &out.trajectory)
}

/// Pseudo-distance d₁ of joint 3 (the tip of link 2) to the hexagon, as the paper monitors it.
fn joint3_intervals(m: &RigidModel, out: &RunOutput) -> Vec<Interval> {
    joint_barrier_intervals(&m.model, &out.trajectory, 3, 0)
}

#[test]
fn stage_one_tracks_and_enters_the_hexagon_barrier_from_12_6_to_17_1_s() {
    let (m, out) = run(&Scenario::paper(), "I", Method::default());
    let s = summary(&m, &out);
    // Measured: max tracking error 3.99e-4 m (the start transient), d₁ < 0 over 12.62–17.10 s.
    assert!(s.tracking_max < 1e-3, "max tracking error {}", s.tracking_max);
    let iv = joint3_intervals(&m, &out);
    assert_eq!(iv.len(), 1, "{iv:?}");
    assert!((iv[0].start - 12.6).abs() < 0.1 && (iv[0].end - 17.1).abs() < 0.1, "{iv:?}");
}

#[test]
fn stage_two_loses_tracking_near_25_s() {
    let (m, out) = run(&Scenario::paper(), "II", Method::default());
    let s = summary(&m, &out);
    // Measured 25.06 s (first error > 1 cm), as the bond graph with RK4 at 5e-6 s; the
    // contract's 24.96 s is within a tenth of a second.
    let lost = s.tracking_lost_at.expect("stage II loses tracking");
    assert!((lost - 24.96).abs() < 0.2, "lost at {lost}");
}

#[test]
fn bdf_agrees_with_rk4_over_the_first_two_seconds_of_stage_three() {
    let mut s = Scenario::paper();
    s.duration = 2.0;
    let (_, bdf) = run(&s, "III", Method::default());
    let (_, rk4) = run(&s, "III", Method::Rk4 { dt: 5e-6 });
    let worst = |f: &dyn Fn(&space_robot::trajectory::Row) -> Real| {
        bdf.trajectory.rows.iter().zip(&rk4.trajectory.rows).map(|(a, b)| (f(a) - f(b)).abs()).fold(0.0, Real::max)
    };
    let tip = worst(&|r| r.tip.x).max(worst(&|r| r.tip.y));
    let q: Real = (0..6).map(|j| worst(&|r| r.q[j])).fold(0.0, Real::max);
    // Measured: tip 2.2e-9 m, joint angles 4.9e-9 rad (BDF's rtol 1e-8 on O(1) states; RK4
    // at 5e-6 s is exact to round-off here). RK4 needs dt < 2.8/|λ_max| ≈ 7e-6 s: the locks'
    // K_d M⁻¹ reaches ~4e5 1/s, and 1e-5 s blows up.
    assert!(tip < 5e-8 && q < 5e-8, "tip {tip:e} m, joint {q:e} rad");
}

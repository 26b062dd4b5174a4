//! The comparator must be able to fail: trajectories that differ (a shifted tip, a bent
//! joint, a missing or an extra collision interval, momentum drift) must fail exactly the
//! criterion concerned, and identical ones must pass.

use engine::simulator::AgreementTolerances;
use judge::{Judged, StageComparison, Tolerances, compare_pair, conservation};
use space_robot::math::Vec2;
use space_robot::trajectory::{ObstacleColumns, Row, Trajectory};

/// A hand-made run of 301 samples (3 s) with one obstacle whose clearance dips below zero
/// between `dip.0` and `dip.1` s (none if `dip` is None); the tip sits on the reference.
fn run(dip: Option<(f64, f64)>) -> Trajectory {
    let rows = (0..=300)
        .map(|k| {
            let t = k as f64 * 0.01;
            let c = match dip {
                // A V-shaped dip crossing zero exactly at the ends.
                Some((a, b)) if t > a - 0.5 && t < b + 0.5 => {
                    ((t - a).abs().min((t - b).abs()) * if t > a && t < b { -1.0 } else { 1.0 }).clamp(-0.05, 0.05)
                }
                _ => 0.05,
            };
            let tip = Vec2::new(1.0 + 0.1 * t, 0.5);
            Row {
                t,
                base: Vec2::zeros(),
                phi: 0.0,
                q: vec![0.1 * t, 0.2, -0.3],
                tip,
                reference: tip,
                obstacles: vec![ObstacleColumns { pseudo: c, pseudo_arm: c, clearance: c }],
                active: [1, 3],
                momentum: Some(Vec2::new(1e-9, 0.0)),
                angular_momentum: Some(1e-9),
                extra: Vec::new(),
            }
        })
        .collect();
    Trajectory { rows, ..Default::default() }
}

/// The pair "bond graph" vs "rapier" with each model's momentum criteria appended, at the
/// two models' tolerances of model.md §7.
fn compare_trajectories(stage: &str, a: &Trajectory, b: &Trajectory, names: &[String], tol: &Tolerances) -> StageComparison {
    let bg = Judged { id: "bond graph", trajectory: a, tolerances: AgreementTolerances::default() };
    let rp = Judged {
        id: "rapier",
        trajectory: b,
        tolerances: AgreementTolerances { momentum: 1e-3, angular_momentum: 1e-3, ..AgreementTolerances::default() },
    };
    let mut c = compare_pair(stage, &bg, &rp, names, tol);
    c.criteria.extend(conservation(&bg, tol).into_iter().chain(conservation(&rp, tol)));
    c.agree = c.criteria.iter().all(|k| k.pass);
    c
}

fn names() -> Vec<String> {
    vec!["hexagon".to_string()]
}

#[test]
fn identical_runs_agree() {
    let a = run(Some((1.0, 2.0)));
    let c = compare_trajectories("T", &a, &a.clone(), &names(), &Tolerances::default());
    assert!(c.agree, "failing: {:?}", c.failing());
    assert_eq!(c.tracking_lost_at, None);
    assert_eq!(c.judged_until, 3.0);
}

#[test]
fn shifted_tip_fails_only_the_tip() {
    let a = run(None);
    let mut b = a.clone();
    for r in b.rows.iter_mut().filter(|r| r.t >= 1.5) {
        r.tip.x += 2e-3; // 2 mm, under the 1 cm lost-tracking limit
    }
    let c = compare_trajectories("T", &a, &b, &names(), &Tolerances::default());
    assert!(!c.agree);
    assert_eq!(c.failing(), vec!["tip position"]);
    let tip = c.criterion("tip position").unwrap();
    assert!((tip.value.unwrap() - 2e-3).abs() < 1e-12);
    assert!((c.parted_at.unwrap() - 1.5).abs() < 1e-9);
    assert_eq!(c.tracking_lost_at, None);
}

#[test]
fn bent_joint_fails_the_joint_angles_in_degrees() {
    let a = run(None);
    let mut b = a.clone();
    b.rows[100].q[1] += 0.2f64.to_radians();
    let c = compare_trajectories("T", &a, &b, &names(), &Tolerances::default());
    assert_eq!(c.failing(), vec!["joint angles"]);
    let j = c.criterion("joint angles").unwrap();
    assert!((j.value.unwrap() - 0.2).abs() < 1e-9, "{j:?}");
    assert!(j.detail.contains("q2"));
    assert_eq!(j.at, Some(1.0));
}

#[test]
fn missing_collision_interval_fails_the_interval_criteria() {
    let a = run(Some((1.0, 2.0)));
    let b = run(None);
    let c = compare_trajectories("T", &a, &b, &names(), &Tolerances::default());
    let failing = c.failing();
    assert!(failing.contains(&"exact clearance intervals (at the samples), hexagon"), "{failing:?}");
    assert!(failing.contains(&"pseudo-distance intervals (along the arm), hexagon"));
    assert!(!failing.contains(&"tip position"));
    let k = c.criterion("exact clearance intervals (at the samples), hexagon").unwrap();
    assert_eq!(k.value, None); // different numbers of intervals: no shift to measure
    assert!(k.detail.contains("rapier: none"), "{}", k.detail);
}

#[test]
fn extra_collision_interval_fails() {
    let mut a = run(Some((1.0, 1.4)));
    let b = run(Some((1.0, 1.4)));
    // An extra, separate dip in the first run only, 0.5 s later.
    for r in a.rows.iter_mut().filter(|r| r.t > 2.2 && r.t < 2.5) {
        r.obstacles[0].clearance = -0.01;
    }
    let c = compare_trajectories("T", &a, &b, &names(), &Tolerances::default());
    assert_eq!(c.failing(), vec!["exact clearance intervals (at the samples), hexagon"]);
}

#[test]
fn interval_shifted_beyond_tolerance_fails_within_passes() {
    let a = run(Some((1.0, 2.0)));
    let near = run(Some((1.05, 2.0)));
    let far = run(Some((1.2, 2.0)));
    let tol = Tolerances::default();
    assert!(compare_trajectories("T", &a, &near, &names(), &tol).agree);
    let c = compare_trajectories("T", &a, &far, &names(), &tol);
    let k = c.criterion("exact clearance intervals (at the samples), hexagon").unwrap();
    assert!(!k.pass && (k.value.unwrap() - 0.2).abs() < 1e-6, "{k:?}");
}

#[test]
fn momentum_drift_fails_per_model() {
    let a = run(None);
    let mut b = a.clone();
    b.rows[50].momentum = Some(Vec2::new(0.0, 2e-3));
    let c = compare_trajectories("T", &a, &b, &names(), &Tolerances::default());
    assert_eq!(c.failing(), vec!["linear momentum, rapier"]);
    // The bond graph's tolerance is tighter.
    let mut a2 = a.clone();
    a2.rows[50].angular_momentum = Some(2e-6);
    let c = compare_trajectories("T", &a2, &a, &names(), &Tolerances::default());
    assert_eq!(c.failing(), vec!["angular momentum, bond graph"]);
}

#[test]
fn lost_tracking_cuts_the_judged_window() {
    let a = run(None);
    let mut b = a.clone();
    // From 2 s the Rapier run drifts away from the reference and from the bond graph.
    for r in b.rows.iter_mut().filter(|r| r.t >= 2.0 - 1e-9) {
        r.tip.y += 0.02;
    }
    let c = compare_trajectories("T", &a, &b, &names(), &Tolerances::default());
    assert_eq!(c.tracking_lost_by.as_deref(), Some("rapier"));
    assert!((c.tracking_lost_at.unwrap() - 2.0).abs() < 1e-9);
    assert!(c.cut_short);
    assert!((c.parted_at.unwrap() - 2.0).abs() < 1e-9);
    // Only one model lost tracking: that is a disagreement of its own; the tip is judged
    // on the samples before the cutoff only, and passes.
    assert_eq!(c.failing(), vec!["tracking lost"]);
    // A run that parts after both lose tracking is judged only up to the cutoff.
    let mut b2 = a.clone();
    for r in b2.rows.iter_mut() {
        if r.t >= 2.0 - 1e-9 {
            r.reference.y += 0.02; // both lose tracking at 2 s
            if r.t > 2.5 {
                r.tip.y += 0.05; // and the Rapier tip parts later
            }
        }
    }
    let mut a2 = a.clone();
    for r in a2.rows.iter_mut().filter(|r| r.t >= 2.0 - 1e-9) {
        r.reference.y += 0.02;
    }
    let c = compare_trajectories("T", &a2, &b2, &names(), &Tolerances::default());
    assert_eq!(c.tracking_lost_by.as_deref(), Some("both"));
    assert!(c.agree, "{:?}", c.failing());
    assert!(c.parted_at.unwrap() > 2.5);
    assert!(c.max_tip_difference_full_run > 0.04);
}

#[test]
fn different_sample_grids_fail() {
    let a = run(None);
    let mut b = a.clone();
    b.rows.truncate(200);
    let c = compare_trajectories("T", &a, &b, &names(), &Tolerances::default());
    assert!(c.failing().contains(&"sample times"));
}

#[test]
fn missing_momentum_columns_fail_not_pass() {
    let a = run(None);
    let mut b = a.clone();
    for r in &mut b.rows {
        r.momentum = None;
    }
    let c = compare_trajectories("T", &a, &b, &names(), &Tolerances::default());
    assert_eq!(c.failing(), vec!["linear momentum, rapier"]);
}

#[test]
fn a_verdict_on_a_window_of_one_sample_fails() {
    // Both runs lose tracking at the second sample: nothing is left to judge.
    let mut a = run(None);
    for r in a.rows.iter_mut().skip(1) {
        r.reference.y += 0.05;
    }
    let c = compare_trajectories("T", &a, &a.clone(), &names(), &Tolerances::default());
    assert!(!c.agree);
    assert_eq!(c.failing(), vec!["judged window"]);
}

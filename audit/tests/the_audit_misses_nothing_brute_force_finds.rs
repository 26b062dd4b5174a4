//! The guard of the audit's soundness: random obstacle motions (fast orbits that alias with
//! the samples, waypoints through the arm, turning bars) and random sample spacings, the
//! audit checked against a brute-force evaluation of the same motion on a grid fine enough
//! for it (no point of either shape moves more than 1 mm between grid points, up to 20,000
//! points an interval). Every
//! negative clearance brute force finds must lie in a reported contact, an unresolved part
//! or a coarse span; a report that says "certified clear" must have none.

use audit::{AuditReport, AuditSettings, PairKind, audit_model, audited_pairs};
use proptest::prelude::*;
use space_robot::Model;
use space_robot::math::Vec2;
use space_robot::robot::Kinematics;
use space_robot::scenario::{MotionParams, ObstacleParams, Scenario};
use space_robot::trajectory::Trajectory;

/// Grid spacing of the brute force, as the largest point displacement between grid points, m.
const GRID_STEP: f64 = 1e-3;

/// The kinds of motion drawn.
#[derive(Debug, Clone)]
enum Kind {
    /// Orbit of `radius` about a point near the arm, `period` s.
    Orbit { radius: f64, period: f64 },
    /// Straight through the arm between two times.
    Through { t0: f64, t1: f64 },
    /// A long bar turning at `rate` deg/s about a point near the arm.
    Bar { rate: f64 },
}

fn kind() -> impl Strategy<Value = Kind> {
    prop_oneof![
        // Periods down to the 1e3 m/s speed bound of validation.
        (0.03..0.25f64, prop_oneof![1e-3..5e-3f64, 0.01..2.0f64])
            .prop_map(|(radius, period)| Kind::Orbit { radius, period: period.max(std::f64::consts::TAU * radius / 990.0) }),
        (0.0..0.5f64, 0.0025..0.3f64).prop_map(|(t0, d)| Kind::Through { t0, t1: t0 + d }),
        (100.0..3600.0f64).prop_map(|rate| Kind::Bar { rate }),
    ]
}

/// The paper scenario with its square replaced by the drawn obstacle, near `at` on the arm.
fn scenario(kind: &Kind, at: Vec2, offset: f64) -> Scenario {
    let mut s = Scenario::paper();
    let o: &mut ObstacleParams = &mut s.obstacles[1];
    let c = [at.x, at.y + offset];
    o.rotation_rate = None;
    match *kind {
        Kind::Orbit { radius, period } => {
            o.center = [c[0] + radius, c[1]];
            o.motion = Some(MotionParams::Orbit { center: c, period });
        }
        Kind::Through { t0, t1 } => {
            o.center = [c[0], c[1] + 1.0];
            o.motion = Some(MotionParams::Waypoints {
                times: vec![t0.max(1e-3), t1.max(1e-3) + 1e-3],
                points: vec![[c[0], c[1] + 1.0], [c[0], c[1] - 1.0]],
            });
        }
        Kind::Bar { rate } => {
            o.center = c;
            o.polygon = None;
            o.vertices = Some(vec![[-0.3, -0.01], [0.3, -0.01], [0.3, 0.01], [-0.3, 0.01]]);
            o.motion = None;
            o.rotation_rate = Some(rate);
        }
    }
    s.validate().expect("a drawn scenario is valid");
    s
}

/// A slow arm motion from the initial pose, sampled at the given times.
fn trajectory(model: &Model, times: &[f64], turn: &[f64]) -> Trajectory {
    let t_end = *times.last().unwrap();
    let q = |t: f64| -> Vec<f64> { model.robot.initial_q.iter().zip(turn).map(|(q, d)| q + d * t / t_end).collect() };
    let rows = times.iter().map(|&t| crate::common::row(model, t, Vec2::zeros(), 0.0, &q(t))).collect();
    Trajectory { rows, ..Default::default() }
}

/// Whether time t of pair i is covered by a contact, an unresolved part or a coarse span.
fn excused(report: &AuditReport, pair: PairKind, t: f64) -> bool {
    let eps = 1e-9 * (1.0 + t.abs());
    let p = report.pairs().find(|p| p.pair == pair).expect("every pair is reported");
    p.contacts.iter().any(|c| t >= c.start - eps && t <= c.end + eps)
        || p.unresolved.iter().any(|u| t >= u.0 - eps && t <= u.1 + eps)
        || report.coarse.iter().any(|c| t >= c.start - eps && t <= c.end + eps)
}

/// Brute force over every sample interval: the first point of negative clearance that the
/// report does not cover, if any, and whether any negative point was seen.
fn uncovered(model: &Model, tr: &Trajectory, report: &AuditReport) -> (Option<(String, f64, f64)>, bool) {
    // The drawn obstacle's pairs: the arm moves slowly, so the others are the other tests'.
    let (obstacle_pairs, _) = audited_pairs(model.robot.n, model.obstacles.len());
    let pairs: Vec<PairKind> = obstacle_pairs[1].clone();
    let reach: f64 = model.robot.length.iter().sum::<f64>() + model.robot.joint1_offset + 1.0;
    let speed = model.obstacles.iter().map(|o| o.motion.max_point_speed(o.radius())).fold(0.0, f64::max);
    let mut kin = Kinematics::new(model.robot.n);
    let mut any = false;
    for w in tr.rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let dt = b.t - a.t;
        let turn: f64 = a.q.iter().zip(&b.q).map(|(x, y)| (y - x).abs()).sum();
        let n = (((turn * reach + speed * dt) / GRID_STEP).ceil() as usize).clamp(2, 20_000);
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let t = a.t + s * dt;
            let q: Vec<f64> = a.q.iter().zip(&b.q).map(|(x, y)| x + s * (y - x)).collect();
            kin.update(&model.robot, Vec2::zeros(), 0.0, &q);
            for &pair in &pairs {
                let c = match pair {
                    PairKind::Obstacle { body, obstacle } => model.shapes.body_clearance(&kin, body, obstacle, t),
                    PairKind::SelfPair { a, b } => model.shapes.body_body_clearance(&kin, a, b),
                };
                if c < 0.0 {
                    any = true;
                    if !excused(report, pair, t) {
                        return (Some((format!("{pair:?}"), t, c)), any);
                    }
                }
            }
        }
    }
    (None, any)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn every_contact_brute_force_finds_is_reported_and_nothing_certified_clear_touches(
        kind in kind(),
        joint in 2usize..=6,
        offset in -0.15..0.15f64,
        steps in proptest::collection::vec(1e-3..1.0f64, 2..8),
        scale in prop_oneof![Just(1e-3), Just(0.01), Just(1.0)],
        turn in proptest::collection::vec(-0.6..0.6f64, 6),
    ) {
        let probe = Model::new(&Scenario::paper());
        let mut kin = Kinematics::new(probe.robot.n);
        kin.update(&probe.robot, Vec2::zeros(), 0.0, &probe.robot.initial_q);
        let s = scenario(&kind, kin.points[joint - 1], offset);
        let model = Model::new(&s);
        let mut times = vec![0.0];
        for d in &steps {
            times.push(times.last().unwrap() + d * scale);
        }
        let tr = trajectory(&model, &times, &turn);
        let report = audit_model(&model, &tr, &AuditSettings::default()).unwrap();
        let (miss, any) = uncovered(&model, &tr, &report);
        let unresolved = report.has_unresolved();
        eprintln!("case: brute-force contact {any}, audit contact {}, unresolved {unresolved}, certified {}", report.any_contact, report.certified_clear);
        prop_assert!(miss.is_none(), "brute force finds {miss:?} outside every contact and unresolved span: {kind:?}");
        prop_assert!(!(report.certified_clear && any), "certified clear, yet brute force finds contact: {kind:?}");
    }
}

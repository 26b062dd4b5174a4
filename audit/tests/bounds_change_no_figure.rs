//! The audit computes a pair's exact clearance at a sample only where it can change the
//! report (a cheap lower bound stands for it elsewhere). The claim: on random walks that
//! graze, cross and leave the obstacles and fold the arm on itself, every pair's least
//! sampled clearance, its time and its sampled contacts are those of the exact clearance
//! computed at every sample, bit for bit (the least clearance to each obstacle too); and no
//! bound ever exceeds the exact value, overlapping shapes included.

use audit::{AuditSettings, PairKind, audit_model, audit_reader, audited_pairs};
use proptest::prelude::*;
use space_robot::Model;
use space_robot::intervals::negative_intervals;
use space_robot::robot::Kinematics;
use space_robot::scenario::Scenario;
use space_robot::trajectory::{ReadOptions, SampleReader};

/// The paper scenario with six more squares around the arm, so that several bodies near
/// obstacles at once (the least clearance to one changes body between samples).
fn crowded() -> Scenario {
    let mut s = Scenario::paper();
    let square = s.obstacles[1].clone();
    for (k, c) in [[0.3, 0.45], [0.6, 0.3], [0.45, 0.75], [0.8, 0.45], [0.2, 0.2], [0.65, 0.6]].into_iter().enumerate() {
        s.obstacles.push(space_robot::scenario::ObstacleParams { name: format!("square {k}"), center: c, ..square.clone() });
    }
    s.validate().expect("the crowded scenario is valid");
    s
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn the_bounds_change_no_sampled_figure(seed in any::<u64>(), step in prop_oneof![1e-3..1e-2f64, 0.02..0.1f64]) {
        let model = Model::new(&Scenario::paper());
        let tr = crate::common::walk(&model, 600, step, seed);
        let settings = AuditSettings { continuous: false, ..AuditSettings::default() };
        let report = audit_model(&model, &tr, &settings).unwrap();
        let times: Vec<f64> = tr.rows.iter().map(|r| r.t).collect();
        let (obstacle_pairs, self_pairs) = audited_pairs(model.robot.n, model.obstacles.len());
        for (p, audit) in obstacle_pairs.into_iter().flatten().chain(self_pairs).zip(report.pairs()) {
            prop_assert_eq!(p, audit.pair);
            let exact = crate::common::exact_series(&model, &tr, p);
            let (k, least) = exact.iter().enumerate().fold((0, f64::INFINITY), |m, (k, &c)| if c < m.1 { (k, c) } else { m });
            prop_assert_eq!(audit.min_clearance.to_bits(), least.to_bits(), "{}", audit.label);
            prop_assert_eq!(audit.min_at, times[k], "{}", audit.label);
            prop_assert_eq!(&audit.contacts, &negative_intervals(&times, &exact, settings.merge_gap), "{}", audit.label);
        }
        for (o, ob) in report.obstacles.iter().enumerate() {
            let n_body = model.robot.n + 1;
            let bodies: Vec<Vec<f64>> = (0..n_body).map(|b| crate::common::exact_series(&model, &tr, PairKind::Obstacle { body: b, obstacle: o })).collect();
            let least: Vec<f64> = (0..tr.rows.len()).map(|i| bodies.iter().map(|s| s[i]).fold(f64::INFINITY, f64::min)).collect();
            prop_assert_eq!(&ob.clearance_series, &least, "{}", ob.name);
        }
    }

    #[test]
    fn a_file_of_poses_alone_gets_the_report_of_exact_least_clearances(seed in any::<u64>(), step in prop_oneof![1e-3..1e-2f64, 0.02..0.1f64]) {
        // Without plot series or a clearance column the least clearance to an obstacle is
        // itself made exact only where its streams change sign: the barrier's intervals must
        // be those of the in-memory audit, which makes it exact at every sample.
        let model = Model::new(&crowded());
        let tr = crate::common::walk(&model, 400, step, seed);
        let settings = AuditSettings::default();
        let mem = audit_model(&model, &tr, &settings).unwrap();
        let text = crate::common::poses_csv(&tr);
        let reader = SampleReader::new(text.as_bytes(), model.robot.n, model.obstacles.len(), &ReadOptions::default()).unwrap();
        let poses = audit_reader(&model, reader, &settings).unwrap();
        for (a, b) in mem.obstacles.iter().zip(&poses.obstacles) {
            prop_assert_eq!(&a.barrier, &b.barrier, "{}", a.name);
            prop_assert_eq!(&a.bodies, &b.bodies, "{}", a.name);
            prop_assert_eq!((a.min_clearance, a.min_at, &a.contacts), (b.min_clearance, b.min_at, &b.contacts));
        }
        prop_assert_eq!(&mem.self_collision, &poses.self_collision);
        let (mut x, mut y) = (mem.continuous, poses.continuous);
        (x.distance_evals, y.distance_evals) = (0, 0);
        prop_assert_eq!(x, y);
    }

    #[test]
    fn no_bound_exceeds_the_exact_clearance(seed in any::<u64>()) {
        let model = Model::new(&Scenario::paper());
        let tr = crate::common::walk(&model, 200, 0.2, seed);
        let mut kin = Kinematics::new(model.robot.n);
        let (obstacle_pairs, self_pairs) = audited_pairs(model.robot.n, model.obstacles.len());
        let sh = &model.shapes;
        for r in &tr.rows {
            kin.update(&model.robot, r.base, r.phi, &r.q);
            for p in obstacle_pairs.iter().flatten().chain(&self_pairs) {
                let (bound, exact) = match *p {
                    PairKind::Obstacle { body, obstacle } => (
                        sh.body_clearance_bound(&kin, body, obstacle, sh.obstacle_motions[obstacle].center_at(r.t)),
                        sh.body_clearance(&kin, body, obstacle, r.t),
                    ),
                    PairKind::SelfPair { a, b } => (sh.body_body_clearance_bound(&kin, a, b), sh.body_body_clearance(&kin, a, b)),
                };
                prop_assert!(bound <= exact, "{p:?} at t = {}: bound {bound} > exact {exact}", r.t);
            }
        }
    }
}

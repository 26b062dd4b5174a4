//! Where a pair closes in, every sample sets a new least clearance; such samples wait in a
//! window and are made exact lowest bound first, each exact value proving its neighbours
//! above the least through the displacement bound. The claims: on long, finely sampled walks
//! (several windows) every pair's least clearance and its time are still those of the exact
//! clearance at every sample, bit for bit; and a steady approach of thousands of samples costs
//! a small fraction of one exact distance a sample.

use audit::{AuditSettings, audit_reader, audit_self_pairs, audited_pairs};
use proptest::prelude::*;
use space_robot::Model;
use space_robot::intervals::negative_intervals;
use space_robot::math::Vec2;
use space_robot::scenario::Scenario;
use space_robot::trajectory::{ReadOptions, SampleReader, Trajectory};

use crate::common::{exact_series, poses_csv, row, walk};

/// Every pair's least clearance, its time and its contacts against the exact clearance at
/// every sample of `tr`.
fn assert_exact_minima(model: &Model, tr: &Trajectory, report: &audit::AuditReport, gap: f64) -> Result<(), TestCaseError> {
    let times: Vec<f64> = tr.rows.iter().map(|r| r.t).collect();
    let (obstacle_pairs, self_pairs) = audited_pairs(model.robot.n, model.obstacles.len());
    for (p, audit) in obstacle_pairs.into_iter().flatten().chain(self_pairs).zip(report.pairs()) {
        let exact = exact_series(model, tr, p);
        let (k, least) = exact.iter().enumerate().fold((0, f64::INFINITY), |m, (k, &c)| if c < m.1 { (k, c) } else { m });
        prop_assert_eq!(audit.min_clearance.to_bits(), least.to_bits(), "{}", audit.label);
        prop_assert_eq!(audit.min_at, times[k], "{}", audit.label);
        prop_assert_eq!(&audit.contacts, &negative_intervals(&times, &exact, gap), "{}", audit.label);
    }
    Ok(())
}

/// The audit of `tr`'s poses alone, as a file gives them (no plot series, no clearance column).
fn audit_poses(model: &Model, tr: &Trajectory, settings: &AuditSettings) -> audit::AuditReport {
    let text = poses_csv(tr);
    let reader = SampleReader::new(text.as_bytes(), model.robot.n, model.obstacles.len(), &ReadOptions::default()).unwrap();
    audit_reader(model, reader, settings).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    #[test]
    fn a_long_fine_walk_keeps_the_least_clearances_of_every_sample(seed in any::<u64>(), step in 1e-4..3e-3f64) {
        let model = Model::new(&Scenario::paper());
        let tr = walk(&model, 3500, step, seed);
        let settings = AuditSettings { continuous: false, ..AuditSettings::default() };
        assert_exact_minima(&model, &tr, &audit_poses(&model, &tr, &settings), settings.merge_gap)?;
    }
}

#[test]
fn a_steady_approach_costs_a_small_fraction_of_the_samples() {
    // The whole robot glides towards the hexagon: every obstacle pair closes in at every one
    // of the 5000 samples (five windows), the self pairs keep their shape.
    let scenario = Scenario::paper();
    let model = Model::new(&scenario);
    let (q, base, phi) = (model.robot.initial_q.clone(), model.robot.initial_base, model.robot.initial_phi);
    let towards = (Vec2::from(scenario.obstacles[0].center) - base).normalize();
    let first = row(&model, 0.0, base, phi, &q);
    let travel = 0.8 * first.obstacles[0].clearance;
    let n = 5000;
    let rows = (0..n).map(|i| row(&model, i as f64 * 1e-3, base + travel * (i as f64 / n as f64) * towards, phi, &q)).collect();
    let tr = Trajectory { rows, ..Default::default() };
    let settings = AuditSettings::default();
    let report = audit_poses(&model, &tr, &settings);
    assert_exact_minima(&model, &tr, &report, settings.merge_gap).unwrap();
    // New least clearances of the obstacle pairs, which the rule "exact where the bound is not
    // above the least so far" evaluated one by one.
    let (obstacle_pairs, _) = audited_pairs(model.robot.n, model.obstacles.len());
    let records: usize = obstacle_pairs
        .iter()
        .flatten()
        .map(|&p| {
            exact_series(&model, &tr, p)
                .iter()
                .scan(f64::INFINITY, |m, &c| {
                    Some(
                        c < *m && {
                            *m = c;
                            true
                        },
                    )
                })
                .filter(|&r| r)
                .count()
        })
        .sum();
    assert!(records > 5 * n, "the approach sets {records} new least clearances");
    let self_evals = audit_self_pairs(&model, &tr, &settings).unwrap().continuous.distance_evals;
    let obstacle_evals = report.continuous.distance_evals - self_evals;
    assert!(obstacle_evals * 20 < records as u64, "{obstacle_evals} exact distances for {records} new least clearances");
}

//! Guards the streaming core: its interval builder equals the batch `negative_intervals`,
//! and the audit streamed from CSV on three threads equals the one of the rows in memory.

use audit::{AuditSettings, NegativeIntervals, audit_model, audit_reader};
use bondgraph_model::{BondGraphModel, Method, simulate};
use proptest::prelude::*;
use space_robot::intervals::negative_intervals;
use space_robot::run::NoProgress;
use space_robot::trajectory::{ReadOptions, SampleReader};
use space_robot::{Model, Scenario};

proptest! {
    #[test]
    fn streamed_intervals_equal_the_batch_ones(
        steps in prop::collection::vec(1e-3f64..0.2, 1..80),
        values in prop::collection::vec(-1.0f64..1.0, 80),
        gap in 0.0f64..0.3,
    ) {
        let times: Vec<f64> = steps.iter().scan(0.0, |t, d| { *t += d; Some(*t) }).collect();
        let values = &values[..times.len()];
        let mut b = NegativeIntervals::new(gap);
        for (&t, &v) in times.iter().zip(values) {
            b.push(t, v);
        }
        prop_assert_eq!(b.finish(), negative_intervals(&times, values, gap));
    }
}

#[test]
fn streaming_from_csv_equals_the_audit_in_memory() {
    let mut s = Scenario::paper();
    s.obstacles[0].center = [0.95, 0.72]; // a contact, so that intervals are compared
    s.duration = 25.0;
    s.validate().unwrap();
    let tr = simulate(&BondGraphModel::new(&s), s.stage("I").unwrap(), Method::default(), &NoProgress).unwrap().trajectory;
    let model = Model::new(&s);
    let settings = AuditSettings::default();
    let mem = audit_model(&model, &tr, &settings).unwrap();
    let text = tr.to_csv().unwrap();
    let r = SampleReader::new(text.as_bytes(), model.robot.n, model.obstacles.len(), &ReadOptions::default()).unwrap();
    let streamed = audit_reader(&model, r, &settings).unwrap();
    assert!(mem.any_contact);
    // The CSV holds every value with round-trip precision: the two audits see the same
    // numbers, so everything but the plot series (kept only in memory) is identical.
    assert_eq!(mem.continuous, streamed.continuous);
    assert_eq!(mem.self_collision, streamed.self_collision);
    assert_eq!(mem.column_checks, streamed.column_checks);
    for (a, b) in mem.obstacles.iter().zip(&streamed.obstacles) {
        assert_eq!(a.bodies, b.bodies);
        assert_eq!(a.barrier, b.barrier);
        assert_eq!((a.min_clearance, a.min_at, &a.contacts), (b.min_clearance, b.min_at, &b.contacts));
        assert_eq!(a.clearance_series.len(), tr.rows.len());
        assert!(b.clearance_series.is_empty());
    }
}

#[test]
fn self_pairs_audited_once_and_the_rows_own_clearances_give_the_whole_audit() {
    // A campaign audits a shared run's self pairs once, for the first case that asks, and
    // joins that to every case's obstacle pairs, taking the rows' restated clearance columns
    // as they are (audit_sampled): the report must be the one the case's whole, checked
    // audit gives, but for the column checks it no longer makes.
    let mut s = Scenario::paper();
    s.duration = 20.0;
    s.validate().unwrap();
    let tr = simulate(&BondGraphModel::new(&s), s.stage("I").unwrap(), Method::default(), &NoProgress).unwrap().trajectory;
    let settings = AuditSettings::default();
    let shared = audit::audit_self_pairs(&Model::new(&s), &tr, &settings).unwrap();
    for x in [0.85, 0.95] {
        let mut case = s.clone();
        case.obstacles[0].center = [x, 0.72];
        case.validate().unwrap();
        let model = Model::new(&case);
        let mut rows = tr.rows.clone();
        model.restate_obstacles(&mut rows);
        let tr = space_robot::trajectory::Trajectory { rows, ..tr.clone() };
        let whole = audit_model(&model, &tr, &settings).unwrap();
        let sampled = audit::audit_sampled(&model, &tr, &settings, None).unwrap();
        assert_eq!(audit::audit_sampled(&model, &tr, &settings, Some(&shared)).unwrap(), sampled, "hexagon at x = {x}");
        assert_eq!((&sampled.obstacles, &sampled.self_collision), (&whole.obstacles, &whole.self_collision), "hexagon at x = {x}");
        // The rows' obstacle columns are the audit's own values, bit for bit: the checked
        // audit finds them at a difference of 0, and the sampled one takes them as they are.
        let is_clearance = |c: &&audit::ColumnCheck| c.column.starts_with("pseudo") || c.column.starts_with("clearance");
        let checked: Vec<_> = whole.column_checks.iter().filter(is_clearance).collect();
        assert_eq!(checked.len(), 3 * case.obstacles.len());
        assert!(checked.iter().all(|c| c.rows as usize == tr.rows.len() && c.max_difference == 0.0), "{checked:?}");
        assert!(!sampled.column_checks.iter().any(|c| is_clearance(&c)));
        let others = |r: &audit::AuditReport| r.column_checks.iter().filter(|c| !is_clearance(c)).cloned().collect::<Vec<_>>();
        assert_eq!(others(&sampled), others(&whole));
    }
}

//! The audit must catch a contact that falls between two samples: a straight arm that
//! swings through the hexagon between two samples at both of which it is clear.

use audit::{AuditSettings, audit_model};
use space_robot::Model;
use space_robot::math::Vec2;
use space_robot::scenario::Scenario;
use space_robot::trajectory::{Row, Trajectory};

use crate::common;
use common as exact;

fn swing(model: &Model, from_deg: f64, to_deg: f64) -> Trajectory {
    let q = |d: f64| {
        let mut q = vec![0.0; model.robot.n];
        q[0] = d.to_radians();
        q
    };
    let rows: Vec<Row> =
        vec![exact::row(model, 0.0, Vec2::zeros(), 0.0, &q(from_deg)), exact::row(model, 0.01, Vec2::zeros(), 0.0, &q(to_deg))];
    Trajectory { rows, ..Default::default() }
}

#[test]
fn contact_between_two_clear_samples_is_found() {
    let s = Scenario::paper();
    let model = Model::new(&s);
    let tr = swing(&model, 30.0, 90.0);
    // Both samples are clear of every obstacle.
    for r in &tr.rows {
        assert!(r.obstacles.iter().all(|o| o.clearance > 0.0), "{:?}", r.obstacles);
    }
    let report = audit_model(&model, &tr, &AuditSettings::default()).unwrap();
    let hex = &report.obstacles[0];
    assert_eq!(hex.barrier.exact.len(), 0, "no contact at the samples");
    assert_eq!(hex.contacts.len(), 1, "{hex:#?}");
    let found: Vec<_> = hex.bodies.iter().flat_map(|b| b.between_samples.iter().map(move |c| (b.label.clone(), c.clone()))).collect();
    assert!(!found.is_empty());
    assert!(report.any_contact);
    assert!(report.continuous.contacts_found >= 1);
    assert!(hex.min_clearance < 0.0);

    // Independent check: the first instant of contact under the same (linearly
    // interpolated joint angle) motion, by dense sampling with the hand-written distance.
    let hexv: Vec<Vec2> = model.obstacles[0].world_vertices().collect();
    let n = 20000;
    let mut first = None;
    let mut last = None;
    let mut deepest = f64::INFINITY;
    for i in 0..=n {
        let s = i as f64 / n as f64;
        let mut q = vec![0.0; model.robot.n];
        q[0] = (30.0 + 60.0 * s).to_radians();
        let d = exact::body_polygons(&model, Vec2::zeros(), 0.0, &q)
            .iter()
            .map(|p| exact::signed_distance(p, &hexv))
            .fold(f64::INFINITY, f64::min);
        deepest = deepest.min(d);
        if d < 0.0 {
            first.get_or_insert(0.01 * s);
            last = Some(0.01 * s);
        }
    }
    let (first, last) = (first.unwrap(), last.unwrap());
    eprintln!("continuous check: {:?}; contacts {:?}; dense check {first}–{last} s, depth {deepest}", report.continuous, hex.contacts);
    let start = found.iter().map(|f| f.1.start).fold(f64::INFINITY, f64::min);
    let end = found.iter().map(|f| f.1.end).fold(f64::NEG_INFINITY, f64::max);
    assert!((hex.contacts[0].start - first).abs() < 2e-6, "start {} vs {first}", hex.contacts[0].start);
    assert!((start - first).abs() < 2e-6);
    assert!((end - last).abs() < 2e-6, "end {end} vs {last}");
    assert!((hex.min_clearance - deepest).abs() < 1e-4, "depth {} vs {deepest}", hex.min_clearance);
    // The square is not reached by this swing.
    assert!(report.obstacles[1].contacts.is_empty());
}

#[test]
fn sampled_check_alone_misses_it() {
    let s = Scenario::paper();
    let model = Model::new(&s);
    let tr = swing(&model, 30.0, 90.0);
    let report = audit_model(&model, &tr, &AuditSettings { continuous: false, ..AuditSettings::default() }).unwrap();
    assert!(report.obstacles[0].contacts.is_empty());
    assert!(!report.any_contact);
}

#[test]
fn a_clear_swing_is_certified_clear() {
    let s = Scenario::paper();
    let model = Model::new(&s);
    // From −10° to −20°: the arm points away from the base and passes under the square.
    let tr = swing(&model, -10.0, -20.0);
    let report = audit_model(&model, &tr, &AuditSettings::default()).unwrap();
    assert!(!report.any_contact, "{report:#?}");
    assert_eq!(report.continuous.unresolved, 0);
}

//! The audit must flag self-collision between non-adjacent bodies on a folded arm, and
//! must not flag the always-overlapping adjacent links of a straight arm.

use audit::{AuditSettings, PairKind, audit_model};
use space_robot::Model;
use space_robot::math::Vec2;
use space_robot::scenario::Scenario;
use space_robot::trajectory::Trajectory;

use crate::common;
use common as exact;

fn hold(model: &Model, q_deg: &[f64]) -> Trajectory {
    let q: Vec<f64> = q_deg.iter().map(|d| d.to_radians()).collect();
    // Base far away from the obstacles: only self-collision can happen.
    let base = Vec2::new(-5.0, -5.0);
    Trajectory { rows: (0..=20).map(|k| exact::row(model, k as f64 * 0.01, base, 0.0, &q)).collect(), ..Default::default() }
}

#[test]
fn folded_arm_collides_with_itself() {
    let model = Model::new(&Scenario::paper());
    let report = audit_model(&model, &hold(&model, &[0.0, 170.0, 170.0, 0.0, 0.0, 0.0]), &AuditSettings::default()).unwrap();
    assert!(report.any_contact);
    assert_eq!(report.self_contacts.len(), 1);
    assert!((report.self_contacts[0].start - 0.0).abs() < 1e-12 && (report.self_contacts[0].end - 0.2).abs() < 1e-12);
    let hit: Vec<&str> = report.self_collision.iter().filter(|p| !p.contacts.is_empty()).map(|p| p.label.as_str()).collect();
    assert!(hit.contains(&"link 1 – link 3"), "{hit:?}");
    // Agreement with the independent polygon distance for every non-adjacent pair.
    let q: Vec<f64> = [0.0f64, 170.0, 170.0, 0.0, 0.0, 0.0].iter().map(|d| d.to_radians()).collect();
    let polys = exact::body_polygons(&model, Vec2::new(-5.0, -5.0), 0.0, &q);
    for p in &report.self_collision {
        let PairKind::SelfPair { a, b } = p.pair else { panic!("not a self pair") };
        assert!(b >= a + 2);
        let mine = exact::signed_distance(&polys[a], &polys[b]);
        assert!((mine - p.min_clearance).abs() < 1e-9, "{}: mine {mine}, audit {}", p.label, p.min_clearance);
    }
    assert!(report.obstacles.iter().all(|o| o.contacts.is_empty()));
}

#[test]
fn straight_arm_has_no_self_collision() {
    let model = Model::new(&Scenario::paper());
    let report = audit_model(&model, &hold(&model, &[0.0; 6]), &AuditSettings::default()).unwrap();
    assert!(!report.any_contact, "{:?}", report.self_contacts);
    // 6 links: base–link 2..6 (5) and link i–link j, j ≥ i + 2 (10).
    assert_eq!(report.self_collision.len(), 15);
}

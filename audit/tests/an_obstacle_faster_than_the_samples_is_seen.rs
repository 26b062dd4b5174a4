//! The attack's cases: an obstacle that orbits once a millisecond, in step with samples one
//! second apart (every sample sees it in the same place), must be found in contact between
//! every two samples — not once per interval, and never "certified clear".

use audit::{AuditReport, AuditSettings, audit_model};
use space_robot::Model;
use space_robot::math::Vec2;
use space_robot::scenario::{MotionParams, Scenario};
use space_robot::trajectory::Trajectory;

/// `xcheck scenario --moving` with the debris on a 0.1 m orbit of period 1 ms through the arm.
fn orbit_scenario() -> Scenario {
    let mut s = Scenario::paper_moving();
    let d = s.obstacles.iter_mut().find(|o| o.name == "debris").expect("the moving example has debris");
    d.center = [1.73, 0.7];
    d.motion = Some(MotionParams::Orbit { center: [1.63, 0.7], period: 1e-3 });
    d.rotation_rate = Some(0.0);
    s.validate().unwrap();
    s
}

/// The initial pose held at every time of `times`.
fn still(model: &Model, times: &[f64]) -> Trajectory {
    let rows = times.iter().map(|&t| crate::common::row(model, t, Vec2::zeros(), 0.0, &model.robot.initial_q)).collect();
    Trajectory { rows, ..Default::default() }
}

fn debris(r: &AuditReport) -> &audit::ObstacleAudit {
    r.obstacles.iter().find(|o| o.name == "debris").unwrap()
}

#[test]
fn a_millisecond_orbit_is_in_contact_between_every_two_samples_a_second_apart() {
    let s = orbit_scenario();
    let model = Model::new(&s);
    let times: Vec<f64> = (0..=60).map(f64::from).collect();
    let r = audit_model(&model, &still(&model, &times), &AuditSettings::default()).unwrap();
    let d = debris(&r);
    // The orbit crosses the arm twice each millisecond: with the 0.1 s merge gap the
    // contacts join into one stretch over the whole run.
    assert_eq!(d.contacts.len(), 1, "{:?}", d.contacts);
    assert!(d.contacts[0].start < 0.01 && d.contacts[0].end > 59.99, "{:?}", d.contacts);
    assert!(d.min_clearance < 0.0 && r.any_contact && !r.certified_clear);
}

#[test]
fn two_samples_a_minute_apart_see_the_whole_minute() {
    let s = orbit_scenario();
    let model = Model::new(&s);
    let r = audit_model(&model, &still(&model, &[0.0, 60.0]), &AuditSettings::default()).unwrap();
    let d = debris(&r);
    // 60 000 revolutions between two samples: the search still finds the contacts of the
    // whole minute, joined across the merge gap (a body whose search runs out of budget is
    // unresolved, never clear).
    assert_eq!(d.contacts.len(), 1, "{:?}", d.contacts);
    assert!(d.contacts[0].start < 0.01 && d.contacts[0].end > 59.99, "{:?}", d.contacts);
    assert!(!r.certified_clear && r.exit_code() == 1);
}

#[test]
fn a_millisecond_window_anywhere_shows_the_contact() {
    let s = orbit_scenario();
    let model = Model::new(&s);
    for t0 in [0.1, 30.0] {
        let r = audit_model(&model, &still(&model, &[t0, t0 + 1e-3]), &AuditSettings::default()).unwrap();
        assert!(!debris(&r).contacts.is_empty(), "window at {t0} s");
    }
}

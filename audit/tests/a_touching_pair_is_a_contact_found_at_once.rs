//! A pair resting in touch (an exact clearance of 0, neither apart nor overlapping) is a
//! contact, found at once: the search does not bisect every interval to its finest piece
//! looking for a negative clearance (the attack's touching file spent the whole 2^24
//! budget, 23.6 s, before its exit 1).

use audit::{AuditSettings, PairKind, audit_model};
use space_robot::Model;
use space_robot::math::Vec2;
use space_robot::scenario::Scenario;
use space_robot::trajectory::Trajectory;

/// The robot standing still for `samples` rows 0.01 s apart, its base at (x, 0.15), the arm
/// folded back over the base (away from the square).
fn still(model: &Model, samples: usize, x: f64) -> Trajectory {
    let q = [180f64.to_radians(), 0.0, 0.0, 0.0, 0.0, 0.0];
    let rows = (0..samples).map(|i| crate::common::row(model, i as f64 * 0.01, Vec2::new(x, 0.15), 0.0, &q)).collect();
    Trajectory { rows, ..Default::default() }
}

/// The base–square pair's audit.
fn base_square(r: &audit::AuditReport) -> &audit::PairAudit {
    r.pairs().find(|p| matches!(p.pair, PairKind::Obstacle { body: 0, obstacle: 1 })).unwrap()
}

#[test]
fn a_base_resting_against_an_obstacle_is_a_contact_without_a_search() {
    let s = Scenario::paper();
    let model = Model::new(&s);
    // The square's left edge is at x = 1.925 and the base is 1 m wide: find a base position
    // where parry's clearance is exactly zero.
    let mut x = 1.425f64;
    let touching = (0..200).find_map(|_| {
        let r = audit_model(&model, &still(&model, 2, x), &AuditSettings::default()).unwrap();
        let c = base_square(&r).min_clearance;
        if c == 0.0 {
            return Some(x);
        }
        x = if c > 0.0 { x.next_up() } else { x.next_down() };
        None
    });
    let x = touching.expect("a base position touching the square exactly");
    let samples = 2_001;
    let r = audit_model(&model, &still(&model, samples, x), &AuditSettings::default()).unwrap();
    let pair = base_square(&r);
    assert_eq!(pair.min_clearance, 0.0);
    assert!(r.any_contact && !r.certified_clear);
    assert_eq!(pair.contacts.len(), 1, "one contact over the whole run: {:?}", pair.contacts);
    assert!(pair.contacts[0].start <= 0.0 + 1e-12 && pair.contacts[0].end >= 20.0 - 1e-12, "{:?}", pair.contacts);
    let c = &r.continuous;
    assert!(c.search_budget_spent_at.is_none(), "{c:?}");
    // Each interval: the certificate's two ends and the deepest point's refinement (42), not
    // the 2^16 evaluations of a bisection to the finest piece.
    assert!(c.distance_evals < (samples as u64) * 200, "{c:?}");
}

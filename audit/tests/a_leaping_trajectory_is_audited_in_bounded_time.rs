//! The attack's case: a trajectory whose base leaps ±10 km between samples. The search
//! between samples is bounded by its budget (`max_search_evaluations`), counted in signed
//! distances, never in wall time: past it every interval not certified at once is
//! unresolved, the audit says where the budget ran out, and nothing is certified clear.

use audit::{AuditSettings, audit_model};
use space_robot::Model;
use space_robot::math::Vec2;
use space_robot::scenario::Scenario;
use space_robot::trajectory::Trajectory;

/// `samples` rows 0.01 s apart at the initial joint angles, the base at `base(i)`.
fn leaping(model: &Model, samples: usize, base: impl Fn(usize) -> Vec2) -> Trajectory {
    let q = &model.robot.initial_q;
    let rows = (0..samples).map(|i| crate::common::row(model, i as f64 * 0.01, base(i), 0.0, q)).collect();
    Trajectory { rows, ..Default::default() }
}

/// Pairs the paper robot's audit checks: 7 bodies × 2 obstacles and 15 self pairs.
const PAIRS: u64 = 7 * 2 + 15;

#[test]
fn a_base_leaping_through_the_obstacles_spends_at_most_the_budget() {
    let s = Scenario::paper();
    let model = Model::new(&s);
    let samples = 200;
    let budget = 20_000;
    // Between x = 0 and x = 10 km: every interval sweeps the arm through both obstacles.
    let traj = leaping(&model, samples, |i| Vec2::new(if i % 2 == 1 { 1e4 } else { 0.0 }, 0.0));
    // Leaps searched however far, so that the budget is what bounds the work.
    let settings = AuditSettings { max_search_evaluations: budget, max_leap: f64::INFINITY, ..AuditSettings::default() };
    let r = audit_model(&model, &traj, &settings).unwrap();
    let c = &r.continuous;
    // At the samples every pair is evaluated once; between them, the cast hint's three
    // probes per searched interval and the search itself, which stops at the budget of each
    // kind of pair (obstacle, self).
    let at_samples = samples as u64 * PAIRS;
    let probes = 3 * c.casts;
    assert!(c.distance_evals <= at_samples + probes + 2 * budget, "{c:?}");
    assert!(c.search_budget_spent_at.is_some(), "{c:?}");
    assert!(!r.certified_clear && r.any_contact, "the arm crosses the obstacles: {c:?}");
    // Unresolved intervals that touch are joined: a pair's spans are in order and apart.
    for p in r.pairs() {
        assert!(p.unresolved.windows(2).all(|w| w[0].1 < w[1].0), "{}: {:?}", p.label, p.unresolved);
    }
    let longest = r.pairs().flat_map(|p| p.unresolved.iter().map(|u| u.1 - u.0)).fold(0.0, f64::max);
    assert!(longest > 0.5, "a spent budget leaves long unresolved spans, not one per interval: {longest} s");
    assert!(r.text().contains("--limit search"), "{}", r.text());
}

#[test]
fn a_rigid_leap_far_from_the_obstacles_needs_no_search() {
    // The whole robot moves rigidly, 10 km at a time, never near an obstacle: no body moves
    // relative to another (the self pairs' bound is taken in the base's frame) and every
    // obstacle is 10 km away at both ends, so every interval is certified at once.
    let s = Scenario::paper();
    let model = Model::new(&s);
    let samples = 200;
    let traj = leaping(&model, samples, |i| Vec2::new(1e4 * (1 + i % 2) as f64, 0.0));
    let r = audit_model(&model, &traj, &AuditSettings::default()).unwrap();
    let c = &r.continuous;
    assert_eq!(c.certified_at_once, c.intervals, "{c:?}");
    // No search: at most one exact distance per pair and sample (fewer where a bound decides).
    assert!(c.distance_evals <= samples as u64 * PAIRS, "{c:?}");
    assert!(r.certified_clear && c.search_budget_spent_at.is_none());
}

#[test]
fn the_default_budget_ends_a_ten_kilometre_leap_every_sample() {
    // The attack's file: before the budget this ran for hours (its work grew with the
    // leap). Now its work is bounded by the default budget, whatever the leap.
    let s = Scenario::paper();
    let model = Model::new(&s);
    let samples = 600;
    let traj = leaping(&model, samples, |i| Vec2::new(if i % 2 == 1 { 1e4 } else { -1e4 }, 0.0));
    let settings = AuditSettings { max_leap: f64::INFINITY, ..AuditSettings::default() };
    let r = audit_model(&model, &traj, &settings).unwrap();
    let c = &r.continuous;
    let bound = samples as u64 * PAIRS + 3 * c.casts + 2 * settings.max_search_evaluations;
    assert!(c.distance_evals <= bound, "{c:?}");
    assert!(!r.certified_clear);
}

#[test]
fn a_leap_past_an_obstacle_farther_than_the_leap_limit_is_coarse_at_once() {
    // The attack's ±999 km leaps at the default limits: every interval sweeps the arm
    // through both obstacles, so none is certified, and none is searched either: each is a
    // coarse span named by the leap, with no evaluation spent between samples.
    let s = Scenario::paper();
    let model = Model::new(&s);
    let samples = 2_000;
    let traj = leaping(&model, samples, |i| Vec2::new(if i % 2 == 1 { 9.99e5 } else { -9.99e5 }, 0.0));
    let r = audit_model(&model, &traj, &AuditSettings::default()).unwrap();
    let c = &r.continuous;
    assert!(!r.certified_clear);
    assert_eq!(r.coarse.len(), samples - 1, "every interval a coarse span: {:?}", r.coarse.first());
    assert!(r.coarse[0].reason.contains("--limit leap"), "{}", r.coarse[0].reason);
    assert!(c.distance_evals <= samples as u64 * PAIRS * 3, "no search between samples: {c:?}");
    assert!(c.search_budget_spent_at.is_none(), "{c:?}");
    // Raised past the leap, the same file is searched (and bounded by the search budget).
    let searched = AuditSettings { max_leap: 2e6, max_search_evaluations: 50_000, ..AuditSettings::default() };
    let r = audit_model(&model, &traj, &searched).unwrap();
    assert!(r.coarse.is_empty() && r.continuous.search_budget_spent_at.is_some(), "{:?}", r.continuous);
}

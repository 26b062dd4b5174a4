//! The collision audit must agree with an independent computation: here a hand-written
//! separating-axis / point-segment signed distance between the link rectangles, the base
//! square and the obstacle polygons, on a small synthetic trajectory that sweeps the arm
//! across the hexagon.

use crate::common;

use audit::{AuditSettings, audit_model};
use common::{body_polygons, row, signed_distance};
use space_robot::Model;
use space_robot::intervals::negative_intervals;
use space_robot::math::Vec2;
use space_robot::scenario::Scenario;
use space_robot::trajectory::{Row, Trajectory};

/// The pose of the sweep at time t (the motion the rows sample, linear in t).
fn pose(t: f64) -> (Vec2, f64) {
    (Vec2::new(-0.1, -0.6 + 0.5 * t), 0.05 * t)
}

/// The true zero crossing of body k's hand-written distance near `t`, inside its sample
/// interval, by bisection on the sweep's own motion.
fn crossing(model: &Model, hex: &[Vec2], k: usize, t: f64) -> f64 {
    let q = q();
    let d = |t: f64| {
        let (b, phi) = pose(t);
        signed_distance(&body_polygons(model, b, phi, &q)[k], hex)
    };
    let (mut lo, mut hi) = ((t / 0.01).floor() * 0.01, (t / 0.01).floor() * 0.01 + 0.01);
    let neg_lo = d(lo) < 0.0;
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if (d(m) < 0.0) == neg_lo { lo = m } else { hi = m }
    }
    0.5 * (lo + hi)
}

fn q() -> Vec<f64> {
    [40.0f64, 20.0, -10.0, -30.0, -30.0, -30.0].iter().map(|d| d.to_radians()).collect()
}

#[test]
fn audit_matches_an_independent_polygon_distance() {
    let s = Scenario::paper();
    let model = Model::new(&s);
    // The base slides from y = −0.6 to +0.4 in 2 s with the arm bent so that links sweep
    // across the hexagon; 201 samples.
    let q = q();
    let rows: Vec<Row> = (0..=200)
        .map(|k| {
            let t = k as f64 * 0.01;
            let (b, phi) = pose(t);
            row(&model, t, b, phi, &q)
        })
        .collect();
    let tr = Trajectory { rows, ..Default::default() };
    let report = audit_model(&model, &tr, &AuditSettings::default()).unwrap();
    let hex: Vec<Vec2> = model.obstacles[0].world_vertices().collect();
    let times: Vec<f64> = tr.rows.iter().map(|r| r.t).collect();
    let mut any_negative = false;
    let n_bodies = model.robot.n + 1;
    let mut per_body: Vec<Vec<f64>> = vec![Vec::new(); n_bodies];
    for (i, r) in tr.rows.iter().enumerate() {
        let polys = body_polygons(&model, r.base, r.phi, &r.q);
        let mine: Vec<f64> = polys.iter().map(|p| signed_distance(p, &hex)).collect();
        for (series, &d) in per_body.iter_mut().zip(&mine) {
            series.push(d);
        }
        let least = mine.iter().copied().fold(f64::INFINITY, f64::min);
        any_negative |= least < 0.0;
        let theirs = report.obstacles[0].clearance_series[i];
        assert!((least - theirs).abs() < 1e-9, "t = {}: mine {least}, audit {theirs}", r.t);
    }
    assert!(any_negative, "the synthetic sweep must touch the hexagon");
    for (k, series) in per_body.iter().enumerate() {
        let mine = negative_intervals(&times, series, 0.1);
        let theirs = &report.obstacles[0].bodies[k].contacts;
        assert_eq!(mine.len(), theirs.len(), "body {k}: {mine:?} vs {theirs:?}");
        for (a, b) in mine.iter().zip(theirs) {
            // The audit's ends are the true crossings of the interpolated motion, found by
            // its search to Δt / 2^16 and never late; the samples' linear crossings are
            // only within the sample interval of them.
            for (linear, audited) in [(a.start, b.start), (a.end, b.end)] {
                if linear == 0.0 || linear == 2.0 {
                    assert_eq!(linear, audited);
                    continue;
                }
                let truth = crossing(&model, &hex, k, linear);
                let late = if linear == a.start { audited - truth } else { truth - audited };
                assert!(late <= 1e-12 && late >= -0.01 / 65536.0 - 1e-12, "body {k}: audit {audited}, true crossing {truth}");
                assert!((linear - truth).abs() < 0.01, "body {k}: linear {linear}, true {truth}");
            }
        }
        let least = series.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(report.obstacles[0].bodies[k].min_clearance <= least + 1e-9);
    }
    assert!(!report.obstacles[0].contacts.is_empty());
    assert!(report.any_contact);
    // A barrier miss is a stretch of exact contact.
    let b = &report.obstacles[0].barrier;
    for m in &b.misses {
        assert!(b.exact.iter().any(|e| e.start <= m.start + 1e-9 && m.end <= e.end + 1e-9));
    }
}

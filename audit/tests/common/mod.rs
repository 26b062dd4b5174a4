//! Shared helpers of the audit tests: rows built from the rigid kinematics, and an
//! independent signed distance between convex polygons (separating axes and point–segment
//! distances), written without parry.
#![allow(dead_code)]

use space_robot::Model;
use space_robot::math::{Vec2, rotate};
use space_robot::robot::Kinematics;
use space_robot::trajectory::Row;

/// A row with the obstacle columns computed from the rigid kinematics.
pub fn row(model: &Model, t: f64, base: Vec2, phi: f64, q: &[f64]) -> Row {
    let mut kin = Kinematics::new(model.robot.n);
    kin.update(&model.robot, base, phi, q);
    Row {
        t,
        base,
        phi,
        q: q.to_vec(),
        tip: kin.tip(),
        reference: kin.tip(),
        obstacles: model.obstacle_columns(&kin, t),
        active: [1, 4],
        momentum: Some(Vec2::zeros()),
        angular_momentum: Some(0.0),
        extra: Vec::new(),
    }
}

/// Corners of a w × h rectangle centred at c, turned by a, counter-clockwise.
fn rect(c: Vec2, a: f64, w: f64, h: f64) -> Vec<Vec2> {
    [(-w, -h), (w, -h), (w, h), (-w, h)].iter().map(|&(x, y)| c + rotate(Vec2::new(x / 2.0, y / 2.0), a)).collect()
}

fn point_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let d = b - a;
    let s = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    (p - (a + s * d)).norm()
}

/// Overlap of the projections on the normals of `a`'s edges (negative: a separating axis).
fn min_overlap(a: &[Vec2], b: &[Vec2]) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..a.len() {
        let e = a[(i + 1) % a.len()] - a[i];
        let n = Vec2::new(e.y, -e.x).normalize();
        let (amin, amax) = a.iter().map(|v| v.dot(&n)).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
        let (bmin, bmax) = b.iter().map(|v| v.dot(&n)).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
        // Penetration along n: how far one must move to separate (containment included).
        best = best.min((amax - bmin).min(bmax - amin));
    }
    best
}

/// Signed distance of two convex polygons: the gap when apart (least vertex–edge distance),
/// minus the minimum translation distance (SAT) when they overlap.
pub fn signed_distance(a: &[Vec2], b: &[Vec2]) -> f64 {
    let overlap = min_overlap(a, b).min(min_overlap(b, a));
    if overlap > 0.0 {
        return -overlap;
    }
    let mut d = f64::INFINITY;
    for (p, q) in [(a, b), (b, a)] {
        for &v in p {
            for i in 0..q.len() {
                d = d.min(point_segment(v, q[i], q[(i + 1) % q.len()]));
            }
        }
    }
    d
}

/// Every body's polygon at a configuration: base square, then the links.
pub fn body_polygons(model: &Model, base: Vec2, phi: f64, q: &[f64]) -> Vec<Vec<Vec2>> {
    let r = &model.robot;
    let mut kin = Kinematics::new(r.n);
    kin.update(r, base, phi, q);
    let mut v = vec![rect(base, phi, r.base_size[0], r.base_size[1])];
    for k in 0..r.n {
        v.push(rect(kin.link_cm[k], kin.psi[k], r.length[k], r.link_width));
    }
    v
}

//! Shared helpers of the audit tests: rows built from the rigid kinematics, and an
//! independent signed distance between convex polygons (separating axes and point–segment
//! distances), written without parry.
#![allow(dead_code)]

use audit::PairKind;
use space_robot::Model;
use space_robot::math::{Vec2, rotate};
use space_robot::robot::Kinematics;
use space_robot::trajectory::{Row, Trajectory};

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

/// A random walk of the paper robot from its initial pose: `steps` samples 10 ms apart,
/// each joint and the base moving by up to `step` (rad, m) a sample.
pub fn walk(model: &Model, steps: usize, step: f64, seed: u64) -> Trajectory {
    let mut rng = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut next = || {
        rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((rng >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let (mut q, mut base, mut phi) = (model.robot.initial_q.clone(), model.robot.initial_base, model.robot.initial_phi);
    let mut rows = Vec::with_capacity(steps);
    for i in 0..steps {
        rows.push(row(model, i as f64 * 0.01, base, phi, &q));
        q.iter_mut().for_each(|v| *v += step * next());
        base += 0.2 * step * Vec2::new(next(), next());
        phi += 0.1 * step * next();
    }
    Trajectory { rows, ..Default::default() }
}

/// Pair `p`'s exact clearance at every sample of `tr`.
pub fn exact_series(model: &Model, tr: &Trajectory, p: PairKind) -> Vec<f64> {
    let mut kin = Kinematics::new(model.robot.n);
    tr.rows
        .iter()
        .map(|r| {
            kin.update(&model.robot, r.base, r.phi, &r.q);
            match p {
                PairKind::Obstacle { body, obstacle } => model.shapes.body_clearance(&kin, body, obstacle, r.t),
                PairKind::SelfPair { a, b } => model.shapes.body_body_clearance(&kin, a, b),
            }
        })
        .collect()
}

/// The poses of `tr` as a CSV of the six-link robot: `t, base_x, base_y, base_angle, q1 … q6`.
pub fn poses_csv(tr: &Trajectory) -> String {
    let mut text = String::from("t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6\n");
    for r in &tr.rows {
        let q: Vec<String> = r.q.iter().map(|v| v.to_string()).collect();
        text += &format!("{},{},{},{},{}\n", r.t, r.base.x, r.base.y, r.phi, q.join(","));
    }
    text
}

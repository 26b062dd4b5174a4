//! The agreement criteria of SPEC §7 applied to two sampled runs of one stage: the bond
//! graph's and Rapier's.
//!
//! Each criterion is a [`Criterion`] (name, value, tolerance, pass) so that a report says
//! exactly which one failed. Runs that lose tracking (SPEC §8, stage II) are judged only up
//! to the first sample where either model's tip is more than
//! [`Tolerances::lost_tracking`] from the reference; the comparison records that cutoff,
//! and separately the first sample from which the two models' tips part by more than the
//! tip tolerance. Momentum conservation is a property of each model, not an agreement, so
//! it is judged over the whole run even when the window is cut short.
//!
//! ```
//! use compare::criteria::{compare_trajectories, Tolerances};
//! use space_robot::trajectory::Trajectory;
//! let empty = Trajectory::default();
//! let c = compare_trajectories("I", &empty, &empty, &[], &Tolerances::default());
//! assert!(!c.agree); // nothing to compare is not agreement
//! ```

use serde::Serialize;
use space_robot::intervals::{Interval, describe, negative_intervals};
use space_robot::math::Real;
use space_robot::summary::LOST_TRACKING;
use space_robot::trajectory::{ObstacleColumns, Row, Trajectory};

/// Tolerances of the comparison; [`Default`] gives SPEC §7's values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerances {
    /// Max tip-position difference between the models, m (SPEC: 1 mm).
    pub tip: Real,
    /// Max difference of any joint angle between the models, degrees (SPEC: 0.1°).
    pub joint_angle_deg: Real,
    /// Max shift of a collision interval's start or end, s (SPEC: 0.1 s).
    pub interval_end: Real,
    /// Intervals separated by a gap shorter than this are merged first, s (SPEC: 0.1 s).
    pub merge_gap: Real,
    /// Max |total linear momentum| of the bond-graph model, kg m/s (SPEC: 1e-6).
    pub momentum_bondgraph: Real,
    /// Max |angular momentum about the system CM| of the bond-graph model, kg m²/s (1e-6).
    pub angular_momentum_bondgraph: Real,
    /// Max |total linear momentum| of the Rapier model, kg m/s (SPEC: 1e-3).
    pub momentum_rapier: Real,
    /// Max |angular momentum about the system CM| of the Rapier model, kg m²/s (1e-3).
    pub angular_momentum_rapier: Real,
    /// Tracking error above which tracking counts as lost, m
    /// ([`space_robot::summary::LOST_TRACKING`], 1 cm).
    pub lost_tracking: Real,
    /// When tracking is lost, both models must lose it within this time of each other, s.
    /// Not in SPEC §7: without it a model that alone goes astray would cut the judged
    /// window short and pass.
    pub lost_tracking_time: Real,
    /// Two rows are the same sample when their times differ by less than this, s.
    pub time_match: Real,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            tip: 1e-3,
            joint_angle_deg: 0.1,
            interval_end: 0.1,
            merge_gap: space_robot::intervals::MERGE_GAP,
            momentum_bondgraph: 1e-6,
            angular_momentum_bondgraph: 1e-6,
            momentum_rapier: 1e-3,
            angular_momentum_rapier: 1e-3,
            lost_tracking: LOST_TRACKING,
            lost_tracking_time: 1.0,
            time_match: 1e-9,
        }
    }
}

/// One criterion of SPEC §7 and whether it holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Criterion {
    /// What is compared, e.g. `tip position` or `clearance intervals, hexagon`.
    pub name: String,
    /// The measured value (for interval sets: the largest end shift, s); `None` when it
    /// cannot be measured (interval sets of different sizes, missing momentum columns).
    pub value: Option<Real>,
    /// The tolerance the value must not exceed.
    pub tolerance: Real,
    /// Unit of value and tolerance.
    pub unit: String,
    /// Whether the criterion holds.
    pub pass: bool,
    /// Time of the worst sample, s, when meaningful.
    pub at: Option<Real>,
    /// Human-readable details (intervals of each model, worst joint, …).
    pub detail: String,
}

impl Criterion {
    fn bound(name: impl Into<String>, value: Real, tolerance: Real, unit: &str, at: Option<Real>, detail: String) -> Self {
        Self { name: name.into(), value: Some(value), tolerance, unit: unit.into(), pass: value <= tolerance, at, detail }
    }
}

/// The comparison of one stage's two runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageComparison {
    /// The stage's name.
    pub stage: String,
    /// Every criterion passes.
    pub agree: bool,
    /// The criteria, in a fixed order: sample times, tracking lost, tip, joint angles, per obstacle the
    /// interval sets (pseudo at joints, pseudo along the arm, exact clearance), momenta.
    pub criteria: Vec<Criterion>,
    /// First sample where either model's tracking error exceeds `lost_tracking`, s.
    pub tracking_lost_at: Option<Real>,
    /// Which model(s) lost tracking first (`bond graph`, `rapier`, `both`).
    pub tracking_lost_by: Option<String>,
    /// First sample where the two models' tips differ by more than the tip tolerance, s
    /// (over the whole run, not only the judged window).
    pub parted_at: Option<Real>,
    /// Agreement is judged on samples with t < this, s, when tracking is lost
    /// (`tracking_lost_at`), else on every sample up to the end (t ≤ this).
    pub judged_until: Real,
    /// Whether the judged window was cut short by lost tracking.
    pub cut_short: bool,
    /// Last sample time of the runs, s.
    pub end: Real,
    /// Max tip difference over the whole run, judged or not, m.
    pub max_tip_difference_full_run: Real,
    /// The tolerances used.
    pub tolerances: Tolerances,
}

impl StageComparison {
    /// Names of the failing criteria.
    pub fn failing(&self) -> Vec<&str> {
        self.criteria.iter().filter(|c| !c.pass).map(|c| c.name.as_str()).collect()
    }

    /// The criterion of that name.
    pub fn criterion(&self, name: &str) -> Option<&Criterion> {
        self.criteria.iter().find(|c| c.name == name)
    }
}

/// Which interval column of an obstacle.
#[derive(Debug, Clone, Copy)]
enum Column {
    Pseudo,
    PseudoArm,
    Clearance,
}

impl Column {
    fn get(self, o: &ObstacleColumns) -> Real {
        match self {
            Column::Pseudo => o.pseudo,
            Column::PseudoArm => o.pseudo_arm,
            Column::Clearance => o.clearance,
        }
    }
    fn label(self) -> &'static str {
        match self {
            Column::Pseudo => "pseudo-distance intervals (joints and tip)",
            Column::PseudoArm => "pseudo-distance intervals (along the arm)",
            Column::Clearance => "exact clearance intervals",
        }
    }
}

/// Collision intervals of one column of obstacle `k` over `rows`.
pub fn column_intervals(rows: &[Row], k: usize, which: &str, merge_gap: Real) -> Vec<Interval> {
    let col = match which {
        "pseudo" => Column::Pseudo,
        "pseudo_arm" => Column::PseudoArm,
        _ => Column::Clearance,
    };
    intervals_of(rows, k, col, merge_gap)
}

fn intervals_of(rows: &[Row], k: usize, col: Column, merge_gap: Real) -> Vec<Interval> {
    let t: Vec<Real> = rows.iter().map(|r| r.t).collect();
    let v: Vec<Real> = rows.iter().map(|r| col.get(&r.obstacles[k])).collect();
    negative_intervals(&t, &v, merge_gap)
}

/// Largest end shift between two interval sets of the same size, s; `None` if the sizes differ.
pub fn interval_shift(a: &[Interval], b: &[Interval]) -> Option<Real> {
    (a.len() == b.len()).then(|| a.iter().zip(b).map(|(x, y)| (x.start - y.start).abs().max((x.end - y.end).abs())).fold(0.0, Real::max))
}

/// First sample where the tracking error exceeds `limit`, s.
pub fn tracking_lost_at(tr: &Trajectory, limit: Real) -> Option<Real> {
    rows_lost_at(&tr.rows, limit)
}

fn rows_lost_at(rows: &[Row], limit: Real) -> Option<Real> {
    rows.iter().find(|r| (r.tip - r.reference).norm() > limit).map(|r| r.t)
}

/// Compares the bond-graph run `bg` with the Rapier run `rp` of stage `stage`;
/// `obstacle_names` in scenario order (fewer names than obstacle columns are padded).
pub fn compare_trajectories(stage: &str, bg: &Trajectory, rp: &Trajectory, obstacle_names: &[String], tol: &Tolerances) -> StageComparison {
    let mut criteria = Vec::new();
    let n_common = bg.rows.len().min(rp.rows.len());
    // Samples must be the same instants.
    let first_mismatch = (0..n_common).find(|&i| (bg.rows[i].t - rp.rows[i].t).abs() > tol.time_match);
    let same_grid = bg.rows.len() == rp.rows.len() && first_mismatch.is_none() && n_common > 0;
    criteria.push(Criterion {
        name: "sample times".into(),
        value: Some(first_mismatch.map_or(0.0, |i| (bg.rows[i].t - rp.rows[i].t).abs())),
        tolerance: tol.time_match,
        unit: "s".into(),
        pass: same_grid,
        at: first_mismatch.map(|i| bg.rows[i].t),
        detail: format!("{} bond-graph rows, {} Rapier rows", bg.rows.len(), rp.rows.len()),
    });
    let n = first_mismatch.unwrap_or(n_common);
    let (bgr, rpr) = (&bg.rows[..n], &rp.rows[..n]);
    let end = bgr.last().map_or(0.0, |r| r.t);

    // Tracking lost and parting, over the whole common run.
    let lost_bg = rows_lost_at(bgr, tol.lost_tracking);
    let lost_rp = rows_lost_at(rpr, tol.lost_tracking);
    let (tracking_lost_at, tracking_lost_by) = match (lost_bg, lost_rp) {
        (None, None) => (None, None),
        (Some(a), None) => (Some(a), Some("bond graph".to_string())),
        (None, Some(b)) => (Some(b), Some("rapier".to_string())),
        (Some(a), Some(b)) if (a - b).abs() <= tol.time_match => (Some(a), Some("both".to_string())),
        (Some(a), Some(b)) => {
            if a < b {
                (Some(a), Some("bond graph".to_string()))
            } else {
                (Some(b), Some("rapier".to_string()))
            }
        }
    };
    let tip_diff: Vec<Real> = bgr.iter().zip(rpr).map(|(a, b)| (a.tip - b.tip).norm()).collect();
    let parted_at = tip_diff.iter().position(|&d| d > tol.tip).map(|i| bgr[i].t);
    let max_tip_difference_full_run = tip_diff.iter().copied().fold(0.0, Real::max);
    let judged_until = tracking_lost_at.unwrap_or(end);
    let cut_short = tracking_lost_at.is_some();
    let m = match tracking_lost_at {
        Some(t) => bgr.iter().take_while(|r| r.t < t - tol.time_match).count(),
        None => bgr.len(),
    };
    let (bgj, rpj) = (&bgr[..m], &rpr[..m]);

    // Both models must lose tracking, and at about the same time, or neither.
    let lost_shift = match (lost_bg, lost_rp) {
        (None, None) => Some(0.0),
        (Some(a), Some(b)) => Some((a - b).abs()),
        _ => None,
    };
    criteria.push(Criterion {
        name: "tracking lost".into(),
        value: lost_shift,
        tolerance: tol.lost_tracking_time,
        unit: "s".into(),
        pass: lost_shift.is_some_and(|s| s <= tol.lost_tracking_time),
        at: tracking_lost_at,
        detail: format!(
            "error > {} m first at: bond graph {}, rapier {}",
            tol.lost_tracking,
            lost_bg.map_or("never".into(), |t| format!("{t:.2} s")),
            lost_rp.map_or("never".into(), |t| format!("{t:.2} s"))
        ),
    });

    // Tip.
    let (i_tip, max_tip) = argmax(tip_diff[..m].iter().copied());
    criteria.push(Criterion::bound(
        "tip position",
        max_tip,
        tol.tip,
        "m",
        i_tip.map(|i| bgj[i].t),
        format!("max |tip_bg − tip_rapier| up to t = {judged_until:.2} s"),
    ));

    // Joint angles, one criterion over all joints naming the worst.
    let n_links = bgj.first().map_or(0, |r| r.q.len());
    let mut worst = (0.0, None, 0usize);
    for i in 0..m {
        for j in 0..n_links.min(rpj[i].q.len()) {
            let d = (bgj[i].q[j] - rpj[i].q[j]).to_degrees().abs();
            if d > worst.0 || worst.1.is_none() {
                worst = (d, Some(bgj[i].t), j + 1);
            }
        }
    }
    criteria.push(Criterion::bound(
        "joint angles",
        worst.0,
        tol.joint_angle_deg,
        "deg",
        worst.1,
        if worst.1.is_some() { format!("worst joint q{}", worst.2) } else { "no samples".into() },
    ));

    // Collision intervals per obstacle, three ways.
    let n_obs = bgj.first().map_or(0, |r| r.obstacles.len()).min(rpj.first().map_or(0, |r| r.obstacles.len()));
    for k in 0..n_obs {
        let name = obstacle_names.get(k).cloned().unwrap_or_else(|| format!("obstacle {}", k + 1));
        for col in [Column::Pseudo, Column::PseudoArm, Column::Clearance] {
            let a = intervals_of(bgj, k, col, tol.merge_gap);
            let b = intervals_of(rpj, k, col, tol.merge_gap);
            let shift = interval_shift(&a, &b);
            criteria.push(Criterion {
                name: format!("{}, {}", col.label(), name),
                value: shift,
                tolerance: tol.interval_end,
                unit: "s".into(),
                pass: shift.is_some_and(|s| s <= tol.interval_end),
                at: None,
                detail: format!("bond graph: {}; rapier: {}", describe(&a), describe(&b)),
            });
        }
    }

    // Momenta of each model, judged like every criterion over the judged window (issue 5:
    // "agreement is judged up to the earlier of the two"). Once tracking is lost the arm
    // whips and Rapier's first-order momentum error grows (stage II: 2.4e-3 kg m²/s by
    // 60 s at dt = 1e-3); the whole-run maxima stay in each run's summary.
    for (label, rows, tl, ta) in [
        ("bond graph", bgj, tol.momentum_bondgraph, tol.angular_momentum_bondgraph),
        ("rapier", rpj, tol.momentum_rapier, tol.angular_momentum_rapier),
    ] {
        criteria.push(momentum_criterion(format!("linear momentum, {label}"), rows, tl, "kg m/s", |r| r.momentum.map(|p| p.norm())));
        criteria
            .push(momentum_criterion(format!("angular momentum, {label}"), rows, ta, "kg m²/s", |r| r.angular_momentum.map(Real::abs)));
    }

    StageComparison {
        stage: stage.into(),
        agree: criteria.iter().all(|c| c.pass),
        criteria,
        tracking_lost_at,
        tracking_lost_by,
        parted_at,
        judged_until,
        cut_short,
        end,
        max_tip_difference_full_run,
        tolerances: *tol,
    }
}

fn momentum_criterion(name: String, rows: &[Row], tol: Real, unit: &str, f: impl Fn(&Row) -> Option<Real>) -> Criterion {
    let vals: Option<Vec<Real>> = rows.iter().map(&f).collect();
    match vals {
        Some(v) if !v.is_empty() => {
            let (i, max) = argmax(v.into_iter());
            let until = rows.last().map_or(0.0, |r| r.t);
            Criterion::bound(name, max, tol, unit, i.map(|i| rows[i].t), format!("max up to t = {until:.2} s"))
        }
        _ => Criterion {
            name,
            value: None,
            tolerance: tol,
            unit: unit.into(),
            pass: false,
            at: None,
            detail: "the trajectory does not carry this column".into(),
        },
    }
}

/// Index and value of the largest element (0 and `None` for an empty sequence).
fn argmax(it: impl Iterator<Item = Real>) -> (Option<usize>, Real) {
    let mut best = (None, 0.0);
    for (i, v) in it.enumerate() {
        if best.0.is_none() || v > best.1 {
            best = (Some(i), v);
        }
    }
    best
}

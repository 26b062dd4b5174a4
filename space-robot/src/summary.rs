//! One run's numbers: tracking error, momentum drift, collision intervals.

use serde::Serialize;

use crate::intervals::{Interval, MERGE_GAP, negative_intervals};
use crate::math::Real;
use crate::model::Model;
use crate::obstacles::pseudo_distance::at_joint;
use crate::robot::Kinematics;
use crate::trajectory::Trajectory;

/// Tracking error (m) above which tracking counts as lost: ten times model.md §7's 1 mm.
pub const LOST_TRACKING: Real = 0.01;

/// Collision intervals of one obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ObstacleSummary {
    /// Obstacle name.
    pub name: String,
    /// Where `pseudo_k` < 0 (joint points and tip).
    pub pseudo: Vec<Interval>,
    /// Where `pseudo_arm_k` < 0 (along the arm).
    pub pseudo_arm: Vec<Interval>,
    /// Where `clearance_k` < 0 (exact shapes, at the samples; in a comparison, the exact
    /// audit's contacts, between samples too).
    pub clearance: Vec<Interval>,
    /// Least pseudo-distance, m², and least clearance, m.
    pub min_pseudo: Real,
    /// Least exact clearance over the run, m (in a comparison, the audit's, between samples
    /// too).
    pub min_clearance: Real,
}

/// Summary of a sampled run.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct RunSummary {
    /// RMS tip tracking error, m.
    pub tracking_rms: Real,
    /// Max tip tracking error, m.
    pub tracking_max: Real,
    /// First sample where the tracking error exceeds [`LOST_TRACKING`], s.
    pub tracking_lost_at: Option<Real>,
    /// Max |total linear momentum|, kg m/s (None when the CSV does not carry it).
    pub max_linear_momentum: Option<Real>,
    /// Max |angular momentum about the system CM|, kg m²/s.
    pub max_angular_momentum: Option<Real>,
    /// Per obstacle, in scenario order.
    pub obstacles: Vec<ObstacleSummary>,
}

impl RunSummary {
    /// Summarises a trajectory; `names` are the obstacles' names.
    pub fn of(tr: &Trajectory, names: &[String]) -> Self {
        let err: Vec<Real> = tr.rows.iter().map(|r| (r.tip - r.reference).norm()).collect();
        let times: Vec<Real> = tr.rows.iter().map(|r| r.t).collect();
        let n = err.len().max(1) as Real;
        RunSummary {
            tracking_rms: (err.iter().map(|e| e * e).sum::<Real>() / n).sqrt(),
            tracking_max: err.iter().copied().fold(0.0, Real::max),
            tracking_lost_at: err.iter().position(|&e| e > LOST_TRACKING).map(|k| times[k]),
            max_linear_momentum: max_of(tr.rows.iter().map(|r| r.momentum.map(|p| p.norm()))),
            max_angular_momentum: max_of(tr.rows.iter().map(|r| r.angular_momentum.map(Real::abs))),
            obstacles: names
                .iter()
                .enumerate()
                .map(|(k, name)| {
                    let col = |f: fn(&crate::trajectory::ObstacleColumns) -> Real| -> Vec<Real> {
                        tr.rows.iter().map(|r| f(&r.obstacles[k])).collect()
                    };
                    let (p, pa, c) = (col(|o| o.pseudo), col(|o| o.pseudo_arm), col(|o| o.clearance));
                    ObstacleSummary {
                        name: name.clone(),
                        pseudo: negative_intervals(&times, &p, MERGE_GAP),
                        pseudo_arm: negative_intervals(&times, &pa, MERGE_GAP),
                        clearance: negative_intervals(&times, &c, MERGE_GAP),
                        min_pseudo: p.iter().copied().fold(Real::INFINITY, Real::min),
                        min_clearance: c.iter().copied().fold(Real::INFINITY, Real::min),
                    }
                })
                .collect(),
        }
    }
}

/// The largest value, or None if any is missing.
fn max_of(mut it: impl Iterator<Item = Option<Real>>) -> Option<Real> {
    it.try_fold(0.0, |a: Real, v| v.map(|v| a.max(v)))
}

impl RunSummary {
    /// Summarises a trajectory of `model`'s scenario, its obstacles named.
    pub fn for_model(model: &Model, tr: &Trajectory) -> Self {
        let names: Vec<String> = model.obstacles.iter().map(|o| o.name.clone()).collect();
        Self::of(tr, &names)
    }
}

/// Where joint point `joint` (1-based; n + 1 is the tip) is inside obstacle `obstacle`'s
/// barrier (pseudo-distance < 0), from the rigid kinematics of the pose columns: the
/// quantity the paper monitors (joint 3 against obstacle 1).
pub fn joint_barrier_intervals(model: &Model, tr: &Trajectory, joint: usize, obstacle: usize) -> Vec<Interval> {
    let mut kin = Kinematics::new(model.robot.n);
    let (t, d): (Vec<Real>, Vec<Real>) = tr
        .rows
        .iter()
        .map(|r| {
            kin.update(&model.robot, r.base, r.phi, &r.q);
            (r.t, at_joint(&kin, joint, &model.obstacles[obstacle], r.t))
        })
        .unzip();
    negative_intervals(&t, &d, MERGE_GAP)
}

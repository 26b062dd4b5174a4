//! The agreement criteria (model.md §7) applied to the sampled runs of one stage: every
//! pair of models is compared ([`compare_pair`]), and every model's momentum is judged on its
//! own ([`conservation`]).
//!
//! Each criterion is a [`Criterion`] (name, value, tolerance, pass) so that a report says
//! exactly which one failed; each is one small function over a shared judging context
//! ([`Judge`]). Runs that lose tracking (stage II) are judged only up to the first sample
//! where either model's tip is more than [`Tolerances::lost_tracking`] from the reference;
//! the comparison records that cutoff, and separately the first sample from which the two
//! tips part by more than the tip tolerance.
//!
//! ```
//! use judge::{compare_pair, Judged, Tolerances};
//! use engine::simulator::AgreementTolerances;
//! use space_robot::trajectory::Trajectory;
//! let empty = Trajectory::default();
//! let a = Judged { id: "a", trajectory: &empty, tolerances: AgreementTolerances::default() };
//! let c = compare_pair("I", &a, &a, &[], &Tolerances::default());
//! assert!(!c.agree); // nothing to compare is not agreement
//! ```

use engine::simulator::AgreementTolerances;
use serde::Serialize;
use space_robot::intervals::{Interval, NegativeIntervals, describe};
use space_robot::math::Real;
use space_robot::summary::LOST_TRACKING;
use space_robot::trajectory::{ObstacleColumns, Row, Trajectory};

/// Settings of the criteria shared by every pair; [`Default`] gives model.md §7's values.
/// Tip and joint tolerances come from the models ([`AgreementTolerances`], the looser of a
/// pair) unless overridden here.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Tolerances {
    /// Replaces every pair's tip tolerance, m (`--tip-tol`); default none.
    pub tip: Option<Real>,
    /// Replaces every pair's joint-angle tolerance, degrees (`--joint-tol`); default none.
    pub joint_angle_deg: Option<Real>,
    /// Max shift of a collision interval's start or end, s; default 0.1.
    pub interval_end: Real,
    /// Intervals separated by a gap shorter than this are merged first, s; default 0.1.
    pub merge_gap: Real,
    /// Tracking error above which tracking counts as lost, m
    /// ([`space_robot::summary::LOST_TRACKING`], 1 cm).
    pub lost_tracking: Real,
    /// When tracking is lost, both models must lose it within this time of each other, s;
    /// default 1. Without it a model that alone goes astray would cut the judged window
    /// short and pass.
    pub lost_tracking_time: Real,
    /// Two rows are the same sample when their times differ by less than this, s; 1e-9.
    pub time_match: Real,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            tip: None,
            joint_angle_deg: None,
            interval_end: 0.1,
            merge_gap: space_robot::intervals::MERGE_GAP,
            lost_tracking: LOST_TRACKING,
            lost_tracking_time: 1.0,
            time_match: 1e-9,
        }
    }
}

impl Tolerances {
    /// The defaults with the caller's tip (m), joint-angle (deg) and interval-end (s)
    /// tolerances where given, each a finite number > 0; `keys` name the three in errors
    /// (`--tip-tol` …, or Python's `tip_tol` …).
    pub fn given(
        tip: Option<Real>,
        joint_deg: Option<Real>,
        interval: Option<Real>,
        keys: [&str; 3],
    ) -> Result<Self, space_robot::ScenarioError> {
        for (key, value) in keys.iter().zip([tip, joint_deg, interval]) {
            if let Some(v) = value
                && !(v > 0.0 && v.is_finite())
            {
                let reason = "must be a finite number > 0".to_string();
                return Err(space_robot::ScenarioError::Invalid { key: key.to_string(), value: v.to_string(), reason });
            }
        }
        let d = Self::default();
        Ok(Self { tip, joint_angle_deg: joint_deg, interval_end: interval.unwrap_or(d.interval_end), ..d })
    }
}

/// One model's run as the criteria see it.
#[derive(Debug, Clone, Copy)]
pub struct Judged<'a> {
    /// The model's identity, e.g. `rigid`.
    pub id: &'a str,
    /// Its sampled run.
    pub trajectory: &'a Trajectory,
    /// Its expected agreement and conservation.
    pub tolerances: AgreementTolerances,
}

/// One criterion and whether it holds.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
    /// The criterion could not be judged (an outside run without rate columns has no
    /// momenta): never a pass, and not a failure of the verdict; `detail` says why.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub not_judged: bool,
}

impl Criterion {
    pub(crate) fn bound(name: impl Into<String>, value: Real, tolerance: Real, unit: &str, at: Option<Real>, detail: String) -> Self {
        Self {
            name: name.into(),
            value: Some(value),
            tolerance,
            unit: unit.into(),
            pass: value <= tolerance,
            at,
            detail,
            not_judged: false,
        }
    }

    /// This criterion marked not judged, for `why`: no value, no pass.
    pub fn not_judged(self, why: &str) -> Self {
        Self { value: None, pass: false, at: None, detail: format!("not judged: {why}"), not_judged: true, ..self }
    }
}

/// The comparison of two models' runs of one stage.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct StageComparison {
    /// The stage's name.
    pub stage: String,
    /// The two models, as `[a, b]`.
    pub models: [String; 2],
    /// Every criterion passes.
    pub agree: bool,
    /// The criteria, in a fixed order: sample times, tracking lost, tip, joint angles, per
    /// obstacle the interval sets (pseudo at joints, pseudo along the arm, exact clearance).
    pub criteria: Vec<Criterion>,
    /// First sample where either model's tracking error exceeds `lost_tracking`, s.
    pub tracking_lost_at: Option<Real>,
    /// Which model lost tracking first (its id, or `both`).
    pub tracking_lost_by: Option<String>,
    /// First sample where the two tips differ by more than the tip tolerance, s (over the
    /// whole run, not only the judged window).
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
    /// Tip tolerance used for this pair, m.
    pub tip_tolerance: Real,
    /// Joint-angle tolerance used for this pair, degrees.
    pub joint_tolerance_deg: Real,
    /// The shared settings used.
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

    /// `a vs b`.
    pub fn label(&self) -> String {
        format!("{} vs {}", self.models[0], self.models[1])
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
            Column::Clearance => "exact clearance intervals (at the samples)",
        }
    }
}

fn intervals_of(rows: &[Row], k: usize, col: Column, merge_gap: Real) -> Vec<Interval> {
    let mut b = NegativeIntervals::new(merge_gap);
    rows.iter().for_each(|r| b.push(r.t, col.get(&r.obstacles[k])));
    b.finish()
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

/// What every pair criterion reads: the two runs' rows on their common sample grid and the
/// judged window.
pub struct Judge<'a> {
    /// The two models' ids.
    pub ids: [&'a str; 2],
    /// Rows of each run on the common grid (up to the first time mismatch).
    pub rows: [&'a [Row]; 2],
    /// How many of those rows are judged (the window before lost tracking).
    pub judged: usize,
    /// Obstacle names in scenario order.
    pub obstacle_names: &'a [String],
    /// Tip tolerance, m, and joint tolerance, degrees, of this pair.
    pub tip: Real,
    /// Joint-angle tolerance of this pair, degrees.
    pub joint_deg: Real,
    /// Shared settings.
    pub tol: &'a Tolerances,
}

impl<'a> Judge<'a> {
    fn window(&self, k: usize) -> &'a [Row] {
        &self.rows[k][..self.judged]
    }
    fn until(&self) -> Real {
        self.rows[0].get(self.judged).or(self.rows[0].last()).map_or(0.0, |r| r.t)
    }
}

/// The criteria every pair is judged by, in report order.
const PAIR_CRITERIA: &[fn(&Judge) -> Vec<Criterion>] = &[judged_window, tracking_lost, tip_position, joint_angles, collision_intervals];

/// Fewest samples a verdict may rest on: a window cut to fewer (tracking lost at once)
/// cannot show agreement.
pub const MIN_JUDGED_SAMPLES: usize = space_robot::scenario::MIN_SAMPLE_INTERVALS + 1;

/// The judged window holds at least [`MIN_JUDGED_SAMPLES`] samples.
fn judged_window(j: &Judge) -> Vec<Criterion> {
    vec![Criterion {
        name: "judged window".into(),
        value: Some(MIN_JUDGED_SAMPLES.saturating_sub(j.judged) as Real),
        tolerance: 0.0,
        unit: "samples short".into(),
        pass: j.judged >= MIN_JUDGED_SAMPLES,
        at: Some(j.until()),
        detail: format!("{} of {} samples judged (at least {MIN_JUDGED_SAMPLES} needed)", j.judged, j.rows[0].len()),
        not_judged: false,
    }]
}

/// Compares two models' runs of stage `stage`; `obstacle_names` in scenario order (fewer
/// names than obstacle columns are padded).
pub fn compare_pair(stage: &str, a: &Judged, b: &Judged, obstacle_names: &[String], tol: &Tolerances) -> StageComparison {
    let (ra, rb) = (&a.trajectory.rows, &b.trajectory.rows);
    let n_common = ra.len().min(rb.len());
    let first_mismatch = (0..n_common).find(|&i| (ra[i].t - rb[i].t).abs() > tol.time_match);
    let same_grid = ra.len() == rb.len() && first_mismatch.is_none() && n_common > 0;
    let mut criteria = vec![Criterion {
        name: "sample times".into(),
        value: Some(first_mismatch.map_or(0.0, |i| (ra[i].t - rb[i].t).abs())),
        tolerance: tol.time_match,
        unit: "s".into(),
        pass: same_grid,
        at: first_mismatch.map(|i| ra[i].t),
        detail: format!("{} rows of {}, {} rows of {}", ra.len(), a.id, rb.len(), b.id),
        not_judged: false,
    }];
    let n = first_mismatch.unwrap_or(n_common);
    let rows = [&ra[..n], &rb[..n]];
    let end = rows[0].last().map_or(0.0, |r| r.t);
    let pair = a.tolerances.looser(&b.tolerances);
    let tip = tol.tip.unwrap_or(pair.tip);

    let lost = [rows_lost_at(rows[0], tol.lost_tracking), rows_lost_at(rows[1], tol.lost_tracking)];
    let (tracking_lost_at, tracking_lost_by) = match lost {
        [None, None] => (None, None),
        [Some(x), None] => (Some(x), Some(a.id.to_string())),
        [None, Some(y)] => (Some(y), Some(b.id.to_string())),
        [Some(x), Some(y)] if (x - y).abs() <= tol.time_match => (Some(x), Some("both".to_string())),
        [Some(x), Some(y)] => {
            if x < y {
                (Some(x), Some(a.id.to_string()))
            } else {
                (Some(y), Some(b.id.to_string()))
            }
        }
    };
    let tip_diff: Vec<Real> = rows[0].iter().zip(rows[1]).map(|(p, q)| (p.tip - q.tip).norm()).collect();
    let judged = match tracking_lost_at {
        Some(t) => rows[0].iter().take_while(|r| r.t < t - tol.time_match).count(),
        None => n,
    };
    let judge =
        Judge { ids: [a.id, b.id], rows, judged, obstacle_names, tip, joint_deg: tol.joint_angle_deg.unwrap_or(pair.joint_angle_deg), tol };
    criteria.extend(PAIR_CRITERIA.iter().flat_map(|f| f(&judge)));
    StageComparison {
        stage: stage.into(),
        models: [a.id.to_string(), b.id.to_string()],
        agree: criteria.iter().all(|c| c.pass),
        criteria,
        tracking_lost_at,
        tracking_lost_by,
        parted_at: tip_diff.iter().position(|&d| d > tip).map(|i| rows[0][i].t),
        judged_until: tracking_lost_at.unwrap_or(end),
        cut_short: tracking_lost_at.is_some(),
        end,
        max_tip_difference_full_run: tip_diff.iter().copied().fold(0.0, Real::max),
        tip_tolerance: tip,
        joint_tolerance_deg: judge.joint_deg,
        tolerances: *tol,
    }
}

/// Both models lose tracking within `lost_tracking_time` of each other, or neither does.
fn tracking_lost(j: &Judge) -> Vec<Criterion> {
    let lost = [rows_lost_at(j.rows[0], j.tol.lost_tracking), rows_lost_at(j.rows[1], j.tol.lost_tracking)];
    let shift = match lost {
        [None, None] => Some(0.0),
        [Some(x), Some(y)] => Some((x - y).abs()),
        _ => None,
    };
    let when = |t: Option<Real>| t.map_or("never".into(), |t| format!("{t:.2} s"));
    vec![Criterion {
        name: "tracking lost".into(),
        value: shift,
        tolerance: j.tol.lost_tracking_time,
        unit: "s".into(),
        pass: shift.is_some_and(|s| s <= j.tol.lost_tracking_time),
        at: lost.iter().flatten().copied().reduce(Real::min),
        detail: format!("error > {} m first at: {} {}, {} {}", j.tol.lost_tracking, j.ids[0], when(lost[0]), j.ids[1], when(lost[1])),
        not_judged: false,
    }]
}

/// The largest tip difference in the judged window.
fn tip_position(j: &Judge) -> Vec<Criterion> {
    let (a, b) = (j.window(0), j.window(1));
    let (i, max) = argmax(a.iter().zip(b).map(|(p, q)| (p.tip - q.tip).norm()));
    vec![Criterion::bound(
        "tip position",
        max,
        j.tip,
        "m",
        i.map(|i| a[i].t),
        format!("max |tip_{} − tip_{}| up to t = {:.2} s", j.ids[0], j.ids[1], j.until()),
    )]
}

/// The largest difference of any joint angle in the judged window, naming the joint.
fn joint_angles(j: &Judge) -> Vec<Criterion> {
    let (a, b) = (j.window(0), j.window(1));
    let mut worst = (0.0, None, 0usize);
    for (p, q) in a.iter().zip(b) {
        for (k, (x, y)) in p.q.iter().zip(&q.q).enumerate() {
            let d = (x - y).to_degrees().abs();
            if d > worst.0 || worst.1.is_none() {
                worst = (d, Some(p.t), k + 1);
            }
        }
    }
    let detail = if worst.1.is_some() { format!("worst joint q{}", worst.2) } else { "no samples".into() };
    vec![Criterion::bound("joint angles", worst.0, j.joint_deg, "deg", worst.1, detail)]
}

/// Per obstacle, the same sets of collision intervals three ways, ends within tolerance.
fn collision_intervals(j: &Judge) -> Vec<Criterion> {
    let (a, b) = (j.window(0), j.window(1));
    let n_obs = a.first().map_or(0, |r| r.obstacles.len()).min(b.first().map_or(0, |r| r.obstacles.len()));
    let mut out = Vec::new();
    for k in 0..n_obs {
        let name = j.obstacle_names.get(k).cloned().unwrap_or_else(|| format!("obstacle {}", k + 1));
        for col in [Column::Pseudo, Column::PseudoArm, Column::Clearance] {
            let ia = intervals_of(a, k, col, j.tol.merge_gap);
            let ib = intervals_of(b, k, col, j.tol.merge_gap);
            let shift = interval_shift(&ia, &ib);
            out.push(Criterion {
                name: format!("{}, {}", col.label(), name),
                value: shift,
                tolerance: j.tol.interval_end,
                unit: "s".into(),
                pass: shift.is_some_and(|s| s <= j.tol.interval_end),
                at: None,
                detail: format!("{}: {}; {}: {}", j.ids[0], describe(&ia), j.ids[1], describe(&ib)),
                not_judged: false,
            });
        }
    }
    out
}

/// One model's momentum conservation, judged up to its own loss of tracking (once the arm
/// whips, an explicit model's first-order momentum error grows: Rapier's |L| reaches
/// 2.4e-3 kg m²/s by 60 s of stage II at 1 ms); the whole-run maxima stay in its summary.
pub fn conservation(model: &Judged, tol: &Tolerances) -> Vec<Criterion> {
    let rows = &model.trajectory.rows;
    // Up to its own loss of tracking, but never fewer than the first MIN_JUDGED_SAMPLES.
    let window = match rows_lost_at(rows, tol.lost_tracking) {
        Some(t) => &rows[..rows.iter().take_while(|r| r.t < t - tol.time_match).count().max(MIN_JUDGED_SAMPLES).min(rows.len())],
        None => &rows[..],
    };
    let t = &model.tolerances;
    vec![
        momentum_criterion(format!("linear momentum, {}", model.id), window, t.momentum, "kg m/s", |r| r.momentum.map(|p| p.norm())),
        momentum_criterion(format!("angular momentum, {}", model.id), window, t.angular_momentum, "kg m²/s", |r| {
            r.angular_momentum.map(Real::abs)
        }),
    ]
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
            not_judged: false,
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

//! The exact collision audit of a sampled run (model.md §5): every robot body against every
//! obstacle, and every pair of non-adjacent robot bodies (self-collision), with the true
//! shapes (base square, link rectangles, obstacle polygons) and parry's signed distance.
//!
//! # What is checked at the samples
//!
//! At every row the pose of every body is rebuilt from `base_x, base_y, base_angle, q1…qn`
//! by the rigid kinematics ([`Kinematics::update`]); the CSV's own clearance columns are not
//! trusted. Per pair this gives the signed clearance series, its contact intervals
//! (clearance < 0, ends at the interpolated zero crossings, merged across gaps shorter
//! than the merge gap) and the least clearance and when.
//!
//! # What is checked between samples, and how it is conservative
//!
//! **Motion model.** Between two consecutive samples the robot is assumed to move with its
//! generalised coordinates (base position, base angle, joint angles) interpolated
//! *linearly in time*; every body's pose follows from the kinematics. This is the motion
//! the audit certifies; it is exact in the limit of small sample intervals and is what any
//! sampled trajectory can offer.
//! A moving obstacle is at its exact pose `Obstacle::pose_at(t)` at every evaluation time
//! (model.md §5.1); it is not interpolated.
//!
//! For each consecutive pair of samples where a pair's clearance is positive at both ends:
//!
//! 1. **Certificate.** Under that motion every point of body k moves at most
//!    D_k = |Δbase| + |Δφ| ρ_k + Σ_{j ≤ k} |Δq_j| ρ_{jk}, where ρ_k bounds the distance of
//!    a point of body k from the base CM and ρ_{jk} its distance from joint j (sums of link
//!    lengths plus the half width, or the base half-diagonal). Clearance is 1-Lipschitz in
//!    point displacement, so if c₀ + c₁ > D (D the sum over the two bodies of the pair) the
//!    pair stays strictly apart over the whole interval. A moving obstacle adds its
//!    point-speed bound × Δt to D (centre speed + |rotation rate| × radius, a bound at every
//!    time), so on any sub-interval both parts shrink in proportion to its length, as the
//!    subdivision below needs. Nearly every interval ends here.
//! 2. **Shape cast.** Otherwise parry's [`cast_shapes_nonlinear`] is run with each body
//!    moving rigidly from its first to its second pose (CM velocity Δc/Δt, angular
//!    velocity Δψ/Δt about the CM), a moving obstacle likewise (its centre's chord, its
//!    rotation rate). Its status is not trusted (it may say `Failed` with a
//!    correct time of impact); a reported time of impact inside the interval is checked by
//!    evaluating the true signed distance there, under the joint-interpolated motion. The
//!    cast is skipped when a shape turns by more than 0.5 rad over the interval (its work
//!    then grows without bound); the subdivision below does not need it.
//! 3. **Subdivision.** Whatever the cast said, the interval is bisected recursively with
//!    the certificate of step 1 on each half (the clearance is evaluated at every
//!    midpoint) until each piece is certified clear or a negative clearance is found, down
//!    to a resolution of Δt / 2^`max_depth`. A contact found is bracketed by bisection on
//!    the sign of the clearance (start and end) and its depth found by golden-section
//!    search, and it is recorded as a between-sample contact.
//!
//! **What it can miss.** Nothing, under the linear-interpolation motion model, except
//! (a) a contact shallower than the Lipschitz slack at the finest subdivision level, which
//! is then reported as *unresolved* (never silently passed), and (b) several separate
//! contacts of one pair inside one sample interval, which are reported as one. It cannot
//! see motion that the samples do not represent: if the real motion between samples departs
//! from the interpolated one (a joint oscillating faster than the sample rate) the audit
//! judges the interpolated motion, not the real one.
//!
//! # Input, streamed
//!
//! Any tool's trajectory: only the poses are needed ([`space_robot::trajectory`]);
//! our derived columns, when present, are checked against them ([`ColumnCheck`]). Times
//! must increase, and no step may exceed `max_step_ratio` (10) × the median of the first
//! [`MEDIAN_WINDOW`] steps: across a longer one the interpolated motion is a guess. Nor may
//! the base angle or a joint angle turn by more than [`MAX_TURN`] (π/2) between two samples.
//! [`StreamingAudit`] holds two samples at a time; [`audit_reader`] parses on one thread
//! and audits the obstacle and the self pairs on two more.
//!
//! # The barrier criterion against the exact answer
//!
//! The paper's criterion is the pseudo-distance along the arm (link centrelines) < 0. Per
//! obstacle the audit lists where it raises a *false alarm* (pseudo < 0 while the exact
//! clearance of every body is > 0) and where it *misses* a contact (some body's clearance
//! < 0 while the pseudo-distance is ≥ 0), at the samples.

use parry2d_f64::query::{NonlinearRigidMotion, cast_shapes_nonlinear};
use parry2d_f64::shape::Shape;
use serde::Serialize;
use space_robot::glam_adapter::{pose, to_glam};
use space_robot::intervals::{Interval, MERGE_GAP};
use space_robot::math::{Real, Vec2};
use space_robot::obstacles::pseudo_distance;
use space_robot::robot::Kinematics;
use space_robot::trajectory::Trajectory;
use space_robot::trajectory::{ReadOptions, Sample, SampleReader};
use space_robot::{Model, Scenario, TrajectoryError};

use crate::error::CompareError;

/// Settings of the audit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct AuditSettings {
    /// Intervals separated by less than this are merged, s (model.md §7: 0.1 s).
    pub merge_gap: Real,
    /// Depth of the recursive subdivision between two samples: the finest piece is
    /// Δt / 2^max_depth.
    pub max_depth: u32,
    /// Whether to check between samples at all.
    pub continuous: bool,
    /// Largest step between samples, as a multiple of the median of the first
    /// [`MEDIAN_WINDOW`] steps (default 10); a longer step is refused as missing samples,
    /// since the interpolated motion across it would be a guess.
    pub max_step_ratio: Real,
    /// Tolerance of the file's `tip_x, tip_y` against the rigid forward kinematics, m
    /// (default 1e-3, the models' tip tolerance; the bond graph's tip includes its pads'
    /// deflection).
    pub tip_tolerance: Real,
    /// Tolerance of `ref_x, ref_y`, `clearance_k` (m) and `pseudo_k`, `pseudo_arm_k` (m²)
    /// against their recomputation (default 1e-6; our own files agree to rounding).
    pub derived_tolerance: Real,
}

impl Default for AuditSettings {
    fn default() -> Self {
        Self { merge_gap: MERGE_GAP, max_depth: 16, continuous: true, max_step_ratio: 10.0, tip_tolerance: 1e-3, derived_tolerance: 1e-6 }
    }
}

/// Two shapes whose clearance is audited.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PairKind {
    /// Robot body `body` (0 base, 1..n links) against obstacle `obstacle` (0-based).
    Obstacle {
        /// 0 the base, k link k.
        body: usize,
        /// 0-based obstacle index.
        obstacle: usize,
    },
    /// Robot bodies `a` < `b`, not adjacent.
    SelfPair {
        /// The first body.
        a: usize,
        /// The second body.
        b: usize,
    },
}

/// A contact found strictly between two samples, where both samples were clear.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct BetweenSampleContact {
    /// The samples around it, s.
    pub sample_before: Real,
    /// The sample after it, s.
    pub sample_after: Real,
    /// Start of the contact (clearance < 0), s.
    pub start: Real,
    /// End of the contact, s.
    pub end: Real,
    /// Least clearance found, m (negative).
    pub min_clearance: Real,
    /// When, s.
    pub min_at: Real,
    /// parry's time of impact for the rigid motion of the two poses, s, if it found one.
    pub cast_time_of_impact: Option<Real>,
}

/// The audit of one pair of shapes.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PairAudit {
    /// Which pair.
    pub pair: PairKind,
    /// E.g. `link 3 – hexagon`, `base – link 2`.
    pub label: String,
    /// Least clearance over the samples and the between-sample searches, m.
    pub min_clearance: Real,
    /// When, s.
    pub min_at: Real,
    /// Contact intervals: the sampled ones and the between-sample contacts, merged.
    pub contacts: Vec<Interval>,
    /// The contacts found only between samples.
    pub between_samples: Vec<BetweenSampleContact>,
    /// Sample intervals where the subdivision reached its finest level without deciding:
    /// (start, end, least clearance found).
    pub unresolved: Vec<(Real, Real, Real)>,
}

/// Barrier criterion vs exact clearance for one obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct BarrierCheck {
    /// Where the pseudo-distance along the arm is < 0.
    pub barrier: Vec<Interval>,
    /// Where the pseudo-distance at the joints and tip is < 0.
    pub barrier_at_joints: Vec<Interval>,
    /// Where the least exact clearance over all bodies is < 0 (at the samples).
    pub exact: Vec<Interval>,
    /// Pseudo-distance (along the arm) < 0 but exact clearance > 0.
    pub false_alarms: Vec<Interval>,
    /// Exact clearance < 0 but pseudo-distance (along the arm) ≥ 0.
    pub misses: Vec<Interval>,
}

/// The audit of one obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ObstacleAudit {
    /// Its name.
    pub name: String,
    /// Contact intervals of any body, between-sample contacts included.
    pub contacts: Vec<Interval>,
    /// Least clearance over all bodies, m.
    pub min_clearance: Real,
    /// When, s.
    pub min_at: Real,
    /// The body with the least clearance (0 base, k link k).
    pub closest_body: usize,
    /// Per body.
    pub bodies: Vec<PairAudit>,
    /// The paper's barrier against the exact answer.
    pub barrier: BarrierCheck,
    /// Least clearance over all bodies at each sample, m (for plots; not serialised).
    #[serde(skip)]
    pub clearance_series: Vec<Real>,
    /// Pseudo-distance along the arm at each sample, m² (for plots; not serialised).
    #[serde(skip)]
    pub pseudo_arm_series: Vec<Real>,
}

/// Work done by the between-sample check.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, schemars::JsonSchema)]
pub struct ContinuousStats {
    /// Pair × sample intervals considered (both ends clear).
    pub intervals: u64,
    /// Certified clear at once by the displacement bound.
    pub certified_at_once: u64,
    /// parry shape casts run.
    pub casts: u64,
    /// Casts that reported a time of impact inside the interval.
    pub cast_hits: u64,
    /// Of those, with a status other than `Converged`.
    pub cast_hits_not_converged: u64,
    /// Cast hits confirmed by a negative signed distance at the time of impact.
    pub cast_hits_confirmed: u64,
    /// Between-sample contacts found.
    pub contacts_found: u64,
    /// Intervals left unresolved at the finest subdivision.
    pub unresolved: u64,
    /// Signed-distance evaluations.
    pub distance_evals: u64,
}

/// The audit of one trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct AuditReport {
    /// Number of samples audited.
    pub samples: usize,
    /// First and last sample times, s.
    pub span: (Real, Real),
    /// Any contact at all (obstacle or self).
    pub any_contact: bool,
    /// Per obstacle, in scenario order.
    pub obstacles: Vec<ObstacleAudit>,
    /// Every non-adjacent pair of robot bodies.
    pub self_collision: Vec<PairAudit>,
    /// Self-contact intervals of any pair.
    pub self_contacts: Vec<Interval>,
    /// Least self-clearance, m, and its pair label and time.
    pub min_self_clearance: Option<(Real, String, Real)>,
    /// Our derived columns found in the file, checked against the poses.
    pub column_checks: Vec<ColumnCheck>,
    /// The between-sample check's work.
    pub continuous: ContinuousStats,
    /// The settings used.
    pub settings: AuditSettings,
}

/// Generalised coordinates of one sample.
#[derive(Debug, Clone)]
struct Config {
    base: Vec2,
    phi: Real,
    q: Vec<Real>,
}

impl Config {
    /// Linear interpolation at fraction s of the way to `b` (angle differences wrapped).
    fn lerp_into(&self, b: &Config, s: Real, out: &mut Config) {
        out.base = self.base + s * (b.base - self.base);
        out.phi = self.phi + s * wrap(b.phi - self.phi);
        for j in 0..self.q.len() {
            out.q[j] = self.q[j] + s * wrap(b.q[j] - self.q[j]);
        }
    }
}

/// Angle difference wrapped to (−π, π].
fn wrap(d: Real) -> Real {
    let tau = std::f64::consts::TAU;
    let w = d - tau * (d / tau).round();
    if w <= -std::f64::consts::PI { w + tau } else { w }
}

/// The audit engine for one model: shapes, workspaces, reach bounds.
struct Auditor<'a> {
    model: &'a Model,
    kin: Kinematics,
    cfg: Config,
    /// ρ_k: bound on the distance of a point of body k from the base CM.
    rho_base: Vec<Real>,
    /// ρ_{jk}: bound on the distance of a point of link k from joint j (`[k][j-1]`).
    rho_joint: Vec<Vec<Real>>,
    settings: AuditSettings,
    stats: ContinuousStats,
    /// Time of the configuration in `kin`, s: where the obstacles are.
    t: Real,
    /// (t0, t1) of the interval under a between-sample check.
    span: (Real, Real),
    /// Bound on the speed of any point of obstacle i, m/s (0 for a static one).
    obstacle_speed: Vec<Real>,
}

impl<'a> Auditor<'a> {
    fn new(model: &'a Model, settings: AuditSettings) -> Self {
        let r = &model.robot;
        let n = r.n;
        let half_diag = 0.5 * (r.base_size[0].powi(2) + r.base_size[1].powi(2)).sqrt();
        let mut rho_base = vec![half_diag];
        let mut rho_joint = vec![Vec::new()];
        for k in 1..=n {
            let to_k: Real = r.length[..k].iter().sum();
            rho_base.push(r.joint1_offset + to_k + 0.5 * r.link_width);
            rho_joint.push((1..=k).map(|j| r.length[j - 1..k].iter().sum::<Real>() + 0.5 * r.link_width).collect());
        }
        Self {
            model,
            kin: Kinematics::new(n),
            cfg: Config { base: Vec2::zeros(), phi: 0.0, q: vec![0.0; n] },
            rho_base,
            rho_joint,
            settings,
            stats: ContinuousStats::default(),
            t: 0.0,
            span: (0.0, 0.0),
            obstacle_speed: model.obstacles.iter().map(|o| o.motion.max_point_speed(o.radius())).collect(),
        }
    }

    /// The robot at configuration c and the obstacles at time t.
    fn set(&mut self, c: &Config, t: Real) {
        self.kin.update(&self.model.robot, c.base, c.phi, &c.q);
        self.t = t;
    }

    fn clearance(&mut self, pair: PairKind) -> Real {
        self.stats.distance_evals += 1;
        let sh = &self.model.shapes;
        match pair {
            PairKind::Obstacle { body, obstacle } => sh.body_clearance(&self.kin, body, obstacle, self.t),
            PairKind::SelfPair { a, b } => sh.body_body_clearance(&self.kin, a, b),
        }
    }

    /// Clearance of `pair` at fraction s between configurations a and b.
    fn clearance_at(&mut self, a: &Config, b: &Config, s: Real, pair: PairKind) -> Real {
        let mut c = std::mem::replace(&mut self.cfg, Config { base: Vec2::zeros(), phi: 0.0, q: Vec::new() });
        a.lerp_into(b, s, &mut c);
        let (t0, t1) = self.span;
        self.set(&c, t0 + s * (t1 - t0));
        self.cfg = c;
        self.clearance(pair)
    }

    /// Max displacement of any point of body k from a to b under linear interpolation.
    fn displacement(&self, a: &Config, b: &Config, k: usize) -> Real {
        let mut d = (b.base - a.base).norm() + wrap(b.phi - a.phi).abs() * self.rho_base[k];
        for j in 1..=k {
            d += wrap(b.q[j - 1] - a.q[j - 1]).abs() * self.rho_joint[k][j - 1];
        }
        d
    }

    /// Max displacement of any point of either shape of `pair` over an interval of `dt`,
    /// from the per-body bounds `d` ([`Auditor::displacement`] of each body) and, for an
    /// obstacle, its point-speed bound × dt. Both parts shrink in proportion on any
    /// sub-interval (the robot's coordinates move linearly in time, the obstacle's speed
    /// bound holds at every time), which the subdivision's certificate relies on.
    fn pair_displacement(&self, d: &[Real], pair: PairKind, dt: Real) -> Real {
        match pair {
            PairKind::Obstacle { body, obstacle } => d[body] + self.obstacle_speed[obstacle] * dt,
            PairKind::SelfPair { a, b } => d[a] + d[b],
        }
    }

    /// The largest turn of either shape of `pair` from a to b over `dt`, rad.
    fn max_turn(&mut self, a: &Config, b: &Config, dt: Real, pair: PairKind) -> Real {
        let mut turn = |k: usize| -> Real {
            self.kin.update(&self.model.robot, a.base, a.phi, &a.q);
            let a0 = self.kin.body_pose(k).1;
            self.kin.update(&self.model.robot, b.base, b.phi, &b.q);
            wrap(self.kin.body_pose(k).1 - a0).abs()
        };
        let model: &Model = self.model;
        match pair {
            PairKind::Obstacle { body, obstacle } => turn(body).max((model.shapes.obstacle_motions[obstacle].rotation_rate * dt).abs()),
            PairKind::SelfPair { a: ka, b: kb } => turn(ka).max(turn(kb)),
        }
    }

    /// parry's nonlinear cast of the pair between the two sample poses; time of impact
    /// from the interval start, s, if inside [0, dt].
    fn cast(&mut self, a: &Config, b: &Config, dt: Real, pair: PairKind) -> Option<Real> {
        self.stats.casts += 1;
        let (t0, t1) = self.span;
        let motion = |this: &mut Self, k: usize| -> NonlinearRigidMotion {
            this.set(a, t0);
            let (c0, a0) = this.kin.body_pose(k);
            this.set(b, t1);
            let (c1, a1) = this.kin.body_pose(k);
            NonlinearRigidMotion::new(pose(c0, a0), to_glam(Vec2::zeros()), to_glam((c1 - c0) / dt), wrap(a1 - a0) / dt)
        };
        let model: &'a Model = self.model;
        let sh = &model.shapes;
        let (m1, g1, m2, g2): (NonlinearRigidMotion, &dyn Shape, NonlinearRigidMotion, &dyn Shape) = match pair {
            PairKind::Obstacle { body, obstacle } => {
                let m1 = motion(self, body);
                // The obstacle's own motion, linearised over the interval (the cast is only a
                // hint; the subdivision below uses its true pose at every time).
                let om = &sh.obstacle_motions[obstacle];
                let m2 = if om.is_static() {
                    NonlinearRigidMotion::constant_position(sh.obstacle_pose(obstacle, t0))
                } else {
                    let (c0, c1) = (om.center_at(t0), om.center_at(t1));
                    NonlinearRigidMotion::new(
                        sh.obstacle_pose(obstacle, t0),
                        to_glam(Vec2::zeros()),
                        to_glam((c1 - c0) / dt),
                        om.rotation_rate,
                    )
                };
                (m1, &sh.bodies[body], m2, &sh.obstacles[obstacle])
            }
            PairKind::SelfPair { a: ka, b: kb } => {
                let (m1, m2) = (motion(self, ka), motion(self, kb));
                (m1, &sh.bodies[ka], m2, &sh.bodies[kb])
            }
        };
        match cast_shapes_nonlinear(&m1, g1, &m2, g2, 0.0, dt, true) {
            Ok(Some(hit)) if hit.time_of_impact.is_finite() && (0.0..=dt).contains(&hit.time_of_impact) => {
                self.stats.cast_hits += 1;
                if !matches!(hit.status, parry2d_f64::query::ShapeCastStatus::Converged) {
                    self.stats.cast_hits_not_converged += 1;
                }
                Some(hit.time_of_impact)
            }
            _ => None,
        }
    }

    /// Between-sample check of `pair` over [t0, t1] (clearances c0, c1 > 0 at the ends;
    /// `d_full` the pair's displacement bound from a to b).
    #[allow(clippy::too_many_arguments)] // the two configurations, times and clearances belong together
    fn between(
        &mut self,
        a: &Config,
        b: &Config,
        t0: Real,
        t1: Real,
        c0: Real,
        c1: Real,
        d_full: Real,
        pair: PairKind,
        out: &mut PairAudit,
    ) {
        self.stats.intervals += 1;
        self.span = (t0, t1);
        if c0 + c1 > d_full {
            self.stats.certified_at_once += 1;
            return;
        }
        let dt = t1 - t0;
        // Step 2: the shape cast, checked by the true signed distance at its time of impact;
        // skipped when a shape turns far (parry's nonlinear cast then takes unbounded time).
        let toi = if dt > 0.0 && self.max_turn(a, b, dt, pair) <= MAX_CAST_TURN { self.cast(a, b, dt, pair) } else { None };
        let mut found: Option<(Real, Real)> = None; // (fraction, clearance < 0)
        if let Some(toi) = toi {
            // The cast stops at first touch; probe a little past it as well.
            for s in [toi / dt, (toi / dt + 1e-3).min(1.0), (toi / dt + 1e-2).min(1.0)] {
                let c = self.clearance_at(a, b, s, pair);
                if c < 0.0 {
                    self.stats.cast_hits_confirmed += 1;
                    found = Some((s, c));
                    break;
                }
            }
        }
        // Step 3: recursive certification.
        let mut least = (c0.min(c1), if c0 <= c1 { 0.0 } else { 1.0 });
        if found.is_none() {
            let mut stack = vec![(0.0, 1.0, c0, c1, 0u32)];
            let mut unresolved = false;
            while let Some((sa, sb, ca, cb, depth)) = stack.pop() {
                if ca + cb > d_full * (sb - sa) {
                    continue;
                }
                if depth >= self.settings.max_depth {
                    unresolved = true;
                    continue;
                }
                let sm = 0.5 * (sa + sb);
                let cm = self.clearance_at(a, b, sm, pair);
                if cm < least.0 {
                    least = (cm, sm);
                }
                if cm < 0.0 {
                    found = Some((sm, cm));
                    break;
                }
                stack.push((sm, sb, cm, cb, depth + 1));
                stack.push((sa, sm, ca, cm, depth + 1));
            }
            if found.is_none() {
                if unresolved {
                    self.stats.unresolved += 1;
                    out.unresolved.push((t0, t1, least.0));
                }
                if least.0 < out.min_clearance {
                    out.min_clearance = least.0;
                    out.min_at = t0 + least.1 * dt;
                }
                return;
            }
        }
        let (s_in, _) = found.expect("a contact was found");
        // Bracket the contact: start in [0, s_in], end in [s_in, 1].
        let mut lo = 0.0;
        let mut hi = s_in;
        for _ in 0..50 {
            let m = 0.5 * (lo + hi);
            if self.clearance_at(a, b, m, pair) < 0.0 { hi = m } else { lo = m }
        }
        let start = hi;
        let (mut lo, mut hi) = (s_in, 1.0);
        for _ in 0..50 {
            let m = 0.5 * (lo + hi);
            if self.clearance_at(a, b, m, pair) < 0.0 { lo = m } else { hi = m }
        }
        let end = lo;
        // Deepest point by golden-section search in [start, end].
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut x0, mut x3) = (start, end);
        let mut x1 = x3 - g * (x3 - x0);
        let mut x2 = x0 + g * (x3 - x0);
        let mut f1 = self.clearance_at(a, b, x1, pair);
        let mut f2 = self.clearance_at(a, b, x2, pair);
        for _ in 0..40 {
            if f1 < f2 {
                x3 = x2;
                x2 = x1;
                f2 = f1;
                x1 = x3 - g * (x3 - x0);
                f1 = self.clearance_at(a, b, x1, pair);
            } else {
                x0 = x1;
                x1 = x2;
                f1 = f2;
                x2 = x0 + g * (x3 - x0);
                f2 = self.clearance_at(a, b, x2, pair);
            }
        }
        let (s_min, c_min) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
        self.stats.contacts_found += 1;
        if c_min < out.min_clearance {
            out.min_clearance = c_min;
            out.min_at = t0 + s_min * dt;
        }
        out.between_samples.push(BetweenSampleContact {
            sample_before: t0,
            sample_after: t1,
            start: t0 + start * dt,
            end: t0 + end * dt,
            min_clearance: c_min,
            min_at: t0 + s_min * dt,
            cast_time_of_impact: toi.map(|x| t0 + x),
        });
    }
}

/// Label of body k: `base` or `link k`.
pub fn body_label(k: usize) -> String {
    if k == 0 { "base".into() } else { format!("link {k}") }
}

/// Every pair the audit checks: each body against each obstacle, then the non-adjacent
/// body pairs (base–link k for k ≥ 2, link i–link j for j − i ≥ 2).
pub fn audited_pairs(n_links: usize, n_obstacles: usize) -> (Vec<Vec<PairKind>>, Vec<PairKind>) {
    let obstacle_pairs = (0..n_obstacles).map(|o| (0..=n_links).map(|k| PairKind::Obstacle { body: k, obstacle: o }).collect()).collect();
    let mut self_pairs = Vec::new();
    for a in 0..=n_links {
        for b in a + 2..=n_links {
            self_pairs.push(PairKind::SelfPair { a, b });
        }
    }
    (obstacle_pairs, self_pairs)
}

/// Steps whose median sets the time scale of the gap check: the first this many.
pub const MEDIAN_WINDOW: usize = 1000;

/// Largest turn of the base angle or a joint angle between two samples, rad (π/2): past it
/// the linear interpolation between them is a guess, and the turn's direction ambiguous.
pub const MAX_TURN: Real = std::f64::consts::FRAC_PI_2;

/// Largest turn of a shape over an interval for which parry's nonlinear shape cast is
/// tried, rad: its work grows without bound with the turn; the subdivision alone is exact.
const MAX_CAST_TURN: Real = 0.5;

/// Zero crossing of the segment (t0, v0)–(t1, v1), as [`space_robot::intervals::negative_intervals`] computes it.
fn crossing(t0: Real, v0: Real, t1: Real, v1: Real) -> Real {
    if v0 == v1 { t0 } else { t0 + (t1 - t0) * v0 / (v0 - v1) }
}

/// [`space_robot::intervals::negative_intervals`] built one sample at a time.
#[derive(Debug, Clone)]
pub struct NegativeIntervals {
    merge_gap: Real,
    prev: Option<(Real, Real)>,
    start: Option<Real>,
    out: Vec<Interval>,
}

impl NegativeIntervals {
    /// An empty builder merging across gaps shorter than `merge_gap`, s.
    pub fn new(merge_gap: Real) -> Self {
        Self { merge_gap, prev: None, start: None, out: Vec::new() }
    }

    /// The next sample: value `v` at time `t`.
    pub fn push(&mut self, t: Real, v: Real) {
        match (self.start, v < 0.0, self.prev) {
            (None, true, None) => self.start = Some(t),
            (None, true, Some((t0, v0))) => self.start = Some(crossing(t0, v0, t, v)),
            (Some(s), false, Some((t0, v0))) => {
                self.close(Interval { start: s, end: crossing(t0, v0, t, v) });
                self.start = None;
            }
            _ => {}
        }
        self.prev = Some((t, v));
    }

    fn close(&mut self, iv: Interval) {
        match self.out.last_mut() {
            Some(last) if iv.start - last.end < self.merge_gap => last.end = iv.end,
            _ => self.out.push(iv),
        }
    }

    /// The intervals; one still open ends at the last sample.
    pub fn finish(mut self) -> Vec<Interval> {
        if let (Some(s), Some((t, _))) = (self.start, self.prev) {
            self.close(Interval { start: s, end: t });
        }
        self.out
    }
}

/// One of our derived columns checked against the recomputation from the poses.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ColumnCheck {
    /// Our column name(s), e.g. `tip_x,tip_y` or `clearance_1`.
    pub column: String,
    /// Against what: `forward kinematics`, `reference path`, `exact clearance`, ….
    pub against: String,
    /// Tolerance, m (m² for pseudo-distances).
    pub tolerance: Real,
    /// Rows checked.
    pub rows: u64,
    /// Rows where the file and the recomputation differ by more than the tolerance.
    pub disagreeing: u64,
    /// Largest difference (distance for a point), m or m².
    pub max_difference: Real,
    /// 1-based line in the file of the largest difference.
    pub worst_line: u64,
    /// Its time, s.
    pub worst_t: Real,
}

impl ColumnCheck {
    fn new(column: String, against: &str, tolerance: Real) -> Self {
        Self { column, against: against.into(), tolerance, rows: 0, disagreeing: 0, max_difference: 0.0, worst_line: 0, worst_t: 0.0 }
    }

    fn add(&mut self, diff: Real, line: u64, t: Real) {
        self.rows += 1;
        if diff > self.tolerance {
            self.disagreeing += 1;
        }
        if diff > self.max_difference {
            (self.max_difference, self.worst_line, self.worst_t) = (diff, line, t);
        }
    }
}

/// One audited sample: time, configuration and the sampled clearance of every pair.
#[derive(Debug, Clone)]
struct Point {
    t: Real,
    cfg: Config,
    clear: Vec<Real>,
}

/// Per obstacle, the streamed barrier check and the optional plot series.
#[derive(Debug, Clone)]
struct ObstacleStream {
    barrier: NegativeIntervals,
    joints: NegativeIntervals,
    exact: NegativeIntervals,
    false_alarms: NegativeIntervals,
    misses: NegativeIntervals,
    clearance_series: Vec<Real>,
    pseudo_arm_series: Vec<Real>,
}

/// Which pairs an audit covers: all, or one of the two halves run on separate threads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Part {
    All,
    Obstacles,
    SelfPairs,
}

/// The audit fed one sample at a time, in bounded memory: it keeps the previous sample
/// (the between-sample check needs only two), running minima and interval builders, never
/// the trajectory. Every entry point ([`audit_model`], [`audit_reader`]) runs through it.
///
/// The first [`MEDIAN_WINDOW`] + 1 samples are held back until the median step is known;
/// then each step is checked against `max_step_ratio` × that median.
pub struct StreamingAudit<'m> {
    model: &'m Model,
    settings: AuditSettings,
    au: Auditor<'m>,
    pairs: Vec<PairKind>,
    audits: Vec<PairAudit>,
    sampled: Vec<NegativeIntervals>,
    obstacles: Vec<ObstacleStream>,
    record_series: bool,
    part: Part,
    checks: Vec<ColumnCheck>,
    warmup: Vec<Sample>,
    median_step: Option<Real>,
    last: Option<(u64, Real)>,
    prev: Option<Point>,
    cur: Point,
    /// Per body, the displacement bound of the current sample interval, m.
    body_displacement: Vec<Real>,
    samples: usize,
    first_t: Real,
}

impl<'m> StreamingAudit<'m> {
    /// An audit of `model`'s robot and obstacles; `record_series` keeps the per-sample
    /// plot series ([`ObstacleAudit::clearance_series`], …), which grow with the trajectory.
    pub fn new(model: &'m Model, settings: &AuditSettings, record_series: bool) -> Self {
        Self::of_part(model, settings, record_series, Part::All)
    }

    fn of_part(model: &'m Model, settings: &AuditSettings, record_series: bool, part: Part) -> Self {
        let n = model.robot.n;
        let n_obs = if part == Part::SelfPairs { 0 } else { model.obstacles.len() };
        let (obstacle_pairs, self_pairs) = audited_pairs(n, n_obs);
        let self_pairs = if part == Part::Obstacles { Vec::new() } else { self_pairs };
        let pairs: Vec<PairKind> = obstacle_pairs.iter().flatten().copied().chain(self_pairs).collect();
        let names: Vec<&str> = model.obstacles.iter().map(|o| o.name.as_str()).collect();
        let audits = pairs
            .iter()
            .map(|p| PairAudit {
                pair: *p,
                label: match *p {
                    PairKind::Obstacle { body, obstacle } => format!("{} – {}", body_label(body), names[obstacle]),
                    PairKind::SelfPair { a, b } => format!("{} – {}", body_label(a), body_label(b)),
                },
                min_clearance: Real::INFINITY,
                min_at: 0.0,
                contacts: Vec::new(),
                between_samples: Vec::new(),
                unresolved: Vec::new(),
            })
            .collect();
        let g = settings.merge_gap;
        let obstacles = (0..n_obs)
            .map(|_| ObstacleStream {
                barrier: NegativeIntervals::new(g),
                joints: NegativeIntervals::new(g),
                exact: NegativeIntervals::new(g),
                false_alarms: NegativeIntervals::new(g),
                misses: NegativeIntervals::new(g),
                clearance_series: Vec::new(),
                pseudo_arm_series: Vec::new(),
            })
            .collect();
        let mut checks = vec![
            ColumnCheck::new("tip_x,tip_y".into(), "forward kinematics", settings.tip_tolerance),
            ColumnCheck::new("ref_x,ref_y".into(), "reference path", settings.derived_tolerance),
        ];
        for k in 1..=n_obs {
            checks.push(ColumnCheck::new(format!("pseudo_{k}"), "pseudo-distance at the joints", settings.derived_tolerance));
            checks.push(ColumnCheck::new(format!("pseudo_arm_{k}"), "pseudo-distance along the arm", settings.derived_tolerance));
            checks.push(ColumnCheck::new(format!("clearance_{k}"), "exact clearance", settings.derived_tolerance));
        }
        let point = || Point { t: 0.0, cfg: Config { base: Vec2::zeros(), phi: 0.0, q: vec![0.0; n] }, clear: vec![0.0; pairs.len()] };
        Self {
            model,
            settings: *settings,
            au: Auditor::new(model, *settings),
            sampled: vec![NegativeIntervals::new(g); pairs.len()],
            cur: point(),
            prev: None,
            body_displacement: vec![0.0; n + 1],
            pairs,
            audits,
            obstacles,
            record_series,
            part,
            checks,
            warmup: Vec::new(),
            median_step: None,
            last: None,
            samples: 0,
            first_t: 0.0,
        }
    }

    /// Audits the next sample. Refuses a sample of another robot, a time not after the
    /// previous one, a gap, and geometry that is not finite.
    pub fn push(&mut self, s: &Sample) -> Result<(), CompareError> {
        let n = self.model.robot.n;
        if s.q.len() != n || s.obstacles.len() != self.model.obstacles.len() {
            return Err(CompareError::Mismatch {
                what: "audit".into(),
                reason: format!(
                    "line {}: {} joint angles and {} obstacles, the scenario has {n} links and {} obstacles",
                    s.line,
                    s.q.len(),
                    s.obstacles.len(),
                    self.model.obstacles.len()
                ),
            });
        }
        if let Some((_, previous)) = self.last.filter(|&(_, t)| s.t.partial_cmp(&t) != Some(std::cmp::Ordering::Greater)) {
            return Err(TrajectoryError::NotIncreasing { line: s.line, t: s.t, previous }.into());
        }
        self.last = Some((s.line, s.t));
        if self.median_step.is_some() {
            return self.process(s);
        }
        self.warmup.push(s.clone());
        if self.warmup.len() > MEDIAN_WINDOW { self.flush_warmup() } else { Ok(()) }
    }

    /// Fixes the median step from the held-back samples and audits them.
    fn flush_warmup(&mut self) -> Result<(), CompareError> {
        let mut steps: Vec<Real> = self.warmup.windows(2).map(|w| w[1].t - w[0].t).collect();
        let median = if steps.is_empty() {
            Real::INFINITY
        } else {
            let mid = (steps.len() - 1) / 2;
            *steps.select_nth_unstable_by(mid, Real::total_cmp).1
        };
        self.median_step = Some(median);
        let held = std::mem::take(&mut self.warmup);
        held.iter().try_for_each(|s| self.process(s))
    }

    fn process(&mut self, s: &Sample) -> Result<(), CompareError> {
        let median = self.median_step.expect("set before any sample is processed");
        if let Some(prev) = &self.prev {
            let step = s.t - prev.t;
            if step > self.settings.max_step_ratio * median {
                return Err(
                    TrajectoryError::Gap { line: s.line, previous: prev.t, step, median, ratio: self.settings.max_step_ratio }.into()
                );
            }
            if self.settings.continuous {
                let turns = std::iter::once(("base_angle".to_string(), wrap(s.phi - prev.cfg.phi)))
                    .chain(s.q.iter().zip(&prev.cfg.q).enumerate().map(|(j, (a, b))| (format!("q{}", j + 1), wrap(a - b))));
                if let Some((column, turn)) = turns.into_iter().find(|(_, d)| d.abs() > MAX_TURN) {
                    return Err(TrajectoryError::TooCoarse { line: s.line, column, turn }.into());
                }
            }
        } else {
            self.first_t = s.t;
        }
        let geometry = |what: String| CompareError::from(TrajectoryError::NonFiniteGeometry { line: s.line, what });
        let mut cur = std::mem::replace(
            &mut self.cur,
            Point { t: 0.0, cfg: Config { base: Vec2::zeros(), phi: 0.0, q: Vec::new() }, clear: Vec::new() },
        );
        cur.t = s.t;
        cur.cfg.base = s.base;
        cur.cfg.phi = s.phi;
        cur.cfg.q.copy_from_slice(&s.q);
        self.au.set(&cur.cfg, s.t);
        if let Some(j) = self.au.kin.points.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(geometry(format!("joint point {}", j + 1)));
        }
        for (i, p) in self.pairs.iter().enumerate() {
            let c = self.au.clearance(*p);
            if !c.is_finite() {
                return Err(geometry(format!("the clearance {}", self.audits[i].label)));
            }
            cur.clear[i] = c;
            let a = &mut self.audits[i];
            if c < a.min_clearance {
                (a.min_clearance, a.min_at) = (c, s.t);
            }
            self.sampled[i].push(s.t, c);
        }
        let n_body = self.model.robot.n + 1;
        for (o, obs) in self.model.obstacles.iter().enumerate().take(self.obstacles.len()) {
            let c = cur.clear[o * n_body..(o + 1) * n_body].iter().copied().fold(Real::INFINITY, Real::min);
            let pa = pseudo_distance::along_arm(&self.au.kin, obs, s.t);
            let pj = pseudo_distance::at_joints(&self.au.kin, obs, s.t);
            if !(pa.is_finite() && pj.is_finite()) {
                return Err(geometry(format!("the pseudo-distance to {}", obs.name)));
            }
            let st = &mut self.obstacles[o];
            st.barrier.push(s.t, pa);
            st.joints.push(s.t, pj);
            st.exact.push(s.t, c);
            st.false_alarms.push(s.t, pa.max(-c));
            st.misses.push(s.t, if pa >= 0.0 { c } else { c.max(-pa) });
            if self.record_series {
                st.clearance_series.push(c);
                st.pseudo_arm_series.push(pa);
            }
            let cols = &s.obstacles[o];
            for (j, (file, ours)) in [(cols.pseudo, pj), (cols.pseudo_arm, pa), (cols.clearance, c)].into_iter().enumerate() {
                if let Some(v) = file {
                    self.checks[2 + 3 * o + j].add((v - ours).abs(), s.line, s.t);
                }
            }
        }
        let checks_columns = self.part != Part::SelfPairs;
        if let (Some(tip), true) = (s.tip, checks_columns) {
            self.checks[0].add((tip - self.au.kin.tip()).norm(), s.line, s.t);
        }
        if let (Some(r), true) = (s.reference, checks_columns) {
            self.checks[1].add((r - self.model.controller.reference.position(s.t)).norm(), s.line, s.t);
        }
        if let (Some(prev), true) = (&self.prev, self.settings.continuous) {
            for (k, d) in self.body_displacement.iter_mut().enumerate() {
                *d = self.au.displacement(&prev.cfg, &cur.cfg, k);
            }
            for (i, p) in self.pairs.iter().enumerate() {
                let (c0, c1) = (prev.clear[i], cur.clear[i]);
                if c0 > 0.0 && c1 > 0.0 {
                    let d = self.au.pair_displacement(&self.body_displacement, *p, cur.t - prev.t);
                    self.au.between(&prev.cfg, &cur.cfg, prev.t, cur.t, c0, c1, d, *p, &mut self.audits[i]);
                }
            }
        }
        self.samples += 1;
        self.cur = match self.prev.replace(cur) {
            Some(old) => old,
            None => {
                Point { t: 0.0, cfg: Config { base: Vec2::zeros(), phi: 0.0, q: vec![0.0; s.q.len()] }, clear: vec![0.0; self.pairs.len()] }
            }
        };
        Ok(())
    }

    /// The report of every sample pushed.
    pub fn finish(mut self) -> Result<AuditReport, CompareError> {
        if self.median_step.is_none() {
            self.flush_warmup()?;
        }
        let Some(last) = &self.prev else { return Err(TrajectoryError::Empty.into()) };
        let span = (self.first_t, last.t);
        let g = self.settings.merge_gap;
        let mut audits: Vec<PairAudit> = self
            .audits
            .into_iter()
            .zip(self.sampled)
            .map(|(mut pa, sampled)| {
                let extra: Vec<Interval> = pa.between_samples.iter().map(|b| Interval { start: b.start, end: b.end }).collect();
                pa.contacts = union(&sampled.finish(), &extra, g);
                pa
            })
            .collect();
        let n_body = self.model.robot.n + 1;
        let self_collision = audits.split_off(self.obstacles.len() * n_body);
        let obstacles = self
            .obstacles
            .into_iter()
            .zip(audits.chunks(n_body))
            .zip(&self.model.obstacles)
            .map(|((st, bodies), obs)| {
                let contacts = bodies.iter().fold(Vec::new(), |acc, b| union(&acc, &b.contacts, g));
                let closest = bodies.iter().enumerate().min_by(|a, b| a.1.min_clearance.total_cmp(&b.1.min_clearance)).expect("n ≥ 1");
                ObstacleAudit {
                    name: obs.name.clone(),
                    contacts,
                    min_clearance: closest.1.min_clearance,
                    min_at: closest.1.min_at,
                    closest_body: closest.0,
                    barrier: BarrierCheck {
                        barrier: st.barrier.finish(),
                        barrier_at_joints: st.joints.finish(),
                        exact: st.exact.finish(),
                        false_alarms: st.false_alarms.finish(),
                        misses: st.misses.finish(),
                    },
                    bodies: bodies.to_vec(),
                    clearance_series: st.clearance_series,
                    pseudo_arm_series: st.pseudo_arm_series,
                }
            })
            .collect::<Vec<_>>();
        let self_contacts = self_collision.iter().fold(Vec::new(), |acc, b| union(&acc, &b.contacts, g));
        let min_self_clearance = self_collision
            .iter()
            .min_by(|a, b| a.min_clearance.total_cmp(&b.min_clearance))
            .map(|p| (p.min_clearance, p.label.clone(), p.min_at));
        let any_contact = !self_contacts.is_empty() || obstacles.iter().any(|o| !o.contacts.is_empty());
        Ok(AuditReport {
            samples: self.samples,
            span,
            any_contact,
            obstacles,
            self_collision,
            self_contacts,
            min_self_clearance,
            column_checks: self.checks.into_iter().filter(|c| c.rows > 0).collect(),
            continuous: self.au.stats,
            settings: self.settings,
        })
    }
}

/// Union of two interval sets, merged across gaps shorter than `merge_gap`.
pub fn union(a: &[Interval], b: &[Interval], merge_gap: Real) -> Vec<Interval> {
    let mut all: Vec<Interval> = a.iter().chain(b).copied().collect();
    all.sort_by(|x, y| x.start.total_cmp(&y.start));
    let mut out: Vec<Interval> = Vec::new();
    for iv in all {
        match out.last_mut() {
            Some(last) if iv.start - last.end < merge_gap => last.end = last.end.max(iv.end),
            _ => out.push(iv),
        }
    }
    out
}

/// Audits a trajectory held in memory against a scenario (the scenario gives the shapes and
/// obstacles), keeping the per-sample plot series.
pub fn audit(scenario: &Scenario, tr: &Trajectory, settings: &AuditSettings) -> Result<AuditReport, CompareError> {
    audit_model(&Model::new(scenario), tr, settings)
}

/// [`audit`] with a model already built.
pub fn audit_model(model: &Model, tr: &Trajectory, settings: &AuditSettings) -> Result<AuditReport, CompareError> {
    let mut a = StreamingAudit::new(model, settings, true);
    let mut s = Sample::default();
    for (i, r) in tr.rows.iter().enumerate() {
        s.set_from_row(i, r);
        a.push(&s)?;
    }
    a.finish()
}

/// Samples handed from the reading thread to the auditing one at a time.
const BATCH: usize = 1024;

/// Audits samples as they are read, in bounded memory (no plot series): this thread parses
/// the CSV while a second one audits, a few batches of [`BATCH`] samples apart. Errors are
/// those of the earliest line at fault, as if read and audited in one pass.
pub fn audit_reader<R: std::io::Read>(
    model: &Model,
    mut reader: SampleReader<R>,
    settings: &AuditSettings,
) -> Result<AuditReport, CompareError> {
    type Batch = std::sync::Arc<Vec<Sample>>;
    let (tx_o, rx_o) = std::sync::mpsc::sync_channel::<Batch>(4);
    let (tx_s, rx_s) = std::sync::mpsc::sync_channel::<Batch>(4);
    // Set when the reader fails: the auditors then stop without finishing, so a truncated
    // stream's "no samples" never hides the reader's error (which names its line). An
    // auditor's own error is about a line before the one the reader failed on, and wins.
    let read_failed = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        let run = |rx: std::sync::mpsc::Receiver<Batch>, part: Part| {
            let read_failed = &read_failed;
            move || -> Result<Option<AuditReport>, CompareError> {
                let mut a = StreamingAudit::of_part(model, settings, false, part);
                for batch in rx {
                    batch.iter().try_for_each(|s| a.push(s))?;
                }
                if read_failed.load(std::sync::atomic::Ordering::SeqCst) { Ok(None) } else { a.finish().map(Some) }
            }
        };
        let obstacles = scope.spawn(run(rx_o, Part::Obstacles));
        let self_pairs = scope.spawn(run(rx_s, Part::SelfPairs));
        let read = (|| {
            let mut batch = Vec::with_capacity(BATCH);
            loop {
                let next = reader.next_sample();
                let done = !matches!(next, Ok(Some(_)));
                if let Ok(Some(s)) = next {
                    batch.push(s.clone());
                }
                if next.is_err() {
                    read_failed.store(true, std::sync::atomic::Ordering::SeqCst);
                }
                if (done || batch.len() == BATCH) && !batch.is_empty() {
                    let b = std::sync::Arc::new(std::mem::replace(&mut batch, Vec::with_capacity(BATCH)));
                    if tx_o.send(b.clone()).is_err() || tx_s.send(b).is_err() {
                        return Ok(()); // an auditor stopped at an error of its own
                    }
                }
                if done {
                    return next.map(|_| ());
                }
            }
        })();
        drop((tx_o, tx_s));
        let join = |h: std::thread::ScopedJoinHandle<'_, Result<Option<AuditReport>, CompareError>>| {
            h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))
        };
        let (o, sp) = (join(obstacles), join(self_pairs));
        match (o, sp, read) {
            (Err(e), _, _) | (_, Err(e), _) => Err(e),
            (_, _, Err(e)) => Err(e.into()),
            (Ok(Some(o)), Ok(Some(sp)), Ok(())) => Ok(o.with_self_pairs(sp)),
            // The reader stopped without an error of its own only when an auditor did.
            _ => Err(CompareError::Mismatch { what: "audit".into(), reason: "the auditors stopped without a report".into() }),
        }
    })
}

/// Reads a trajectory CSV sized for `scenario` (our column names) and audits it, streaming.
pub fn audit_csv(scenario: &Scenario, path: &std::path::Path, settings: &AuditSettings) -> Result<AuditReport, CompareError> {
    let file = std::fs::File::open(path).map_err(|e| TrajectoryError::Io { path: path.display().to_string(), message: e.to_string() })?;
    let reader = SampleReader::with_source(
        file,
        &path.display().to_string(),
        scenario.n_links(),
        scenario.obstacles.len(),
        &ReadOptions::default(),
    )?;
    audit_reader(&Model::new(scenario), reader, settings)
}

impl AuditReport {
    /// This report of the obstacle pairs joined with `other`'s of the self pairs.
    fn with_self_pairs(mut self, other: AuditReport) -> Self {
        self.any_contact |= other.any_contact;
        self.self_collision = other.self_collision;
        self.self_contacts = other.self_contacts;
        self.min_self_clearance = other.min_self_clearance;
        let (a, b) = (&mut self.continuous, other.continuous);
        a.intervals += b.intervals;
        a.certified_at_once += b.certified_at_once;
        a.casts += b.casts;
        a.cast_hits += b.cast_hits;
        a.cast_hits_not_converged += b.cast_hits_not_converged;
        a.cast_hits_confirmed += b.cast_hits_confirmed;
        a.contacts_found += b.contacts_found;
        a.unresolved += b.unresolved;
        a.distance_evals += b.distance_evals;
        self
    }

    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("an audit report serialises")
    }

    /// Writes the JSON report through [`space_robot::write_file`] (whole or not at all).
    pub fn write_json(&self, path: &std::path::Path) -> Result<(), CompareError> {
        Ok(space_robot::write_file(path, self.to_json().as_bytes())?)
    }

    /// A few lines for a terminal: contacts per obstacle, barrier check, self-collision.
    pub fn text(&self) -> String {
        use space_robot::intervals::describe;
        let mut s = format!("{} samples, {:.2}–{:.2} s\n", self.samples, self.span.0, self.span.1);
        for o in &self.obstacles {
            s += &format!(
                "{}: contacts {}; least clearance {:.4} m at {:.2} s ({}); barrier < 0 {}; false alarms {}; misses {}\n",
                o.name,
                describe(&o.contacts),
                o.min_clearance,
                o.min_at,
                body_label(o.closest_body),
                describe(&o.barrier.barrier),
                describe(&o.barrier.false_alarms),
                describe(&o.barrier.misses)
            );
        }
        s += &format!("self-collision: {}", describe(&self.self_contacts));
        if let Some((c, l, t)) = &self.min_self_clearance {
            s += &format!("; least {c:.4} m ({l}) at {t:.2} s");
        }
        for c in &self.column_checks {
            if c.disagreeing > 0 {
                s += &format!(
                    "\ncolumn {} disagrees with the {} in {} of {} rows (tolerance {:e}; worst {:.3e} at line {}, t = {} s)",
                    c.column, c.against, c.disagreeing, c.rows, c.tolerance, c.max_difference, c.worst_line, c.worst_t
                );
            }
        }
        let c = &self.continuous;
        s += &format!(
            "\nbetween samples: {} found, {} unresolved ({} intervals, {} certified at once, {} casts)\n",
            c.contacts_found, c.unresolved, c.intervals, c.certified_at_once, c.casts
        );
        s
    }

    /// Exit code for `xcheck audit`: 0 no contact, 1 some contact (obstacle or self).
    pub fn exit_code(&self) -> i32 {
        i32::from(self.any_contact)
    }
}

//! The exact collision audit of a sampled run (SPEC §5): every robot body against every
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
//!
//! For each consecutive pair of samples where a pair's clearance is positive at both ends:
//!
//! 1. **Certificate.** Under that motion every point of body k moves at most
//!    D_k = |Δbase| + |Δφ| ρ_k + Σ_{j ≤ k} |Δq_j| ρ_{jk}, where ρ_k bounds the distance of
//!    a point of body k from the base CM and ρ_{jk} its distance from joint j (sums of link
//!    lengths plus the half width, or the base half-diagonal). Clearance is 1-Lipschitz in
//!    point displacement, so if c₀ + c₁ > D (D the sum over the two bodies of the pair) the
//!    pair stays strictly apart over the whole interval. Nearly every interval ends here.
//! 2. **Shape cast.** Otherwise parry's [`cast_shapes_nonlinear`] is run with each body
//!    moving rigidly from its first to its second pose (CM velocity Δc/Δt, angular
//!    velocity Δψ/Δt about the CM). Its status is not trusted (it may say `Failed` with a
//!    correct time of impact); a reported time of impact inside the interval is checked by
//!    evaluating the true signed distance there, under the joint-interpolated motion.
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
use space_robot::intervals::{Interval, MERGE_GAP, negative_intervals};
use space_robot::kinematics::Kinematics;
use space_robot::math::{Real, Vec2};
use space_robot::pseudo_distance;
use space_robot::trajectory::{Row, Trajectory};
use space_robot::{Model, Scenario};

use crate::error::CompareError;

/// Settings of the audit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AuditSettings {
    /// Intervals separated by less than this are merged, s (SPEC §7: 0.1 s).
    pub merge_gap: Real,
    /// Depth of the recursive subdivision between two samples: the finest piece is
    /// Δt / 2^max_depth.
    pub max_depth: u32,
    /// Whether to check between samples at all.
    pub continuous: bool,
}

impl Default for AuditSettings {
    fn default() -> Self {
        Self { merge_gap: MERGE_GAP, max_depth: 16, continuous: true }
    }
}

/// Two shapes whose clearance is audited.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    fn of(r: &Row) -> Self {
        Self { base: r.base, phi: r.phi, q: r.q.clone() }
    }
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
        }
    }

    fn set(&mut self, c: &Config) {
        self.kin.update(&self.model.robot, c.base, c.phi, &c.q);
    }

    fn clearance(&mut self, pair: PairKind) -> Real {
        self.stats.distance_evals += 1;
        let sh = &self.model.shapes;
        match pair {
            PairKind::Obstacle { body, obstacle } => sh.body_clearance(&self.kin, body, obstacle),
            PairKind::SelfPair { a, b } => sh.body_body_clearance(&self.kin, a, b),
        }
    }

    /// Clearance of `pair` at fraction s between configurations a and b.
    fn clearance_at(&mut self, a: &Config, b: &Config, s: Real, pair: PairKind) -> Real {
        let mut c = std::mem::replace(&mut self.cfg, Config { base: Vec2::zeros(), phi: 0.0, q: Vec::new() });
        a.lerp_into(b, s, &mut c);
        self.set(&c);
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

    fn pair_displacement(&self, a: &Config, b: &Config, pair: PairKind) -> Real {
        match pair {
            PairKind::Obstacle { body, .. } => self.displacement(a, b, body),
            PairKind::SelfPair { a: ka, b: kb } => self.displacement(a, b, ka) + self.displacement(a, b, kb),
        }
    }

    /// parry's nonlinear cast of the pair between the two sample poses; time of impact
    /// from the interval start, s, if inside [0, dt].
    fn cast(&mut self, a: &Config, b: &Config, dt: Real, pair: PairKind) -> Option<Real> {
        self.stats.casts += 1;
        let motion = |this: &mut Self, k: usize| -> NonlinearRigidMotion {
            this.set(a);
            let (c0, a0) = this.kin.body_pose(k);
            this.set(b);
            let (c1, a1) = this.kin.body_pose(k);
            NonlinearRigidMotion::new(pose(c0, a0), to_glam(Vec2::zeros()), to_glam((c1 - c0) / dt), wrap(a1 - a0) / dt)
        };
        let model: &'a Model = self.model;
        let sh = &model.shapes;
        let (m1, g1, m2, g2): (NonlinearRigidMotion, &dyn Shape, NonlinearRigidMotion, &dyn Shape) = match pair {
            PairKind::Obstacle { body, obstacle } => {
                let m1 = motion(self, body);
                (m1, &sh.bodies[body], NonlinearRigidMotion::constant_position(sh.obstacle_pose(obstacle)), &sh.obstacles[obstacle])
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

    /// Between-sample check of `pair` over [t0, t1] (clearances c0, c1 > 0 at the ends).
    #[allow(clippy::too_many_arguments)] // the two configurations, times and clearances belong together
    fn between(&mut self, a: &Config, b: &Config, t0: Real, t1: Real, c0: Real, c1: Real, pair: PairKind, out: &mut PairAudit) {
        self.stats.intervals += 1;
        let d_full = self.pair_displacement(a, b, pair);
        if c0 + c1 > d_full {
            self.stats.certified_at_once += 1;
            return;
        }
        let dt = t1 - t0;
        // Step 2: the shape cast, checked by the true signed distance at its time of impact.
        let toi = if dt > 0.0 { self.cast(a, b, dt, pair) } else { None };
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

/// Audits a trajectory against a scenario (the scenario gives the shapes and obstacles).
pub fn audit(scenario: &Scenario, tr: &Trajectory, settings: &AuditSettings) -> Result<AuditReport, CompareError> {
    audit_model(&Model::new(scenario), tr, settings)
}

/// [`audit`] with a model already built.
pub fn audit_model(model: &Model, tr: &Trajectory, settings: &AuditSettings) -> Result<AuditReport, CompareError> {
    let n = model.robot.n;
    let n_obs = model.obstacles.len();
    let mismatch = |reason: String| CompareError::Mismatch { what: "audit".into(), reason };
    if tr.rows.is_empty() {
        return Err(mismatch("the trajectory has no rows".into()));
    }
    if let Some(r) = tr.rows.iter().find(|r| r.q.len() != n) {
        return Err(mismatch(format!("row at t = {} has {} joint angles, the scenario has {n} links", r.t, r.q.len())));
    }
    if let Some(w) = tr.rows.windows(2).find(|w| w[1].t.partial_cmp(&w[0].t) != Some(std::cmp::Ordering::Greater)) {
        return Err(mismatch(format!("sample times not increasing: {} then {}", w[0].t, w[1].t)));
    }
    let names: Vec<String> = model.obstacles.iter().map(|o| o.name.clone()).collect();
    let (obstacle_pairs, self_pairs) = audited_pairs(n, n_obs);
    let times: Vec<Real> = tr.rows.iter().map(|r| r.t).collect();
    let configs: Vec<Config> = tr.rows.iter().map(Config::of).collect();
    let mut au = Auditor::new(model, *settings);

    // Sampled clearances of every pair, and the pseudo-distances along the arm.
    let all_pairs: Vec<PairKind> = obstacle_pairs.iter().flatten().copied().chain(self_pairs.iter().copied()).collect();
    let mut series: Vec<Vec<Real>> = vec![Vec::with_capacity(times.len()); all_pairs.len()];
    let mut pseudo_arm: Vec<Vec<Real>> = vec![Vec::with_capacity(times.len()); n_obs];
    let mut pseudo_joints: Vec<Vec<Real>> = vec![Vec::with_capacity(times.len()); n_obs];
    for c in &configs {
        au.set(c);
        for (p, s) in all_pairs.iter().zip(series.iter_mut()) {
            s.push(au.clearance(*p));
        }
        for (o, obs) in model.obstacles.iter().enumerate() {
            pseudo_arm[o].push(pseudo_distance::along_arm(&au.kin, obs));
            pseudo_joints[o].push(pseudo_distance::at_joints(&au.kin, obs));
        }
    }

    let mut audits: Vec<PairAudit> = Vec::with_capacity(all_pairs.len());
    for (p, s) in all_pairs.iter().zip(&series) {
        let (i_min, &c_min) = s.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).expect("rows are not empty");
        let label = match *p {
            PairKind::Obstacle { body, obstacle } => format!("{} – {}", body_label(body), names[obstacle]),
            PairKind::SelfPair { a, b } => format!("{} – {}", body_label(a), body_label(b)),
        };
        let mut pa = PairAudit {
            pair: *p,
            label,
            min_clearance: c_min,
            min_at: times[i_min],
            contacts: negative_intervals(&times, s, settings.merge_gap),
            between_samples: Vec::new(),
            unresolved: Vec::new(),
        };
        if settings.continuous {
            for i in 0..times.len() - 1 {
                if s[i] > 0.0 && s[i + 1] > 0.0 {
                    au.between(&configs[i], &configs[i + 1], times[i], times[i + 1], s[i], s[i + 1], *p, &mut pa);
                }
            }
        }
        let extra: Vec<Interval> = pa.between_samples.iter().map(|b| Interval { start: b.start, end: b.end }).collect();
        pa.contacts = union(&pa.contacts, &extra, settings.merge_gap);
        audits.push(pa);
    }

    let n_body = n + 1;
    let mut obstacles = Vec::with_capacity(n_obs);
    for o in 0..n_obs {
        let bodies: Vec<PairAudit> = audits[o * n_body..(o + 1) * n_body].to_vec();
        let clearance_series: Vec<Real> =
            (0..times.len()).map(|i| (0..n_body).map(|k| series[o * n_body + k][i]).fold(Real::INFINITY, Real::min)).collect();
        let contacts = bodies.iter().fold(Vec::new(), |acc, b| union(&acc, &b.contacts, settings.merge_gap));
        let closest = bodies.iter().enumerate().min_by(|a, b| a.1.min_clearance.total_cmp(&b.1.min_clearance)).expect("n ≥ 1");
        let pa = &pseudo_arm[o];
        let false_alarm: Vec<Real> = pa.iter().zip(&clearance_series).map(|(&p, &c)| p.max(-c)).collect();
        let miss: Vec<Real> = pa.iter().zip(&clearance_series).map(|(&p, &c)| if p >= 0.0 { c } else { c.max(-p) }).collect();
        obstacles.push(ObstacleAudit {
            name: names[o].clone(),
            contacts,
            min_clearance: closest.1.min_clearance,
            min_at: closest.1.min_at,
            closest_body: closest.0,
            barrier: BarrierCheck {
                barrier: negative_intervals(&times, pa, settings.merge_gap),
                barrier_at_joints: negative_intervals(&times, &pseudo_joints[o], settings.merge_gap),
                exact: negative_intervals(&times, &clearance_series, settings.merge_gap),
                false_alarms: negative_intervals(&times, &false_alarm, settings.merge_gap),
                misses: negative_intervals(&times, &miss, settings.merge_gap),
            },
            bodies,
            clearance_series,
            pseudo_arm_series: pa.clone(),
        });
    }
    let self_collision: Vec<PairAudit> = audits[n_obs * n_body..].to_vec();
    let self_contacts = self_collision.iter().fold(Vec::new(), |acc, b| union(&acc, &b.contacts, settings.merge_gap));
    let min_self_clearance = self_collision
        .iter()
        .min_by(|a, b| a.min_clearance.total_cmp(&b.min_clearance))
        .map(|p| (p.min_clearance, p.label.clone(), p.min_at));
    let any_contact = !self_contacts.is_empty() || obstacles.iter().any(|o| !o.contacts.is_empty());
    Ok(AuditReport {
        samples: times.len(),
        span: (times[0], *times.last().expect("rows are not empty")),
        any_contact,
        obstacles,
        self_collision,
        self_contacts,
        min_self_clearance,
        continuous: au.stats,
        settings: *settings,
    })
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

/// Reads a trajectory CSV (SPEC §10) sized for `scenario` and audits it.
pub fn audit_csv(scenario: &Scenario, path: &std::path::Path, settings: &AuditSettings) -> Result<AuditReport, CompareError> {
    let tr = Trajectory::read_csv(path, scenario.n_links(), scenario.obstacles.len())?;
    audit(scenario, &tr, settings)
}

impl AuditReport {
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

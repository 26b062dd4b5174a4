//! The audit fed one sample at a time, in bounded memory: it keeps the previous sample (the
//! search between samples needs only two), running minima and interval builders, never the
//! trajectory.

use space_robot::intervals::{Interval, NegativeIntervals, union};
use space_robot::math::Real;
use space_robot::obstacles::pseudo_distance;
use space_robot::trajectory::{OptionalObstacleColumns, Sample};
use space_robot::{Model, TrajectoryError};

use crate::auditor::Auditor;
use crate::columns::ColumnChecks;
use crate::error::AuditError;
use crate::motion::{Config, wrap};
use crate::pairs::{PairKind, audited_pairs, body_label};
use crate::report::{AngleWrap, AuditReport, BarrierCheck, CoarseSpan, ObstacleAudit, PairAudit};
use crate::settings::AuditSettings;

use super::least::Window;

/// Steps whose median sets the time scale of the coarse-step check: the first this many.
pub const MEDIAN_WINDOW: usize = 1000;

/// Largest turn of the base angle or a joint angle between two samples that is searched
/// between them, rad (π/2): past it the linear interpolation is a guess, and the turn's
/// direction ambiguous, so the interval is reported as a coarse span.
pub const MAX_TURN: Real = std::f64::consts::FRAC_PI_2;

/// One audited sample: time, configuration and the clearance of every pair, exact or a lower
/// bound (see [`StreamingAudit`]).
#[derive(Debug, Clone)]
pub(super) struct Point {
    pub(super) t: Real,
    /// Index of the sample in the stream.
    pub(super) idx: u64,
    /// Its slot in [`Window`].
    pub(super) slot: u32,
    pub(super) cfg: Config,
    pub(super) clear: Vec<Real>,
    /// Whether `clear[i]` is the exact clearance (else a positive lower bound).
    pub(super) exact: Vec<bool>,
    /// Per obstacle, the pseudo-distance along the arm, m².
    pub(super) pa: Vec<Real>,
}

/// Per obstacle, the streamed barrier check and the optional plot series.
#[derive(Debug, Clone)]
pub(super) struct ObstacleStream {
    pub(super) barrier: NegativeIntervals,
    pub(super) joints: NegativeIntervals,
    pub(super) exact: NegativeIntervals,
    pub(super) false_alarms: NegativeIntervals,
    pub(super) misses: NegativeIntervals,
    pub(super) clearance_series: Vec<Real>,
    pub(super) pseudo_arm_series: Vec<Real>,
}

impl ObstacleStream {
    fn new(g: Real) -> Self {
        let b = || NegativeIntervals::new(g);
        Self {
            barrier: b(),
            joints: b(),
            exact: b(),
            false_alarms: b(),
            misses: b(),
            clearance_series: Vec::new(),
            pseudo_arm_series: Vec::new(),
        }
    }
}

/// Which pairs an audit covers: all, or one of the two halves run on separate threads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Part {
    All,
    Obstacles,
    SelfPairs,
}

/// The streamed audit. Every entry point ([`crate::audit_model`], [`crate::audit_reader`])
/// runs through it.
///
/// A pair's exact clearance is computed at a sample only where it can change the report: a
/// cheap lower bound stands for it when the bound is positive and the pair was clear at the
/// sample before. The bound is the sample before's value less the interval's reach bound
/// ([`Auditor::pair_reach`]) where that is enough, else the shapes' ([`Auditor::bound`]). A
/// bound not above the pair's least clearance so far waits in a window of recent samples,
/// made exact where it can set the least clearance (`least.rs`). The least
/// clearance to each obstacle (bodies queried in the order of their bounds, as
/// [`space_robot::obstacles::Shapes::robot_clearance`]) is exact at every sample when the plot
/// series are kept or the sample carries that clearance, else around its streams' sign
/// changes. A bound at a sample next to a contact is made exact before the contact's end is
/// interpolated, and one in an interval not certified by the bounds before the interval is
/// searched: the report is the one exact clearances everywhere give, but for the count of
/// evaluations.
///
/// The first [`MEDIAN_WINDOW`] + 1 samples are held back until the median step is known;
/// then each step is compared with `max_step_ratio` × that median.
pub struct StreamingAudit<'m> {
    pub(super) model: &'m Model,
    pub(super) settings: AuditSettings,
    pub(super) au: Auditor<'m>,
    pub(super) pairs: Vec<PairKind>,
    pub(super) audits: Vec<PairAudit>,
    pub(super) sampled: Vec<NegativeIntervals>,
    /// Per pair, every contact run the search found, as times.
    pub(super) found: Vec<Vec<Interval>>,
    pub(super) obstacles: Vec<ObstacleStream>,
    pub(super) record_series: bool,
    /// Whether the samples' obstacle columns are the model's own ([`crate::audit_sampled`]):
    /// taken as they are, not computed again nor checked.
    pub(crate) obstacle_columns_ours: bool,
    pub(super) part: Part,
    pub(super) checks: ColumnChecks,
    pub(super) coarse: Vec<CoarseSpan>,
    pub(super) wraps: Vec<AngleWrap>,
    pub(super) warmup: Vec<Sample>,
    pub(super) median_step: Option<Real>,
    pub(super) last: Option<Real>,
    pub(super) prev: Option<Point>,
    /// The point before `prev`, kept for its buffers.
    pub(super) spare: Option<Point>,
    /// Per body, the displacement bound of the current sample interval, m.
    pub(super) body_displacement: Vec<Real>,
    /// Per body, the same relative to the base (for the self pairs), m.
    pub(super) base_frame_displacement: Vec<Real>,
    /// Per body, the sums of [`Auditor::turn_sums`] over the current sample interval.
    pub(super) turn_sum: Vec<Real>,
    pub(super) moment_sum: Vec<Real>,
    /// Per joint, its turn over the current sample interval (scratch), rad.
    pub(super) turns: Vec<Real>,
    /// Pairs in the order of their bounds (scratch of the least clearance to an obstacle).
    pub(super) order: Vec<usize>,
    /// The recent samples at which a pair's least clearance waits to be made exact.
    pub(super) window: Window,
    /// Per pair, the tie-break key of its least clearance ([`StreamingAudit::record`]).
    pub(super) min_key: Vec<u64>,
    pub(super) samples: usize,
    /// Samples pushed, the warm-up included.
    pub(super) pushed: u64,
    pub(super) first_t: Real,
}

/// Appends an unresolved span, joined to the last one when they touch (so a search budget
/// spent early leaves one span per pair, not one per interval).
pub(super) fn push_unresolved(spans: &mut Vec<(Real, Real, Real)>, u: (Real, Real, Real)) {
    match spans.last_mut() {
        Some(last) if u.0 <= last.1 => (last.1, last.2) = (u.1, last.2.min(u.2)),
        _ => spans.push(u),
    }
}

/// The CSV column of angle j of a sample: 0 the base angle, j ≥ 1 joint j.
fn angle_column(j: usize) -> String {
    if j == 0 { "base_angle".into() } else { format!("q{j}") }
}

/// A pair's audit before any sample.
fn empty_audit(pair: PairKind, names: &[&str]) -> PairAudit {
    let label = match pair {
        PairKind::Obstacle { body, obstacle } => format!("{} – {}", body_label(body), names[obstacle]),
        PairKind::SelfPair { a, b } => format!("{} – {}", body_label(a), body_label(b)),
    };
    PairAudit {
        pair,
        label,
        min_clearance: Real::INFINITY,
        min_at: 0.0,
        contacts: Vec::new(),
        between_samples: Vec::new(),
        unresolved: Vec::new(),
    }
}

impl<'m> StreamingAudit<'m> {
    /// An audit of `model`'s robot and obstacles; `record_series` keeps the per-sample
    /// plot series ([`ObstacleAudit::clearance_series`], …), which grow with the trajectory.
    pub fn new(model: &'m Model, settings: &AuditSettings, record_series: bool) -> Self {
        Self::of_part(model, settings, record_series, Part::All)
    }

    pub(crate) fn of_part(model: &'m Model, settings: &AuditSettings, record_series: bool, part: Part) -> Self {
        let n = model.robot.n;
        let n_obs = if part == Part::SelfPairs { 0 } else { model.obstacles.len() };
        let (obstacle_pairs, self_pairs) = audited_pairs(n, n_obs);
        let self_pairs = if part == Part::Obstacles { Vec::new() } else { self_pairs };
        let pairs: Vec<PairKind> = obstacle_pairs.iter().flatten().copied().chain(self_pairs).collect();
        let names: Vec<&str> = model.obstacles.iter().map(|o| o.name.as_str()).collect();
        let g = settings.merge_gap;
        let n_pairs = pairs.len();
        Self {
            model,
            settings: *settings,
            au: Auditor::new(model, *settings),
            audits: pairs.iter().map(|p| empty_audit(*p, &names)).collect(),
            sampled: vec![NegativeIntervals::new(g); pairs.len()],
            found: vec![Vec::new(); pairs.len()],
            obstacles: (0..n_obs).map(|_| ObstacleStream::new(g)).collect(),
            checks: ColumnChecks::new(n_obs, settings.tip_tolerance, settings.derived_tolerance),
            pairs,
            record_series,
            obstacle_columns_ours: false,
            part,
            coarse: Vec::new(),
            wraps: Vec::new(),
            warmup: Vec::new(),
            median_step: None,
            last: None,
            prev: None,
            spare: None,
            body_displacement: vec![0.0; n + 1],
            base_frame_displacement: vec![0.0; n + 1],
            turn_sum: vec![0.0; n + 1],
            moment_sum: vec![0.0; n + 1],
            turns: Vec::with_capacity(n),
            order: Vec::with_capacity(n + 1),
            window: Window::new(n, n_pairs),
            min_key: vec![u64::MAX; n_pairs],
            samples: 0,
            pushed: 0,
            first_t: 0.0,
        }
    }

    /// Audits the next sample. Refuses a sample of another robot, a time not after the
    /// previous one, and geometry that is not finite.
    pub fn push(&mut self, s: &Sample) -> Result<(), AuditError> {
        if self.au.stopped() {
            return Err(AuditError::Cancelled);
        }
        let (n, n_obs) = (self.model.robot.n, self.model.obstacles.len());
        if s.q.len() != n || s.obstacles.len() != n_obs {
            let (joints, obstacles) = (s.q.len(), s.obstacles.len());
            return Err(AuditError::Mismatch { line: s.line, joints, obstacles, links: n, scenario_obstacles: n_obs });
        }
        self.pushed += 1;
        if self.pushed > self.settings.max_rows {
            return Err(AuditError::TooManyRows { line: s.line, limit: self.settings.max_rows });
        }
        if let Some(previous) = self.last.filter(|&t| s.t.partial_cmp(&t) != Some(std::cmp::Ordering::Greater)) {
            return Err(TrajectoryError::NotIncreasing { line: s.line, t: s.t, previous }.into());
        }
        self.last = Some(s.t);
        if self.median_step.is_some() {
            return self.process(s);
        }
        self.warmup.push(s.clone());
        if self.warmup.len() > MEDIAN_WINDOW { self.flush_warmup() } else { Ok(()) }
    }

    /// Stops the audit when `stop` is set: the search between samples ends at its next
    /// evaluation, and the next [`StreamingAudit::push`] or the finish fails with
    /// [`AuditError::Cancelled`].
    pub fn stop_when(&mut self, stop: &'m std::sync::atomic::AtomicBool) {
        self.au.stop = Some(stop);
    }

    /// Fixes the median step from the held-back samples and audits them.
    fn flush_warmup(&mut self) -> Result<(), AuditError> {
        let mut steps: Vec<Real> = self.warmup.windows(2).map(|w| w[1].t - w[0].t).collect();
        let median = if steps.is_empty() {
            Real::INFINITY
        } else {
            let mid = (steps.len() - 1) / 2;
            *steps.select_nth_unstable_by(mid, Real::total_cmp).1
        };
        self.median_step = Some(median);
        let held = std::mem::take(&mut self.warmup);
        held.iter().try_for_each(|s| if self.au.stopped() { Err(AuditError::Cancelled) } else { self.process(s) })
    }

    fn process(&mut self, s: &Sample) -> Result<(), AuditError> {
        let prev = self.prev.take();
        let coarse = prev.as_ref().and_then(|p| self.coarseness(p, s));
        if prev.is_none() {
            self.first_t = s.t;
        }
        let mut cur = self.spare.take().unwrap_or_else(|| Point {
            t: 0.0,
            idx: 0,
            slot: 0,
            cfg: Config::zeros(s.q.len()),
            clear: Vec::new(),
            exact: Vec::new(),
            pa: Vec::new(),
        });
        (cur.t, cur.idx, cur.cfg.base, cur.cfg.phi) = (s.t, self.samples as u64, s.base, s.phi);
        cur.cfg.q.copy_from_slice(&s.q);
        let mut prev = prev;
        self.open_slot(&mut cur, prev.as_ref(), s)?;
        self.sample_pairs(&mut cur, prev.as_ref(), s)?;
        self.sample_obstacles(&mut cur, s)?;
        if let Some(prev) = &mut prev {
            self.settle(prev, &mut cur);
            if self.settings.continuous {
                match coarse {
                    Some(reason) => self.coarse.push(CoarseSpan { start: prev.t, end: cur.t, reason }),
                    None => self.between_all(prev, &mut cur),
                }
            }
        }
        self.samples += 1;
        self.prev = Some(cur);
        self.spare = prev;
        Ok(())
    }

    /// Why the interval from `prev` to `s` is not searched between its samples, if it is
    /// not; counts the angle jumps read as wraps.
    fn coarseness(&mut self, prev: &Point, s: &Sample) -> Option<String> {
        let median = self.median_step.expect("set before any sample is processed");
        let step = s.t - prev.t;
        let mut reason = (step > self.settings.max_step_ratio * median)
            .then(|| format!("a step of {step:.6} s, more than {} × the median step {median:.6} s", self.settings.max_step_ratio));
        let angles = std::iter::once(s.phi - prev.cfg.phi).chain(s.q.iter().zip(&prev.cfg.q).map(|(a, b)| a - b));
        for (j, d) in angles.enumerate() {
            // A jump of a turn or more is no wrap of any 2π-wide convention: the joint moved
            // that far, and the interpolation cannot say how.
            if reason.is_none() && d.abs() >= std::f64::consts::TAU {
                reason = Some(format!("{} changes by {d:.3} rad, a turn or more", angle_column(j)));
            } else if d.abs() > std::f64::consts::PI {
                self.note_wrap(angle_column(j), prev.t, d);
            }
            if reason.is_none() && wrap(d).abs() > MAX_TURN {
                reason = Some(format!("{} turns {:.3} rad, more than π/2", angle_column(j), wrap(d)));
            }
        }
        reason
    }

    fn note_wrap(&mut self, column: String, t: Real, jump: Real) {
        match self.wraps.iter_mut().find(|w| w.column == column) {
            Some(w) => w.count += 1,
            None => self.wraps.push(AngleWrap { column, count: 1, first_at: t, first_jump: jump }),
        }
    }

    /// The barrier check per obstacle and the check of the file's derived columns.
    /// The exact-clearance streams per obstacle follow one sample later ([`Self::settle`]).
    fn sample_obstacles(&mut self, cur: &mut Point, s: &Sample) -> Result<(), AuditError> {
        cur.pa.clear();
        for (o, obs) in self.model.obstacles.iter().enumerate().take(self.obstacles.len()) {
            let cols = &s.obstacles[o];
            // The model's own columns are taken as they are; a file's are checked.
            let (ours, file) = if self.obstacle_columns_ours {
                (*cols, OptionalObstacleColumns::default())
            } else {
                (OptionalObstacleColumns::default(), *cols)
            };
            let c = ours.clearance.unwrap_or_else(|| self.least(cur, o));
            let pa = ours.pseudo_arm.unwrap_or_else(|| pseudo_distance::along_arm(&self.au.kin, obs, s.t));
            let pj = ours.pseudo.unwrap_or_else(|| pseudo_distance::at_joints(&self.au.kin, obs, s.t));
            if !(pa.is_finite() && pj.is_finite()) {
                let what = format!("the pseudo-distance to {}", obs.name);
                return Err(TrajectoryError::NonFiniteGeometry { line: s.line, what }.into());
            }
            let st = &mut self.obstacles[o];
            st.barrier.push(s.t, pa);
            st.joints.push(s.t, pj);
            cur.pa.push(pa);
            if self.record_series {
                st.clearance_series.push(c);
                st.pseudo_arm_series.push(pa);
            }
            for (j, (file, ours)) in [(file.pseudo, pj), (file.pseudo_arm, pa), (file.clearance, c)].into_iter().enumerate() {
                if let Some(v) = file {
                    self.checks.obstacle(o, j).add((v - ours).abs(), s.line, s.t);
                }
            }
        }
        if self.part != Part::SelfPairs {
            if let Some(tip) = s.tip {
                self.checks.tip().add((tip - self.au.kin.tip()).norm(), s.line, s.t);
            }
            if let Some(r) = s.reference {
                self.checks.reference().add((r - self.model.controller.reference.position(s.t)).norm(), s.line, s.t);
            }
        }
        Ok(())
    }

    /// The report of every sample pushed.
    pub fn finish(mut self) -> Result<AuditReport, AuditError> {
        if self.median_step.is_none() {
            self.flush_warmup()?;
        }
        if self.au.stopped() {
            return Err(AuditError::Cancelled);
        }
        let Some(last) = self.prev.take() else { return Err(TrajectoryError::Empty.into()) };
        if self.samples < 2 {
            return Err(TrajectoryError::OneSample { t: last.t }.into());
        }
        self.resolve_window()?;
        let span = (self.first_t, last.t);
        for (i, sampled) in self.sampled.iter_mut().enumerate() {
            sampled.push(last.t, last.clear[i]);
        }
        for o in 0..self.obstacles.len() {
            self.push_obstacle(&last, o);
        }
        let g = self.settings.merge_gap;
        let mut audits: Vec<PairAudit> = self
            .audits
            .into_iter()
            .zip(self.sampled)
            .zip(self.found)
            .map(|((mut pa, sampled), found)| {
                pa.contacts = union(&sampled.finish(), &found, g);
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
            .map(|((st, bodies), obs)| obstacle_audit(st, bodies, &obs.name, g))
            .collect();
        let mut report = AuditReport {
            samples: self.samples,
            span,
            any_contact: false,
            certified_clear: false,
            obstacles,
            self_contacts: Vec::new(),
            min_self_clearance: None,
            self_collision,
            coarse: self.coarse,
            wraps: self.wraps,
            column_checks: self.checks.finish(),
            continuous: self.au.stats,
            settings: self.settings,
        };
        report.conclude();
        Ok(report)
    }
}

/// One obstacle's audit from its bodies' and its barrier streams.
fn obstacle_audit(st: ObstacleStream, bodies: &[PairAudit], name: &str, g: Real) -> ObstacleAudit {
    let contacts = bodies.iter().fold(Vec::new(), |acc, b| union(&acc, &b.contacts, g));
    let closest = bodies.iter().enumerate().min_by(|a, b| a.1.min_clearance.total_cmp(&b.1.min_clearance)).expect("n ≥ 1");
    ObstacleAudit {
        name: name.to_string(),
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
}

impl AuditReport {
    /// The self-collision summary and the two verdicts, from the pairs.
    pub(crate) fn conclude(&mut self) {
        let g = self.settings.merge_gap;
        self.self_contacts = self.self_collision.iter().fold(Vec::new(), |acc, b| union(&acc, &b.contacts, g));
        self.min_self_clearance = self
            .self_collision
            .iter()
            .min_by(|a, b| a.min_clearance.total_cmp(&b.min_clearance))
            .map(|p| (p.min_clearance, p.label.clone(), p.min_at));
        self.any_contact = !self.self_contacts.is_empty() || self.obstacles.iter().any(|o| !o.contacts.is_empty());
        self.certified_clear = !self.any_contact && self.settings.continuous && !self.has_unresolved();
    }

    /// This report of the obstacle pairs joined with `other`'s of the self pairs.
    pub(crate) fn with_self_pairs(mut self, other: AuditReport) -> Self {
        self.self_collision = other.self_collision;
        self.continuous.add(&other.continuous);
        self.conclude();
        self
    }
}

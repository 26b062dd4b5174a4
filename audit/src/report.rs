//! What the audit reports: per pair, per obstacle, self-collision, the coarse spans it could
//! not certify, and its work.

use serde::Serialize;
use space_robot::intervals::{Interval, describe};
use space_robot::math::Real;

use crate::columns::ColumnCheck;
use crate::pairs::{PairKind, body_label};
use crate::settings::AuditSettings;

/// A contact found strictly between two samples, not joined to a contact at a sample.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct BetweenSampleContact {
    /// The sample before it, s.
    pub sample_before: Real,
    /// The sample after it, s.
    pub sample_after: Real,
    /// Start of the contact (clearance < 0), s, to the search's resolution.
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
    /// Contact intervals: the sampled ones and every contact found between samples, merged.
    pub contacts: Vec<Interval>,
    /// The contacts found only between samples.
    pub between_samples: Vec<BetweenSampleContact>,
    /// Parts of sample intervals the search could not decide (finest resolution or its
    /// evaluation budget reached): (start, end, least clearance found).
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
    /// Least clearance over all bodies, at the samples and between them, m.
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

/// A sample interval the audit did not search between its samples, and why: the
/// interpolated motion across it would be a guess.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct CoarseSpan {
    /// The sample before, s.
    pub start: Real,
    /// The sample after, s.
    pub end: Real,
    /// E.g. `a step of 0.021 s, 21 × the median step 0.001 s` or `q3 turns 2.10 rad`.
    pub reason: String,
}

/// Where consecutive samples of an angle differ by more than π and the difference was read
/// as the shorter turn the other way (a wrap into (−π, π], say).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct AngleWrap {
    /// `base_angle` or `qj`.
    pub column: String,
    /// How many sample intervals.
    pub count: u64,
    /// The first one's start, s.
    pub first_at: Real,
    /// Its difference as written, rad.
    pub first_jump: Real,
}

/// Work done by the between-sample check.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, schemars::JsonSchema)]
pub struct ContinuousStats {
    /// Pair × sample intervals searched (not both ends in contact).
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
    /// Pair × sample intervals with a part left unresolved.
    pub unresolved: u64,
    /// Signed-distance evaluations.
    pub distance_evals: u64,
    /// Where the between-sample search of a kind of pair (obstacle or self) spent its
    /// budget ([`crate::AuditSettings::max_search_evaluations`], `--limit search`), s: the
    /// start of that sample interval; from it on, every interval of that kind not certified
    /// at once is unresolved. `None`: the budget sufficed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub search_budget_spent_at: Option<Real>,
}

impl ContinuousStats {
    /// The sum of two halves' work.
    pub(crate) fn add(&mut self, b: &ContinuousStats) {
        self.intervals += b.intervals;
        self.certified_at_once += b.certified_at_once;
        self.casts += b.casts;
        self.cast_hits += b.cast_hits;
        self.cast_hits_not_converged += b.cast_hits_not_converged;
        self.cast_hits_confirmed += b.cast_hits_confirmed;
        self.contacts_found += b.contacts_found;
        self.unresolved += b.unresolved;
        self.distance_evals += b.distance_evals;
        self.search_budget_spent_at = match (self.search_budget_spent_at, b.search_budget_spent_at) {
            (Some(x), Some(y)) => Some(x.min(y)),
            (x, y) => x.or(y),
        };
    }
}

/// The audit of one trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct AuditReport {
    /// Number of samples audited.
    pub samples: usize,
    /// First and last sample times, s.
    pub span: (Real, Real),
    /// Any contact at all (obstacle or self), at the samples or between them.
    pub any_contact: bool,
    /// No contact, and every sample interval decided: no unresolved part, no coarse span.
    pub certified_clear: bool,
    /// Per obstacle, in scenario order.
    pub obstacles: Vec<ObstacleAudit>,
    /// Every non-adjacent pair of robot bodies.
    pub self_collision: Vec<PairAudit>,
    /// Self-contact intervals of any pair.
    pub self_contacts: Vec<Interval>,
    /// Least self-clearance, m, and its pair label and time.
    pub min_self_clearance: Option<(Real, String, Real)>,
    /// Sample intervals not searched between their samples (too long or too large a turn).
    pub coarse: Vec<CoarseSpan>,
    /// Angle columns whose jumps were read as wraps.
    pub wraps: Vec<AngleWrap>,
    /// Our derived columns found in the file, checked against the poses.
    pub column_checks: Vec<ColumnCheck>,
    /// The between-sample check's work.
    pub continuous: ContinuousStats,
    /// The settings used.
    pub settings: AuditSettings,
}

impl AuditReport {
    /// Every pair's audit: obstacle pairs, then self pairs.
    pub fn pairs(&self) -> impl Iterator<Item = &PairAudit> {
        self.obstacles.iter().flat_map(|o| &o.bodies).chain(&self.self_collision)
    }

    /// Whether some part of some sample interval was left undecided.
    pub fn has_unresolved(&self) -> bool {
        !self.coarse.is_empty() || self.pairs().any(|p| !p.unresolved.is_empty())
    }

    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("an audit report serialises")
    }

    /// Exit code for `xcheck audit`: 0 certified clear, 1 a contact or a span not certified.
    pub fn exit_code(&self) -> i32 {
        i32::from(!self.certified_clear)
    }

    /// A few lines for a terminal: contacts per obstacle, barrier check, self-collision,
    /// what could not be certified.
    pub fn text(&self) -> String {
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
        self.column_checks.iter().filter(|c| c.disagreeing > 0).for_each(|c| s += &c.text());
        let c = &self.continuous;
        s += &format!(
            "\nbetween samples: {} found, {} unresolved ({} intervals, {} certified at once, {} casts)\n",
            c.contacts_found, c.unresolved, c.intervals, c.certified_at_once, c.casts
        );
        s += &self.caveats();
        s
    }

    /// The lines about what was read as a wrap and what could not be certified.
    fn caveats(&self) -> String {
        let mut s = String::new();
        for w in &self.wraps {
            s += &format!(
                "{}: {} jump(s) of more than π read as the shorter turn (first at {} s: {:.3} rad)\n",
                w.column, w.count, w.first_at, w.first_jump
            );
        }
        if let Some(first) = self.coarse.first() {
            s += &format!(
                "NOT CERTIFIED: {} sample interval(s) too coarse to search between samples (first {}–{} s: {})\n",
                self.coarse.len(),
                first.start,
                first.end,
                first.reason
            );
        }
        if let Some(p) = self.pairs().find(|p| !p.unresolved.is_empty()) {
            let (a, b, least) = p.unresolved[0];
            s += &format!(
                "NOT CERTIFIED: parts of sample intervals unresolved (first {a}–{b} s, {}, least clearance {least:.3e} m)\n",
                p.label
            );
        }
        if let Some(t) = self.continuous.search_budget_spent_at {
            s += &format!(
                "NOT CERTIFIED: the between-sample search spent its budget of {} signed-distance evaluations in the interval from {t} s; \
                 what it did not reach is unresolved (raise it with --limit search=N)\n",
                self.settings.max_search_evaluations
            );
        }
        s
    }
}

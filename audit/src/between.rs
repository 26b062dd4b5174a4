//! The search between two samples: every part of a sample interval is certified clear,
//! found in contact, or reported unresolved — never assumed.
//!
//! A piece [sa, sb] of the interval (fractions of it) with clearances ca, cb at its ends
//! and the pair's displacement bound D over the whole interval is
//! * **clear** when ca, cb > 0 and ca + cb > D (sb − sa): the clearance is 1-Lipschitz in
//!   point displacement, so it cannot reach zero inside;
//! * **in contact throughout** when ca, cb ≤ 0 and −(ca + cb) ≥ D (sb − sa), by the same
//!   bound (the shapes are convex, so penetration depth is 1-Lipschitz too); touching
//!   (a clearance of exactly 0) is contact, so a pair resting in touch is found at once;
//! * else split at its midpoint, down to a piece of 2^−`max_depth`, where a piece with an
//!   end at or below zero counts as contact (the contact's ends are known to that resolution) and
//!   one without is **unresolved**, as is every piece left when the interval's
//!   `max_evaluations` run out.
//! The search covers the whole interval: several contacts inside one interval are each
//! found (contacts closer than the merge gap are joined).

use space_robot::math::Real;

use crate::auditor::Auditor;
use crate::motion::Config;
use crate::pairs::PairKind;

/// A piece of a sample interval: fractions of it and the clearances at its ends, m.
#[derive(Debug, Clone, Copy)]
struct Piece {
    sa: Real,
    sb: Real,
    ca: Real,
    cb: Real,
}

/// What the certificate says of a piece.
enum Verdict {
    Clear,
    Contact,
    Unresolved,
    Split,
}

/// The certificate of the module docs for a piece, `slack` = D, `finest` the resolution.
fn classify(p: &Piece, slack: Real, finest: Real) -> Verdict {
    let bound = slack * (p.sb - p.sa);
    if p.ca > 0.0 && p.cb > 0.0 && p.ca + p.cb > bound {
        Verdict::Clear
    } else if p.ca <= 0.0 && p.cb <= 0.0 && -(p.ca + p.cb) >= bound {
        Verdict::Contact
    } else if p.sb - p.sa <= finest {
        if p.ca <= 0.0 || p.cb <= 0.0 { Verdict::Contact } else { Verdict::Unresolved }
    } else {
        Verdict::Split
    }
}

/// A maximal run of pieces of one kind (gaps shorter than the merge gap joined), as
/// fractions, with the least clearance seen in it and where.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    pub sa: Real,
    pub sb: Real,
    pub least: Real,
    pub least_at: Real,
}

/// Appends a piece to the runs, joining the last run when the gap is under `join`.
fn extend(runs: &mut Vec<Run>, p: &Piece, join: Real) {
    let (least, least_at) = if p.ca <= p.cb { (p.ca, p.sa) } else { (p.cb, p.sb) };
    match runs.last_mut() {
        Some(r) if p.sa - r.sb < join => {
            r.sb = p.sb;
            if least < r.least {
                (r.least, r.least_at) = (least, least_at);
            }
        }
        _ => runs.push(Run { sa: p.sa, sb: p.sb, least, least_at }),
    }
}

/// What the search of one pair over one sample interval found, in fractions of it.
#[derive(Debug, Default)]
pub(crate) struct Findings {
    /// Contact runs, in order.
    pub contacts: Vec<Run>,
    /// Unresolved runs, in order.
    pub unresolved: Vec<Run>,
    /// Least clearance evaluated anywhere in the interval, and where.
    pub least: (Real, Real),
}

impl Auditor<'_> {
    /// Searches [`Auditor::span`] for `pair`, moving from a to b; `c0`, `c1` the clearances
    /// at the ends, `d` the pair's displacement bound over the interval, `seed` a point
    /// already evaluated inside (fraction, clearance), e.g. a confirmed cast hit.
    pub fn search(&mut self, a: &Config, b: &Config, ends: (Real, Real), d: Real, pair: PairKind, seed: Option<(Real, Real)>) -> Findings {
        let (c0, c1) = ends;
        let finest = 0.5f64.powi(self.settings.max_depth.min(60) as i32);
        let join = self.settings.merge_gap / (self.span.1 - self.span.0);
        let mut found = Findings { least: if c0 <= c1 { (c0, 0.0) } else { (c1, 1.0) }, ..Default::default() };
        let mut stack = match seed {
            Some((s, c)) => vec![Piece { sa: s, sb: 1.0, ca: c, cb: c1 }, Piece { sa: 0.0, sb: s, ca: c0, cb: c }],
            None => vec![Piece { sa: 0.0, sb: 1.0, ca: c0, cb: c1 }],
        };
        let granted = self.take_budget(pair, self.settings.max_evaluations);
        let mut budget = granted;
        while let Some(p) = stack.pop() {
            match classify(&p, d, finest) {
                Verdict::Clear => {}
                Verdict::Contact => extend(&mut found.contacts, &p, join),
                Verdict::Unresolved => extend(&mut found.unresolved, &p, join),
                // Stopped: the audit fails at its next sample, so nothing here is reported.
                Verdict::Split if self.stopped() => extend(&mut found.unresolved, &p, join),
                Verdict::Split if budget == 0 => {
                    if granted < self.settings.max_evaluations {
                        self.note_budget_spent();
                    }
                    extend(&mut found.unresolved, &p, join)
                }
                Verdict::Split => {
                    budget -= 1;
                    let sm = 0.5 * (p.sa + p.sb);
                    let cm = self.clearance_at(a, b, sm, pair);
                    if cm < found.least.0 {
                        found.least = (cm, sm);
                    }
                    stack.push(Piece { sa: sm, sb: p.sb, ca: cm, cb: p.cb });
                    stack.push(Piece { sa: p.sa, sb: sm, ca: p.ca, cb: cm });
                }
            }
        }
        self.return_budget(pair, budget);
        found
    }

    /// The deepest point of a contact run by golden-section search (a refinement: the
    /// run's own least evaluated point is kept when it is deeper).
    /// Skipped, the run's least kept, when the search budget cannot pay for it.
    pub fn deepest(&mut self, a: &Config, b: &Config, run: &Run, pair: PairKind) -> (Real, Real) {
        const EVALUATIONS: u64 = 42;
        if !self.pay(pair, EVALUATIONS) {
            return (run.least_at, run.least);
        }
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut x0, mut x3) = (run.sa, run.sb);
        let mut x1 = x3 - g * (x3 - x0);
        let mut x2 = x0 + g * (x3 - x0);
        let mut f1 = self.clearance_at(a, b, x1, pair);
        let mut f2 = self.clearance_at(a, b, x2, pair);
        for _ in 0..EVALUATIONS - 2 {
            if f1 < f2 {
                (x3, x2, f2) = (x2, x1, f1);
                x1 = x3 - g * (x3 - x0);
                f1 = self.clearance_at(a, b, x1, pair);
            } else {
                (x0, x1, f1) = (x1, x2, f2);
                x2 = x0 + g * (x3 - x0);
                f2 = self.clearance_at(a, b, x2, pair);
            }
        }
        let golden = if f1 < f2 { (x1, f1) } else { (x2, f2) };
        if golden.1 < run.least { golden } else { (run.least_at, run.least) }
    }
}

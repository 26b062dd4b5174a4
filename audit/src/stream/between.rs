//! The search between two samples of every pair the displacement certificate does not
//! clear at once, and what it finds into the pairs' audits.

use space_robot::intervals::Interval;
use space_robot::math::Real;

use super::streaming::{Point, StreamingAudit, push_unresolved};
use crate::pairs::PairKind;
use crate::report::{BetweenSampleContact, CoarseSpan};

impl StreamingAudit<'_> {
    /// The search between `prev` and `cur` of every pair not in contact at both; bounds that
    /// do not certify an interval are made exact first.
    pub(super) fn between_all(&mut self, prev: &mut Point, cur: &mut Point) {
        let leap = (cur.cfg.base - prev.cfg.base).norm();
        for i in 0..self.pairs.len() {
            let (c0, c1) = (prev.clear[i], cur.clear[i]);
            if c0 < 0.0 && c1 < 0.0 {
                continue; // the sampled contact spans the interval
            }
            let d = self.au.pair_displacement(&self.body_displacement, &self.base_frame_displacement, self.pairs[i], cur.t - prev.t);
            self.au.stats.intervals += 1;
            let certified = |c0: Real, c1: Real| c0 > 0.0 && c1 > 0.0 && c0 + c1 > d;
            if !certified(c0, c1) {
                let c = (self.exact_at(prev, i), self.exact_at(cur, i));
                self.au.span = (prev.t, cur.t);
                if !certified(c.0, c.1) {
                    if leap > self.settings.max_leap && matches!(self.pairs[i], PairKind::Obstacle { .. }) {
                        self.note_leap(prev.t, cur.t, leap);
                    } else {
                        self.between(prev, cur, i, d);
                    }
                    continue;
                }
            }
            self.au.stats.certified_at_once += 1;
        }
    }

    /// An interval across which the base leaps farther than `max_leap` and an obstacle pair
    /// is not certified at once: a coarse span (once per interval), never searched.
    fn note_leap(&mut self, start: Real, end: Real, leap: Real) {
        if self.coarse.last().is_some_and(|c| c.start == start) {
            return;
        }
        let reason = format!("the base leaps {leap:.3e} m, farther than --limit leap = {} m, past an obstacle", self.settings.max_leap);
        self.coarse.push(CoarseSpan { start, end, reason });
    }

    /// The cast hint, the search and what it found, for pair i over one interval.
    fn between(&mut self, prev: &Point, cur: &Point, i: usize, d: Real) {
        let pair = self.pairs[i];
        let (c0, c1) = (prev.clear[i], cur.clear[i]);
        let hit = if c0 > 0.0 && c1 > 0.0 { self.au.confirmed_cast(&prev.cfg, &cur.cfg, pair) } else { None };
        let found = self.au.search(&prev.cfg, &cur.cfg, (c0, c1), d, pair, hit.map(|(s, c, _)| (s, c)));
        let at = |s: Real| prev.t + s * (cur.t - prev.t);
        let key = 2 * cur.idx + 1;
        self.record(i, found.least.0, at(found.least.1), key);
        let out = &mut self.audits[i];
        if !found.unresolved.is_empty() {
            self.au.stats.unresolved += 1;
        }
        for r in &found.unresolved {
            push_unresolved(&mut out.unresolved, (at(r.sa), at(r.sb), r.least));
        }
        for run in &found.contacts {
            self.found[i].push(Interval { start: at(run.sa), end: at(run.sb) });
            if (run.sa == 0.0 && c0 < 0.0) || (run.sb == 1.0 && c1 < 0.0) {
                continue; // joined to the contact at a sample
            }
            let (s_min, c_min) = self.au.deepest(&prev.cfg, &cur.cfg, run, pair);
            self.au.stats.contacts_found += 1;
            self.record(i, c_min, at(s_min), key);
            self.audits[i].between_samples.push(BetweenSampleContact {
                sample_before: prev.t,
                sample_after: cur.t,
                start: at(run.sa),
                end: at(run.sb),
                min_clearance: c_min,
                min_at: at(s_min),
                cast_time_of_impact: hit.map(|h| prev.t + h.2),
            });
        }
    }
}

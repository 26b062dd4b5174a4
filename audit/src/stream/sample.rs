//! The clearance of every pair at a sample: parry's exact distance where it can change the
//! report, a lower bound where it cannot (see [`StreamingAudit`]).

use space_robot::TrajectoryError;
use space_robot::math::Real;
use space_robot::trajectory::Sample;

use super::least::chain_margin;
use super::streaming::{Point, StreamingAudit};
use crate::error::AuditError;

impl StreamingAudit<'_> {
    /// The clearance of every pair at the sample (exact, or a bound where it cannot change
    /// the report) and their minima.
    pub(super) fn sample_pairs(&mut self, cur: &mut Point, prev: Option<&Point>, s: &Sample) -> Result<(), AuditError> {
        self.au.set_sample(&cur.cfg, s.t);
        if let Some(j) = self.au.kin.points.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
            let what = format!("joint point {}", j + 1);
            return Err(TrajectoryError::NonFiniteGeometry { line: s.line, what }.into());
        }
        cur.clear.clear();
        cur.exact.clear();
        cur.exact.resize(self.pairs.len(), false);
        for i in 0..self.pairs.len() {
            let b = self.bound(cur, prev, i);
            cur.clear.push(b);
            let was_contact = prev.is_some_and(|p| p.clear[i] < 0.0);
            if !(b > 0.0) || was_contact {
                self.exact(cur, i, s)?;
            } else if b <= self.audits[i].min_clearance {
                self.window.wait(i, cur.slot, b);
            }
        }
        for o in 0..self.obstacles.len() {
            // The plot series and a file's clearance column need the exact least clearance,
            // unless the column is the model's own.
            let ours = self.obstacle_columns_ours && s.obstacles[o].clearance.is_some();
            if !ours && (self.record_series || s.obstacles[o].clearance.is_some()) {
                self.least_exact(cur, o, |a, cur, i| a.exact(cur, i, s))?;
            }
        }
        Ok(())
    }

    /// A lower bound on pair i's clearance at `cur`: `prev`'s value less the displacement
    /// bound of the interval when that is enough to skip the sample (positive and above the
    /// pair's least clearance), else the better of it and the shapes' bound.
    fn bound(&self, cur: &Point, prev: Option<&Point>, i: usize) -> Real {
        let chained = prev.map_or(Real::NEG_INFINITY, |p| {
            let (d, turn, moment) = (&self.body_displacement, &self.turn_sum, &self.moment_sum);
            let c = p.clear[i];
            c - self.au.pair_reach(d, turn, moment, self.pairs[i], cur.t - p.t) - chain_margin(c, 2.0 * self.window.scale(cur.slot))
        });
        if chained > 0.0 && chained > self.audits[i].min_clearance {
            return chained;
        }
        self.au.bound(self.pairs[i]).max(chained)
    }

    /// The pairs of obstacle o's bodies.
    fn bodies_of(&self, o: usize) -> std::ops::Range<usize> {
        let n_body = self.model.robot.n + 1;
        o * n_body..(o + 1) * n_body
    }

    /// The least clearance to obstacle o at `p` over its bodies' values: exact, or a positive
    /// lower bound when a bound is the least value.
    pub(super) fn least(&self, p: &Point, o: usize) -> Real {
        p.clear[self.bodies_of(o)].iter().copied().fold(Real::INFINITY, Real::min)
    }

    /// Makes the least clearance to obstacle o at `p` exact with `exact`: its bodies in the
    /// order of their bounds, until a bound is not below the least found. A body queried had a
    /// bound above its pair's least clearance, so no minimum changes.
    fn least_exact(
        &mut self,
        p: &mut Point,
        o: usize,
        mut exact: impl FnMut(&mut Self, &mut Point, usize) -> Result<Real, AuditError>,
    ) -> Result<(), AuditError> {
        let mut order = std::mem::take(&mut self.order);
        order.clear();
        order.extend(self.bodies_of(o).filter(|&i| !p.exact[i]));
        order.sort_by(|&a, &b| p.clear[a].total_cmp(&p.clear[b]));
        let mut least = self.bodies_of(o).filter(|&i| p.exact[i]).map(|i| p.clear[i]).fold(Real::INFINITY, Real::min);
        let mut result = Ok(());
        for &i in &order {
            if p.clear[i] >= least {
                break;
            }
            match exact(self, p, i) {
                Ok(c) => least = least.min(c),
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        self.order = order;
        result
    }

    /// Pair i's exact clearance at the current sample, kept in `cur` and its minimum.
    fn exact(&mut self, cur: &mut Point, i: usize, s: &Sample) -> Result<Real, AuditError> {
        let c = self.au.clearance(self.pairs[i]);
        if !c.is_finite() {
            let what = format!("the clearance {}", self.audits[i].label);
            return Err(TrajectoryError::NonFiniteGeometry { line: s.line, what }.into());
        }
        (cur.clear[i], cur.exact[i]) = (c, true);
        self.record(i, c, s.t, 2 * cur.idx);
        Ok(c)
    }

    /// Pair i's exact clearance at `p`, kept in `p` and its minimum (a value that is not
    /// finite is left out of the minimum, as the search leaves it out).
    pub(super) fn exact_at(&mut self, p: &mut Point, i: usize) -> Real {
        if !p.exact[i] {
            self.au.set_sample(&p.cfg, p.t);
            let c = self.au.clearance(self.pairs[i]);
            (p.clear[i], p.exact[i]) = (c, true);
            self.record(i, c, p.t, 2 * p.idx);
        }
        p.clear[i]
    }

    /// `cur`'s slot in the window (resolved first when full), with the bounds of the
    /// interval from `prev`, which [`Self::between_all`] uses too.
    pub(super) fn open_slot(&mut self, cur: &mut Point, prev: Option<&Point>, s: &Sample) -> Result<(), AuditError> {
        if self.window.is_full() {
            self.resolve_window()?;
        }
        self.au.set_sample(&cur.cfg, cur.t);
        let dt = prev.map_or(0.0, |p| {
            let (d, d_base) = (&mut self.body_displacement, &mut self.base_frame_displacement);
            self.au.displacements(&p.cfg, &cur.cfg, &mut self.turns, d, d_base);
            self.au.turn_sums(&self.turns, &mut self.turn_sum, &mut self.moment_sum);
            cur.t - p.t
        });
        let scale = self.au.scale(&cur.cfg, cur.t);
        let (d, turn, moment) = (&self.body_displacement, &self.turn_sum, &self.moment_sum);
        cur.slot = self.window.open(&self.au.kin, cur.t, s.line, cur.idx, scale, [d, turn, moment], dt);
        Ok(())
    }

    /// `prev`'s clearances into the sampled intervals, now that `cur` is known: a bound next
    /// to a contact at `cur` is made exact first (the contact's end is interpolated from it);
    /// so is the least clearance to an obstacle at both samples when one of its streams
    /// changes sign between them.
    pub(super) fn settle(&mut self, prev: &mut Point, cur: &mut Point) {
        for i in 0..self.pairs.len() {
            if cur.clear[i] < 0.0 {
                self.exact_at(prev, i);
            }
            self.sampled[i].push(prev.t, prev.clear[i]);
        }
        for o in 0..self.obstacles.len() {
            if self.signs(prev, o) != self.signs(cur, o) {
                let at = |a: &mut Self, p: &mut Point, i| Ok(a.exact_at(p, i));
                self.least_exact(prev, o, at).and_then(|()| self.least_exact(cur, o, at)).expect("exact_at does not fail");
            }
            self.push_obstacle(prev, o);
        }
    }

    /// Obstacle o's streams at `p`: exact clearance, false alarm, miss (model.md §7).
    fn streams(&self, p: &Point, o: usize) -> [Real; 3] {
        let (c, pa) = (self.least(p, o), p.pa[o]);
        [c, pa.max(-c), if pa >= 0.0 { c } else { c.max(-pa) }]
    }

    /// Which of obstacle o's streams are negative at `p`: the same for a bound (positive,
    /// below the exact value) as for the exact value.
    fn signs(&self, p: &Point, o: usize) -> [bool; 3] {
        self.streams(p, o).map(|v| v < 0.0)
    }

    /// Obstacle o's streams at `p` into their interval builders.
    pub(super) fn push_obstacle(&mut self, p: &Point, o: usize) {
        let [c, false_alarm, miss] = self.streams(p, o);
        let st = &mut self.obstacles[o];
        st.exact.push(p.t, c);
        st.false_alarms.push(p.t, false_alarm);
        st.misses.push(p.t, miss);
    }
}

//! Collision intervals (model.md §7): maximal stretches where a sampled quantity is below zero,
//! their ends the linearly interpolated zero crossings; stretches separated by a gap
//! shorter than `merge_gap` are merged.
//!
//! ```
//! use space_robot::intervals::negative_intervals;
//! let t = [0.0, 1.0, 2.0, 3.0, 4.0];
//! let d = [1.0, -1.0, -1.0, 1.0, 1.0];
//! let iv = negative_intervals(&t, &d, 0.1);
//! assert_eq!(iv.len(), 1);
//! assert!((iv[0].start - 0.5).abs() < 1e-12 && (iv[0].end - 2.5).abs() < 1e-12);
//! ```

use serde::Serialize;

use crate::math::Real;

/// Default merge gap of model.md §7, s.
pub const MERGE_GAP: Real = 0.1;

/// A closed time interval, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Interval {
    /// Start, s.
    pub start: Real,
    /// End, s.
    pub end: Real,
}

/// Zero crossing of the segment (t0, v0)–(t1, v1).
fn crossing(t0: Real, v0: Real, t1: Real, v1: Real) -> Real {
    if v0 == v1 { t0 } else { t0 + (t1 - t0) * v0 / (v0 - v1) }
}

/// The intervals where `values` (sampled at `times`) is below zero.
pub fn negative_intervals(times: &[Real], values: &[Real], merge_gap: Real) -> Vec<Interval> {
    let mut b = NegativeIntervals::new(merge_gap);
    times.iter().zip(values).for_each(|(&t, &v)| b.push(t, v));
    b.finish()
}

/// [`negative_intervals`] built one sample at a time, in constant memory but for its output.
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
                merge_into(&mut self.out, Interval { start: s, end: crossing(t0, v0, t, v) }, self.merge_gap);
                self.start = None;
            }
            _ => {}
        }
        self.prev = Some((t, v));
    }

    /// The intervals; one still open ends at the last sample.
    pub fn finish(mut self) -> Vec<Interval> {
        if let (Some(s), Some((t, _))) = (self.start, self.prev) {
            merge_into(&mut self.out, Interval { start: s, end: t }, self.merge_gap);
        }
        self.out
    }
}

/// Appends `iv` (starting no earlier than the last interval) to `out`, merged with the
/// last one when the gap between them is shorter than `merge_gap`.
fn merge_into(out: &mut Vec<Interval>, iv: Interval, merge_gap: Real) {
    match out.last_mut() {
        Some(last) if iv.start - last.end < merge_gap => last.end = last.end.max(iv.end),
        _ => out.push(iv),
    }
}

/// Union of two interval sets, merged across gaps shorter than `merge_gap`.
///
/// ```
/// use space_robot::intervals::{Interval, union};
/// let a = [Interval { start: 0.0, end: 1.0 }];
/// let b = [Interval { start: 1.05, end: 2.0 }, Interval { start: 5.0, end: 6.0 }];
/// assert_eq!(union(&a, &b, 0.1), vec![Interval { start: 0.0, end: 2.0 }, Interval { start: 5.0, end: 6.0 }]);
/// ```
pub fn union(a: &[Interval], b: &[Interval], merge_gap: Real) -> Vec<Interval> {
    let mut all: Vec<Interval> = a.iter().chain(b).copied().collect();
    all.sort_by(|x, y| x.start.total_cmp(&y.start));
    let mut out = Vec::with_capacity(all.len());
    all.into_iter().for_each(|iv| merge_into(&mut out, iv, merge_gap));
    out
}

/// Human-readable list, e.g. `12.61–17.08 s`, or `none`.
pub fn describe(iv: &[Interval]) -> String {
    if iv.is_empty() {
        return "none".into();
    }
    iv.iter().map(|i| format!("{:.2}–{:.2} s", i.start, i.end)).collect::<Vec<_>>().join(", ")
}

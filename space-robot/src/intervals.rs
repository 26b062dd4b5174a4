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
    let mut out: Vec<Interval> = Vec::new();
    let mut start: Option<Real> = None;
    for k in 0..times.len() {
        let neg = values[k] < 0.0;
        match (start, neg) {
            (None, true) => start = Some(if k == 0 { times[0] } else { crossing(times[k - 1], values[k - 1], times[k], values[k]) }),
            (Some(s), false) => {
                out.push(Interval { start: s, end: crossing(times[k - 1], values[k - 1], times[k], values[k]) });
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(s), Some(&t_end)) = (start, times.last()) {
        out.push(Interval { start: s, end: t_end });
    }
    let mut merged: Vec<Interval> = Vec::new();
    for iv in out {
        match merged.last_mut() {
            Some(last) if iv.start - last.end < merge_gap => last.end = iv.end,
            _ => merged.push(iv),
        }
    }
    merged
}

/// Human-readable list, e.g. `12.61–17.08 s`, or `none`.
pub fn describe(iv: &[Interval]) -> String {
    if iv.is_empty() {
        return "none".into();
    }
    iv.iter().map(|i| format!("{:.2}–{:.2} s", i.start, i.end)).collect::<Vec<_>>().join(", ")
}

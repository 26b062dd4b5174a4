//! Axis ranges from the data, so that nothing is clipped silently: linear ([`AxisRange`]),
//! logarithmic at most [`LOG_DECADES`] decades deep with the values below drawn on the
//! bottom edge and counted ([`LogAxis`]), and the axes of one panel ([`PanelAxes`]).

use space_robot::math::Real;

/// Most decades a log axis spans below its top.
pub const LOG_DECADES: Real = 16.0;

/// A closed axis interval in data units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisRange {
    /// Lower end.
    pub lo: Real,
    /// Upper end.
    pub hi: Real,
}

impl AxisRange {
    /// The least range holding every finite value of `values` (and zero when `with_zero`);
    /// a single value gets a span of 1e-3 around it, no value gives 0..1.
    ///
    /// ```
    /// use report::plots::AxisRange;
    /// let r = AxisRange::of_values([0.2, 0.85, f64::NAN], true);
    /// assert_eq!((r.lo, r.hi), (0.0, 0.85));
    /// ```
    pub fn of_values(values: impl IntoIterator<Item = Real>, with_zero: bool) -> Self {
        let start = if with_zero { (0.0, 0.0) } else { (Real::INFINITY, Real::NEG_INFINITY) };
        let (lo, hi) = values.into_iter().filter(|v| v.is_finite()).fold(start, |(a, b), v| (a.min(v), b.max(v)));
        if lo > hi {
            Self { lo: 0.0, hi: 1.0 }
        } else if hi - lo < 1e-12 {
            Self { lo: lo - 5e-4, hi: hi + 5e-4 }
        } else {
            Self { lo, hi }
        }
    }

    /// Widened by `below` and `above` times its span at the two ends.
    pub fn padded(self, below: Real, above: Real) -> Self {
        let span = self.hi - self.lo;
        Self { lo: self.lo - below * span, hi: self.hi + above * span }
    }

    /// Whether `v` lies in the range.
    pub fn contains(&self, v: Real) -> bool {
        self.lo <= v && v <= self.hi
    }
}

/// A logarithmic axis from the positive values: a factor of 3 beyond the extremes, at most
/// [`LOG_DECADES`] decades deep. Values below `range.lo` are drawn on the bottom edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogAxis {
    /// The axis's ends.
    pub range: AxisRange,
    /// How many of the values lie below `range.lo` (zeros included).
    pub below: usize,
}

impl LogAxis {
    /// The axis of `values`.
    ///
    /// ```
    /// use report::plots::LogAxis;
    /// let a = LogAxis::of_values([0.0, 1e-4, 1e-2]);
    /// assert!((a.range.lo - 1e-4 / 3.0).abs() < 1e-18 && (a.range.hi - 3e-2).abs() < 1e-15);
    /// assert_eq!(a.below, 1); // the zero
    /// ```
    pub fn of_values(values: impl IntoIterator<Item = Real> + Clone) -> Self {
        let pos = values.clone().into_iter().filter(|v| v.is_finite() && *v > 0.0);
        let (lo, hi) = pos.fold((Real::INFINITY, 0.0), |(a, b): (Real, Real), v| (a.min(v), b.max(v)));
        let (lo, hi) = if hi > 0.0 { (lo / 3.0, hi * 3.0) } else { (1e-3, 1.0) };
        let lo = lo.max(hi * 10.0_f64.powf(-LOG_DECADES));
        let below = values.into_iter().filter(|v| v.is_nan() || *v < lo).count();
        Self { range: AxisRange { lo, hi }, below }
    }

    /// Where `v` is drawn: on the bottom edge when below it.
    pub fn place(&self, v: Real) -> Real {
        if v >= self.range.lo { v } else { self.range.lo }
    }

    /// A visible note when values sit on the bottom edge.
    pub fn note(&self) -> Option<String> {
        (self.below > 0).then(|| {
            let what = if self.below == 1 { "value" } else { "values" };
            format!("▼ {} {what} below {:.0e} drawn on the bottom edge", self.below, self.range.lo)
        })
    }
}

/// The axes of one panel of a stage's plot.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelAxes {
    /// The plot's file stem, e.g. `distances`.
    pub plot: &'static str,
    /// Which panel, e.g. `square: exact clearance`.
    pub panel: String,
    /// The x axis.
    pub x: AxisRange,
    /// The y axis (for a log axis its ends, not their logarithms).
    pub y: AxisRange,
    /// Values drawn on the bottom edge of a log axis (0 for linear axes).
    pub y_below: usize,
}

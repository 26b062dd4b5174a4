//! Integration methods and their settings.

use crate::math::Real;
use crate::run::SimulationError;
use crate::scenario::{ATOL_RANGE, RTOL_RANGE};

/// Integration method and its parameters.
///
/// ```
/// use engine::integrate::Method;
/// assert_eq!(Method::default().label(), "bdf rtol=1e-8 atol=1e-10");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Fixed-step RK4; `dt` in s. Stable only below about 2.8/|λ_max| of the model (the
    /// bond graph's stiffest eigenvalue is about −3.8e5 1/s, so 7e-6 s there).
    Rk4 {
        /// Step, s.
        dt: Real,
    },
    /// Adaptive explicit Tsit5(4).
    Tsit45(Tolerances),
    /// Adaptive variable-order BDF (stiff).
    Bdf(Tolerances),
    /// Adaptive ESDIRK3(4) (stiff).
    Esdirk34(Tolerances),
}

/// Error tolerances of an adaptive method, and the work it may spend for them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance; default 1e-8.
    pub rtol: Real,
    /// Absolute tolerance (state units: m, rad, kg m/s …); default 1e-10.
    pub atol: Real,
    /// Right-hand-side evaluations per simulated second the run may take
    /// ([`crate::scenario::Limits::max_rhs_per_second`], `--limit rhs`); default 2e6.
    pub max_rhs_per_second: u64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self::new(1e-8, 1e-10)
    }
}

impl Tolerances {
    /// `rtol` and `atol` with the default work budget.
    pub const fn new(rtol: Real, atol: Real) -> Self {
        Self { rtol, atol, max_rhs_per_second: crate::scenario::DEFAULT_RHS_PER_SECOND }
    }

    /// These tolerances with the work budget of `limits`.
    pub fn within(self, limits: &crate::scenario::Limits) -> Self {
        Self { max_rhs_per_second: limits.max_rhs_per_second, ..self }
    }
}

impl Default for Method {
    /// BDF at the default tolerances.
    fn default() -> Self {
        Method::Bdf(Tolerances::default())
    }
}

impl Method {
    /// This method with the work budget of `limits` (an adaptive one's `--limit rhs`).
    pub fn within(self, limits: &crate::scenario::Limits) -> Self {
        match self {
            Method::Rk4 { dt } => Method::Rk4 { dt },
            Method::Tsit45(t) => Method::Tsit45(t.within(limits)),
            Method::Bdf(t) => Method::Bdf(t.within(limits)),
            Method::Esdirk34(t) => Method::Esdirk34(t.within(limits)),
        }
    }

    /// Short label, e.g. `bdf rtol=1e-8 atol=1e-10`.
    pub fn label(&self) -> String {
        match self {
            Method::Rk4 { dt } => format!("rk4 dt={}", sci(*dt)),
            Method::Tsit45(t) => format!("tsit45 rtol={} atol={}", sci(t.rtol), sci(t.atol)),
            Method::Bdf(t) => format!("bdf rtol={} atol={}", sci(t.rtol), sci(t.atol)),
            Method::Esdirk34(t) => format!("esdirk34 rtol={} atol={}", sci(t.rtol), sci(t.atol)),
        }
    }

    /// Refuses settings that cannot work with rows every `sample_interval` s, or tolerances
    /// outside [`RTOL_RANGE`] and [`ATOL_RANGE`] (why: there).
    pub fn check(&self, sample_interval: Real) -> Result<(), SimulationError> {
        let bad = |key: &str, v: Real, reason: &str| SimulationError::BadSetting {
            key: key.into(),
            value: if v.abs() >= 1e6 || (v != 0.0 && v.abs() < 1e-4) { sci(v) } else { v.to_string() },
            reason: reason.into(),
        };
        match *self {
            Method::Rk4 { dt } if !(dt > 0.0 && dt.is_finite()) => Err(bad("--dt", dt, "must be > 0")),
            Method::Rk4 { dt } if dt > sample_interval => Err(bad("--dt", dt, "must not exceed sample_interval")),
            Method::Tsit45(t) | Method::Bdf(t) | Method::Esdirk34(t) => {
                let range = |key: &str, v: Real, (lo, hi): (Real, Real), why: &str| {
                    if v >= lo && v <= hi { Ok(()) } else { Err(bad(key, v, &format!("must lie in [{}, {}] ({why})", sci(lo), sci(hi)))) }
                };
                range("--rtol", t.rtol, RTOL_RANGE, "tighter promises more than f64 steps deliver; looser cannot meet model.md §7")?;
                range("--atol", t.atol, ATOL_RANGE, "tighter promises more than f64 delivers; looser exceeds model.md §7 per step")
            }
            Method::Rk4 { .. } => Ok(()),
        }
    }
}

/// `v` in scientific notation to 10 significant digits, trailing zeros dropped: 1e-13
/// rather than 9.999999999999999e-14.
///
/// ```
/// assert_eq!(engine::integrate::sci(9.999999999999999e-14), "1e-13");
/// ```
pub fn sci(v: Real) -> String {
    let s = format!("{v:.9e}");
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
        None => s,
    }
}

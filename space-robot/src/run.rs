//! What a simulation run returns, whichever model ran it, and how it can fail.

use crate::trajectory::Trajectory;

/// Work counters of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, schemars::JsonSchema)]
pub struct RunStats {
    /// Accepted integrator steps (Rapier: physics steps).
    pub steps: u64,
    /// Right-hand-side evaluations (Rapier: 0, it has none).
    pub rhs_evals: u64,
    /// Jacobian evaluations (stiff methods only).
    pub jacobian_evals: u64,
    /// Rejected steps (adaptive methods only).
    pub rejected_steps: u64,
    /// Wall-clock time of the whole run, s.
    pub wall_time: f64,
    /// Part of `wall_time` spent on the output rows (kinematics, pseudo-distances, exact
    /// clearances, momenta) that the integration did not hide: recording the samples, and
    /// waiting for the rows after the last step (they are built on other cores during the
    /// run), s; the rest is the integration itself.
    pub output_time: f64,
}

/// A finished run: the sampled trajectory and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// One row per sample.
    pub trajectory: Trajectory,
    /// Work counters.
    pub stats: RunStats,
    /// Human-readable name of the method, e.g. `bdf rtol=1e-8 atol=1e-10`.
    pub method: String,
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The state became non-finite or the solver failed (its step size collapsed, its
    /// Newton iterations failed).
    #[error("diverged at t = {t:.6} s in {variable}: {reason}{}", cause_text(.cause))]
    Diverged {
        /// Time of the last good state, s.
        t: f64,
        /// The state variable that went bad, or `the integrator`.
        variable: String,
        /// What happened.
        reason: String,
        /// The physical cause the run is blamed on (the scenario's fastest time scale, by
        /// key and value, and what to try), when the model knows it.
        cause: Option<Box<str>>,
    },
    /// An adaptive run used up its budget of right-hand-side evaluations (`--limit rhs`).
    #[error(
        "stopped at t = {t:.6} s: {method} took {evaluations} right-hand-side evaluations, over the budget of {per_second} per simulated second (--limit rhs={per_second}, with one second's allowance){}",
        cause_text(.cause)
    )]
    OverBudget {
        /// Time reached, s.
        t: f64,
        /// The method's label.
        method: String,
        /// Evaluations so far.
        evaluations: u64,
        /// The budget per simulated second.
        per_second: u64,
        /// As in [`SimulationError::Diverged`].
        cause: Option<Box<str>>,
    },
    /// A setting that cannot work, e.g. a step that does not divide the sample interval.
    #[error("{key} = {value}: {reason}")]
    BadSetting {
        /// The option, e.g. `--dt`.
        key: String,
        /// Its value.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// The run's sample buffers cannot be allocated (a raised `--limit samples`). A runtime
    /// failure.
    #[error(transparent)]
    OutOfMemory(#[from] crate::memory::OutOfMemory),
}

/// The [`crate::memory::OutOfMemory`] of a run's buffers of `count` samples.
pub fn samples_buffer<T>(count: usize) -> Result<Vec<T>, SimulationError> {
    Ok(crate::memory::vec_with_capacity(count, || format!("the run's {count} samples (duration / sample_interval + 1)"))?)
}

fn cause_text(cause: &Option<Box<str>>) -> String {
    cause.as_ref().map_or(String::new(), |c| format!("; {c}"))
}

impl SimulationError {
    /// The same error with its physical cause, for a run that diverged or went over budget.
    pub fn with_cause(mut self, text: String) -> Self {
        match &mut self {
            Self::Diverged { cause, .. } | Self::OverBudget { cause, .. } => *cause = Some(text.into()),
            Self::BadSetting { .. } | Self::OutOfMemory(_) => {}
        }
        self
    }

    /// A stage with `schedule = "auto"` handed to a model before it was planned.
    pub fn unplanned(stage: &str) -> Self {
        Self::BadSetting {
            key: "--stage".into(),
            value: stage.into(),
            reason: "has schedule = \"auto\": plan it first (xcheck plan)".into(),
        }
    }
}

/// Speed (m/s) or rate (rad/s) past which a run counts as blown up: the paper's arm moves
/// at centimetres per second, so this is far outside any meaningful motion.
pub const MAX_RATE: f64 = 1e3;
/// Distance (m) or angle (rad) past which a run counts as blown up.
pub const MAX_EXTENT: f64 = 1e4;

/// Fails when `value` is not finite or exceeds `bound` in magnitude, naming the variable.
pub fn check_value(t: f64, variable: impl FnOnce() -> String, value: f64, bound: f64) -> Result<(), SimulationError> {
    if value.is_finite() && value.abs() <= bound {
        return Ok(());
    }
    let reason =
        if value.is_finite() { format!("reached {value:e}, beyond the blow-up bound {bound:e}") } else { format!("became {value}") };
    Err(SimulationError::Diverged { t, variable: variable(), reason, cause: None })
}

/// Reports progress of a long run: called with the simulated time reached, s.
pub trait Progress: Sync {
    /// The run has reached time `t`.
    fn advance(&self, t: f64);
}

/// No progress report.
pub struct NoProgress;

impl Progress for NoProgress {
    fn advance(&self, _t: f64) {}
}

impl<F: Fn(f64) + Sync> Progress for F {
    fn advance(&self, t: f64) {
        self(t)
    }
}

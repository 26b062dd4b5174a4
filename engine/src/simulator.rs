//! The seam through which the harness runs any model: a model is a [`Simulator`], holding
//! its own settings, that runs one stage of a scenario. Adding a model to `xcheck compare` is
//! one file implementing this trait and one registration in the judge's registry; a model that
//! can plan says so with [`Simulator::planner`].
//!
//! ```
//! use engine::prelude::*;
//!
//! /// A model that always refuses (a real one simulates).
//! struct Refuses;
//! impl Simulator for Refuses {
//!     fn id(&self) -> String { "refuses".into() }
//!     fn method(&self) -> String { "none".into() }
//!     fn tolerances(&self) -> AgreementTolerances { AgreementTolerances::default() }
//!     fn run(&self, _: &Scenario, stage: &StageParams, _: &dyn Progress) -> Result<RunOutput, SimulationError> {
//!         Err(SimulationError::unplanned(&stage.name))
//!     }
//! }
//! assert_eq!(Refuses.id(), "refuses");
//! ```

use crate::Scenario;
use crate::math::Real;
use crate::planner::Planner;
use crate::run::{Progress, RunOutput, SimulationError};
use crate::scenario::StageParams;

/// How closely a model is expected to follow any other model, and how well it conserves
/// momentum. A pair of models is judged with the looser of its two models' values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct AgreementTolerances {
    /// Tip position, m; default 1e-3.
    pub tip: Real,
    /// Each joint angle, degrees; default 0.1.
    pub joint_angle_deg: Real,
    /// Max |total linear momentum| of this model's runs, kg m/s; default 1e-6.
    pub momentum: Real,
    /// Max |angular momentum about the system CM|, kg m²/s; default 1e-6.
    pub angular_momentum: Real,
}

impl Default for AgreementTolerances {
    fn default() -> Self {
        Self { tip: 1e-3, joint_angle_deg: 0.1, momentum: 1e-6, angular_momentum: 1e-6 }
    }
}

impl AgreementTolerances {
    /// The looser of two models' tip and joint tolerances.
    pub fn looser(&self, other: &Self) -> Self {
        Self {
            tip: self.tip.max(other.tip),
            joint_angle_deg: self.joint_angle_deg.max(other.joint_angle_deg),
            momentum: self.momentum.max(other.momentum),
            angular_momentum: self.angular_momentum.max(other.angular_momentum),
        }
    }
}

/// A model with its settings, able to run a stage.
pub trait Simulator: Send + Sync {
    /// A short unique identity, e.g. `rigid`: names the model's CSV, its column in the
    /// report and the `--models` entry.
    fn id(&self) -> String;
    /// The method and its settings, e.g. `bdf rtol=1e-8 atol=1e-10`.
    fn method(&self) -> String;
    /// How closely this model is expected to agree with others, and conserve momentum.
    fn tolerances(&self) -> AgreementTolerances;
    /// Runs `stage` of `scenario` from the initial state to the scenario's duration.
    /// `progress` receives the simulated time reached.
    fn run(&self, scenario: &Scenario, stage: &StageParams, progress: &dyn Progress) -> Result<RunOutput, SimulationError>;
    /// Its look-ahead runs for planning automatic stages of `scenario`, when it can plan
    /// (an ODE model of the shared driver); `None` (the default) when it cannot.
    fn planner(&self, _scenario: &Scenario) -> Option<Box<dyn Planner>> {
        None
    }
}

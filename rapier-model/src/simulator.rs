//! The Rapier model as a [`Simulator`] for the harness.

use space_robot::run::{Progress, RunOutput, SimulationError};
use space_robot::scenario::StageParams;
use space_robot::simulator::{AgreementTolerances, Simulator};
use space_robot::{Model, Scenario};

use crate::simulate::{RapierModel, StepSettings, simulate};

/// The Rapier model with its step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RapierSimulator {
    /// Time step, s; `None` (default): [`StepSettings::for_stage`] of each stage.
    pub dt: Option<f64>,
    /// Solver substeps; default 1.
    pub substeps: Option<usize>,
    /// Most solver steps of one run; default 5e7.
    pub max_steps: Option<u64>,
}

impl RapierSimulator {
    /// The step settings for `stage` of `m`.
    pub fn settings(&self, m: &Model, stage: &StageParams) -> StepSettings {
        let mut s = StepSettings::for_stage(m, &stage.pairs(m.robot.n));
        if let Some(dt) = self.dt {
            s.dt = dt;
        }
        s.substeps = self.substeps.unwrap_or(s.substeps);
        s.max_steps = self.max_steps.unwrap_or(s.max_steps);
        s
    }
}

impl Simulator for RapierSimulator {
    fn id(&self) -> String {
        "rapier".into()
    }
    fn method(&self) -> String {
        match self.dt {
            Some(dt) => format!("rapier dt={dt:e} substeps={}", self.substeps.unwrap_or(1)),
            None => format!("rapier dt=derived substeps={}", self.substeps.unwrap_or(1)),
        }
    }
    /// Model.md §7: 1 mm, 0.1°; momentum 1e-3 (first order in the step).
    fn tolerances(&self) -> AgreementTolerances {
        AgreementTolerances { momentum: 1e-3, angular_momentum: 1e-3, ..AgreementTolerances::default() }
    }
    fn run(&self, scenario: &Scenario, stage: &StageParams, progress: &dyn Progress) -> Result<RunOutput, SimulationError> {
        let rm = RapierModel::new(scenario);
        let settings = self.settings(&rm.model, stage);
        simulate(&rm, stage, settings, progress)
    }
}

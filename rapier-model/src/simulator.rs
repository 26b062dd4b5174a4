//! The Rapier model as a [`Simulator`] for the harness.

use engine::simulator::{AgreementTolerances, Simulator};
use space_robot::run::{Progress, RunOutput, SimulationError};
use space_robot::scenario::StageParams;
use space_robot::{Model, Scenario};

use crate::simulate::{MAX_DEFAULT_STEP, RapierModel, STABILITY_MARGIN, StepSettings, simulate};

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
        simulate(&rm, stage, settings, progress).map_err(|e| self.blame_default_step(e, &rm.model, settings.dt))
    }
}

impl RapierSimulator {
    /// A step refused that no `--dt` gave is the scenario's: the default step
    /// ([`StepSettings::for_stage`]) is set by `tip_pid.kd` (the stability limit) when it is
    /// under [`MAX_DEFAULT_STEP`]; at 1 ms, the work over the `steps` limit is the stage's
    /// `duration`.
    fn blame_default_step(&self, e: SimulationError, m: &Model, dt: f64) -> SimulationError {
        match e {
            SimulationError::BadSetting { key, value, reason } if key == "--dt" && self.dt.is_none() => {
                let (key, v, reason) = if dt < MAX_DEFAULT_STEP {
                    let why = format!("{STABILITY_MARGIN} × the stability limit 2 m_eff/K_D");
                    ("tip_pid.kd", m.controller.pid.kd, format!("sets Rapier's default step to {value} s ({why}), which {reason}"))
                } else {
                    ("duration", m.scenario.duration, format!("at Rapier's default step of {value} s (its longest), {reason}"))
                };
                SimulationError::BadSetting { key: key.into(), value: space_robot::error::short_number(v), reason }
            }
            e => e,
        }
    }
}

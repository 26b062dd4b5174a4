//! The rigid model as a [`Simulator`] for the harness: the reference of `xcheck compare`.

use engine::integrate::{Method, simulate};
use engine::planner::{OdePlanner, Planner};
use engine::simulator::{AgreementTolerances, Simulator};
use space_robot::Scenario;
use space_robot::run::{Progress, RunOutput, SimulationError};
use space_robot::scenario::StageParams;

use crate::dynamics::RigidModel;

/// The rigid model integrated with `method`.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidSimulator {
    /// Integrator and tolerances; default BDF at rtol 1e-8, atol 1e-10.
    pub method: Method,
    /// The id in reports; default `rigid`. Another id lets two rigid runs at different
    /// settings be compared with each other.
    pub id: String,
}

impl Default for RigidSimulator {
    fn default() -> Self {
        Self { method: Method::default(), id: "rigid".into() }
    }
}

impl Simulator for RigidSimulator {
    fn id(&self) -> String {
        self.id.clone()
    }
    fn method(&self) -> String {
        self.method.label()
    }
    /// Model.md §7: against another rigid solution 1e-5 m and 1e-3°; momentum 1e-9 (it is
    /// conserved to round-off, about 1e-15).
    fn tolerances(&self) -> AgreementTolerances {
        AgreementTolerances { tip: 1e-5, joint_angle_deg: 1e-3, momentum: 1e-9, angular_momentum: 1e-9 }
    }
    fn run(&self, scenario: &Scenario, stage: &StageParams, progress: &dyn Progress) -> Result<RunOutput, SimulationError> {
        simulate(&RigidModel::new(scenario), stage, self.method, progress)
    }
    fn planner(&self, scenario: &Scenario) -> Option<Box<dyn Planner>> {
        Some(Box::new(OdePlanner { model: RigidModel::new(scenario), method: self.method }))
    }
}

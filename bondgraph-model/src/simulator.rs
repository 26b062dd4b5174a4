//! The bond graph as a [`Simulator`] for the harness.

use engine::planner::{OdePlanner, Planner};
use engine::simulator::{AgreementTolerances, Simulator};
use space_robot::Scenario;
use space_robot::run::{Progress, RunOutput, SimulationError};
use space_robot::scenario::StageParams;

use crate::equations::BondGraphModel;
use crate::integrate::{Method, simulate};

/// The bond-graph model integrated with `method`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BondGraphSimulator {
    /// Integrator and tolerances; default BDF at rtol 1e-8, atol 1e-10.
    pub method: Method,
}

impl Simulator for BondGraphSimulator {
    fn id(&self) -> String {
        "bondgraph".into()
    }
    fn method(&self) -> String {
        self.method.label()
    }
    /// Model.md §7: 1 mm, 0.1°; momentum 1e-6 (the pads conserve it exactly, the integrator
    /// to its tolerance).
    fn tolerances(&self) -> AgreementTolerances {
        AgreementTolerances::default()
    }
    fn run(&self, scenario: &Scenario, stage: &StageParams, progress: &dyn Progress) -> Result<RunOutput, SimulationError> {
        simulate(&BondGraphModel::new(scenario), stage, self.method, progress)
    }
    fn planner(&self, scenario: &Scenario) -> Option<Box<dyn Planner>> {
        Some(Box::new(OdePlanner { model: BondGraphModel::new(scenario), method: self.method }))
    }
}

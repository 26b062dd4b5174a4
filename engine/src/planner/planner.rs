//! The planner as an object: any model that can plan (an ODE model of the shared driver)
//! offers a [`Planner`] through [`crate::simulator::Simulator::planner`], so every command
//! plans with whichever registered model it is told to, without knowing its type.

use crate::Model;
use crate::integrate::{Method, OdeModel};
use crate::run::{Progress, SimulationError};
use crate::scenario::StrategyParams;
use crate::trajectory::Trajectory;

use super::{Plan, PlanError, plan, run_plan};

/// Plans automatic stages with one model's look-ahead runs.
pub trait Planner: Sync {
    /// The read-only model it plans for.
    fn model(&self) -> &Model;
    /// Plans stage `name` with `strategy` ([`plan`]).
    fn plan(&self, name: &str, strategy: &StrategyParams, progress: &dyn Progress) -> Result<Plan, PlanError>;
    /// Runs `plan`'s schedule over the whole stage ([`run_plan`]).
    fn run_plan(&self, plan: &Plan) -> Result<Trajectory, SimulationError>;
}

/// An ODE model and the method its look-aheads are integrated with, as a [`Planner`].
pub struct OdePlanner<M> {
    /// The model.
    pub model: M,
    /// The integrator of its look-aheads and of the plan's run.
    pub method: Method,
}

impl<M: OdeModel + Sync> Planner for OdePlanner<M> {
    fn model(&self) -> &Model {
        self.model.model()
    }
    fn plan(&self, name: &str, strategy: &StrategyParams, progress: &dyn Progress) -> Result<Plan, PlanError> {
        plan(&self.model, name, strategy, self.method, progress)
    }
    fn run_plan(&self, plan: &Plan) -> Result<Trajectory, SimulationError> {
        run_plan(&self.model, plan, self.method)
    }
}

//! What runs a stage on the contract (`space-robot`): the run driver of every ODE model and
//! its integrators ([`integrate`]: `OdeModel`, RK4, diffsol's BDF, ESDIRK34 and Tsit45, the
//! models' own Newton systems), the planner of automatic stages on any ODE model
//! ([`planner`]), and the seam every model is run through ([`simulator::Simulator`]). The
//! audit and the exporter, which only read runs, build without it.

pub mod integrate;
pub mod planner;
pub mod simulator;

// The contract's modules under the names the engines use for them.
pub(crate) use space_robot::{
    Classify, ExitClass, Model, Scenario, control, intervals, math, model, obstacles, robot, run, scenario, trajectory,
};

/// What writing a model needs, in one import: `use engine::prelude::*;`.
pub mod prelude {
    pub use crate::integrate::{Method, OdeModel};
    pub use crate::planner::{OdePlanner, Planner};
    pub use crate::simulator::{AgreementTolerances, Simulator};
    pub use space_robot::math::{Real, Vec2};
    pub use space_robot::run::{NoProgress, Progress, RunOutput, SimulationError};
    pub use space_robot::scenario::StageParams;
    pub use space_robot::{Classify, ExitClass, Limits, Model, Scenario};
}

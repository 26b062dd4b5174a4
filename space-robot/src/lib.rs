//! What every model uses identically (model.md §1–§5, §9–§10): the scenario, the robot's
//! kinematics, the reference path, the controller and schedules, pseudo-distances, the exact
//! shapes and clearances, momenta, the trajectory CSV, and the one writer of every output file.
//!
//! Layers, each using only those above it: [`math`]; [`scenario`] (types and limits);
//! [`robot`], [`control`], [`obstacles`] (read-only models and their workspaces); loading and
//! validating a scenario; [`model::Model`] (everything for one scenario, the CSV row sampler);
//! [`integrate`], [`planner`], [`simulator`] (running a stage).
//!
//! Read-only data ([`model::Model`], [`robot::Robot`], [`control::Controller`], …) is built
//! once; mutable workspaces ([`robot::Kinematics`]) are allocated once and overwritten.

pub mod control;
pub mod error;
mod exit_class;
pub mod float_text;
pub mod glam_adapter;
pub mod integrate;
pub mod intervals;
mod load;
pub mod math;
pub mod memory;
pub mod model;
pub mod obstacles;
mod output;
pub mod planner;
pub mod provenance;
pub mod robot;
pub mod run;
pub mod scenario;
mod scenario_links;
pub mod simulator;
pub mod summary;
pub mod trajectory;
mod validate;

pub use error::{ScenarioError, TrajectoryError};
pub use exit_class::{Classify, ExitClass};
pub use model::Model;
pub use output::{
    OutputError, OutputSet, Owned, PartSink, PathRole, TEMP_PREFIX, check_folder, check_paths, check_target, exit_removing_temps,
    file_name_part, write_file,
};
pub use scenario::{Limits, Scenario};
pub use validate::check_duration;

/// What writing a model needs, in one import: `use space_robot::prelude::*;`.
pub mod prelude {
    pub use crate::integrate::{Method, OdeModel};
    pub use crate::math::{Real, Vec2};
    pub use crate::planner::{OdePlanner, Planner};
    pub use crate::run::{NoProgress, Progress, RunOutput, SimulationError};
    pub use crate::scenario::StageParams;
    pub use crate::simulator::{AgreementTolerances, Simulator};
    pub use crate::{Classify, ExitClass, Limits, Model, Scenario};
}

//! What every model uses identically (model.md §1–§5, §9–§10): the scenario, the robot's
//! kinematics, the reference path, the controller and schedules, pseudo-distances, the exact
//! shapes and clearances, momenta, the trajectory CSV, and the one writer of every output file.
//!
//! Layers, each using only those above it: [`math`]; [`scenario`] (types and limits);
//! [`robot`], [`control`], [`obstacles`] (read-only models and their workspaces); loading and
//! validating a scenario; [`model::Model`] (everything for one scenario, the CSV row sampler);
//! the run's results and errors ([`run`]), the trajectory CSV ([`trajectory`]) and the one
//! writer of every output file. Running a stage (the integrators, the planner, the
//! `Simulator` seam) is the `engine` crate's, so that what reads a run (the audit, the
//! exporter) builds without it.
//!
//! Read-only data ([`model::Model`], [`robot::Robot`], [`control::Controller`], …) is built
//! once; mutable workspaces ([`robot::Kinematics`]) are allocated once and overwritten.

pub mod control;
pub mod error;
mod exit_class;
pub mod float_text;
pub mod glam_adapter;
pub mod intervals;
mod load;
pub mod math;
pub mod memory;
pub mod model;
pub mod obstacles;
mod output;
pub mod provenance;
pub mod robot;
pub mod run;
pub mod scenario;
mod scenario_links;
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

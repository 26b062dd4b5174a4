//! What both models must use identically (model.md §1–§5, §9–§10): the scenario, the robot's
//! kinematics, the reference path, the controller and schedules, pseudo-distances, the exact
//! shapes and clearances, momenta, the trajectory CSV, and the one writer of every output file.
//!
//! Read-only data ([`model::Model`], [`robot::Robot`], [`controller::Controller`], …) is built
//! once; mutable workspaces ([`kinematics::Kinematics`]) are allocated once and overwritten.

pub mod clearance;
pub mod controller;
pub mod error;
pub mod glam_adapter;
pub mod inertia;
pub mod integrate;
pub mod intervals;
pub mod kinematics;
pub mod limits;
pub mod math;
pub mod model;
pub mod momentum;
pub mod obstacle;
mod output;
pub mod planner;
pub mod provenance;
pub mod pseudo_distance;
pub mod reference;
pub mod robot;
pub mod run;
pub mod scenario;
pub mod schedule;
pub mod simulator;
pub mod summary;
pub mod trajectory;
pub mod trajectory_read;
mod validate;

pub use error::{ScenarioError, TrajectoryError};
pub use limits::Limits;
pub use model::Model;
pub use output::{OutputError, OutputSet, TEMP_PREFIX, check_target, exit_removing_temps, write_file};
pub use scenario::Scenario;

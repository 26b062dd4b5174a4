//! The robot of model.md §6 as a rapier2d-f64 reduced-coordinate multibody: free base as root,
//! revolute joints, locks held by Rapier's implicit joint springs, the active pair driven by
//! torque pairs from the shared controller, exact parry shapes as (sensor) colliders.

pub mod simulate;
mod simulator;
pub mod world;

pub use simulate::{RapierModel, STABILITY_MARGIN, StepSettings, simulate, stability_limit};
pub use simulator::RapierSimulator;
pub use world::RobotWorld;

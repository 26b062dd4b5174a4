//! The scenario file of model.md §9: its serde types and built-in scenarios ([`Scenario`]),
//! and the budgets and magnitude bounds every accepted value stays within ([`Limits`]).
//! Reading and validating a file is [`Scenario::from_file`] (in `load.rs`, above the robot).

mod limits;
mod params;

pub use limits::*;
pub use params::*;

//! What drives the robot, identically in every model: the reference tip path ([`Bezier3`]),
//! the tip PID and the PD locks ([`Controller`]), and which joints are driven when
//! ([`Schedule`], [`JointModes`]).

mod controller;
mod reference;
mod schedule;

pub use controller::{ControlOutput, Controller, Measured};
pub use reference::Bezier3;
pub use schedule::{JointModes, Schedule, sorted};

//! The robot itself: its read-only geometry and inertia ([`Robot`]), forward kinematics and
//! the tip Jacobian in a reusable workspace ([`Kinematics`]), the rigid mass matrix and the
//! conserved momenta.

mod geometry;
mod inertia;
mod kinematics;
mod momentum;

pub use geometry::Robot;
pub use inertia::{joint_index, mass_matrix, tip_effective_mass, tip_effective_mass_in};
pub use kinematics::{Kinematics, TwoJointArm};
pub use momentum::{BodyMotion, SystemMomentum};

//! The free-floating robot as rigid bodies in reduced coordinates, as SPART or SpaceDyn
//! compute it: base x, y (CM), φ and the joint angles θ₁..θₙ; no pads, no gravity.
//!
//! * [`dynamics`]: mass matrix by the composite-rigid-body algorithm, bias forces by the
//!   recursive Newton–Euler algorithm, both written out with planar spatial vectors in
//!   world axes; generalised forces are the shared controller's joint torques minus the
//!   joint damping b θ̇, the base unactuated.
//! * [`state`]: the state holds the base's momenta (total linear momentum and angular
//!   momentum about the origin) instead of its rates. No external force or moment acts, so
//!   their rates are exactly zero and momentum is conserved to round-off, not to tolerance.
//! * The model is an [`space_robot::integrate::OdeModel`]: it runs on the shared driver
//!   (BDF by default, RK4, Tsit45, ESDIRK34) and plans with [`space_robot::planner`].
//!
//! ```
//! use space_robot::{Scenario, run::NoProgress, integrate::{Method, simulate}};
//! let mut s = Scenario::paper();
//! s.duration = 0.1;
//! let m = rigid_model::RigidModel::new(&s);
//! let out = simulate(&m, &s.stages[0], Method::default(), &NoProgress).unwrap();
//! assert_eq!(out.trajectory.rows.len(), 11);
//! ```

pub mod dynamics;
mod integrate;
pub mod reference;
pub mod state;

pub use dynamics::{RigidModel, Workspace};
pub use state::Layout;

//! The run driver shared by every ODE model ([`OdeModel`]): integrators behind one
//! interface, every schedule switch landed on a step boundary, a row every
//! `sample_interval`.
//!
//! * [`Method::Rk4`]: classical fixed-step Runge–Kutta (ours); steps are shortened to land on
//!   sample and switch times exactly.
//! * [`Method::Tsit45`]: diffsol's adaptive explicit Tsitouras 5(4) pair.
//! * [`Method::Bdf`] (default) and [`Method::Esdirk34`]: diffsol's adaptive stiff methods with
//!   an LU of the Newton matrix (nalgebra's dense one on small states, ours on faer from 64
//!   states: `partial_pivot_lu.rs` dense, `supernodal_lu.rs` sparse); the Jacobian is built by
//!   diffsol from our Jacobian–vector products, which are forward differences of the
//!   right-hand side.
//!
//! Samples between steps of the adaptive methods come from each method's own interpolant.
//! At a switch the controller's locks change discontinuously: the solver stops exactly there
//! and restarts from the same state (BDF at order 1). After every step the model checks its
//! state ([`OdeModel::check_state`]) and a blow-up names the entry.

mod diffsol_run;
mod driver;
#[cfg(test)]
mod matrix_op;
mod method;
mod ode_model;
mod partial_pivot_lu;
mod recorder;
mod rk4;
mod supernodal_lu;

pub use diffsol_run::SPARSE_FROM;
pub use driver::{locked_joint_deflection, simulate, simulate_span};
pub use method::{Method, Tolerances, sci};
pub use ode_model::{InitialCondition, OdeModel};

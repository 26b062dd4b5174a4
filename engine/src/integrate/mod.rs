//! The run driver shared by every ODE model ([`OdeModel`]): integrators behind one
//! interface, every schedule switch landed on a step boundary, a row every
//! `sample_interval`.
//!
//! * [`Method::Rk4`]: classical fixed-step Runge–Kutta (ours); steps are shortened to land on
//!   sample and switch times exactly.
//! * [`Method::Tsit45`]: diffsol's adaptive explicit Tsitouras 5(4) pair.
//! * [`Method::Bdf`] (default) and [`Method::Esdirk34`]: diffsol's adaptive stiff methods.
//!   Their Newton systems are solved by the model's own [`NewtonSystem`] when it has one
//!   (the built-in models from [`NEWTON_SYSTEM_FROM_LINKS`] links), in O(n) (`structured_newton.rs`; the rigid model's articulated-body solve, the bond graph's
//!   sparse-plus-rank-4 split of `low_rank_newton.rs`). Otherwise by an LU (nalgebra's, or
//!   faer's partial-pivoting one from 64 states, `partial_pivot_lu.rs`) of the Jacobian
//!   diffsol builds from our forward-difference Jacobian–vector products.
//!
//! Samples between steps of the adaptive methods come from each method's own interpolant.
//! At a switch the controller's locks change discontinuously: the solver stops exactly there
//! and restarts from the same state (BDF at order 1). After every step the model checks its
//! state ([`OdeModel::check_state`]) and a blow-up names the entry. An adaptive run stops
//! when it exceeds its budget of right-hand-side evaluations per simulated second
//! ([`Tolerances::max_rhs_per_second`], `--limit rhs`); a run that diverges or goes over budget is blamed
//! on the scenario's fastest time scale ([`OdeModel::time_scales`], `stiffness.rs`), by key.

mod diffsol_run;
mod driver;
mod low_rank_newton;
#[cfg(test)]
mod matrix_op;
mod method;
mod ode_model;
mod partial_pivot_lu;
mod recorder;
mod rk4;
mod stiffness;
mod structured_newton;

pub use diffsol_run::NEWTON_SYSTEM_FROM_LINKS;
pub use driver::{locked_joint_deflection, simulate, simulate_span};
pub use low_rank_newton::{LowRankNewton, MAX_SIGNALS, SplitJacobian};
pub use method::{Method, Tolerances, sci};
pub use ode_model::{InitialCondition, OdeModel};
pub use stiffness::{TimeScale, controller_time_scales, fastest, pad_time_scales};
pub use structured_newton::NewtonSystem;

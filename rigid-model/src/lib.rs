//! The free-floating robot as rigid bodies in reduced coordinates, as SPART or SpaceDyn
//! compute it: base x, y (CM), φ and the joint angles θ₁..θₙ; no pads, no gravity.
//!
//! * [`dynamics`]: the accelerations by the articulated-body algorithm, O(n), written out
//!   with planar spatial vectors in world axes (the composite-rigid-body mass matrix with
//!   Newton–Euler bias is kept as the O(n³) check the tests hold it to); generalised forces are the shared controller's joint torques minus the
//!   joint damping b θ̇, the base unactuated.
//! * [`state`]: the state holds the base's momenta (total linear momentum and angular
//!   momentum about the origin) instead of its rates. No external force or moment acts, so
//!   their rates are exactly zero and momentum is conserved to round-off, not to tolerance.
//! * [`RigidModel::mass_matrix_at`] and [`RigidModel::free_accelerations`]
//!   (`free_dynamics.rs`): M(q) and q̈ for given torques at a given state, no controller, for
//!   an outside engine's check of the exported robot (docs/model.md §11).
//! * The model is an [`engine::integrate::OdeModel`]: it runs on the shared driver
//!   (BDF by default, RK4, Tsit45, ESDIRK34) and plans with [`engine::planner`].
//!
//! Integrator: BDF at the bond graph's rtol 1e-8 / atol 1e-10. The lock servos make the
//! model stiff (K_d M⁻¹ reaches about 4e5 1/s, so RK4 needs dt < 7e-6 s and blows up at
//! 1e-5 s); at these tolerances BDF agrees with RK4 at 5e-6 s to 2e-9 m at the tip and
//! runs a 60 s stage in about 600 steps, so the reference error sits far below the 1e-5 m
//! differences it is used to measure.
//!
//! ```
//! use engine::integrate::{Method, simulate};
//! use space_robot::{Scenario, run::NoProgress};
//! let mut s = Scenario::paper();
//! s.duration = 0.1;
//! let m = rigid_model::RigidModel::new(&s);
//! let out = simulate(&m, &s.stages[0], Method::default(), &NoProgress).unwrap();
//! assert_eq!(out.trajectory.rows.len(), 11);
//! ```

pub mod dynamics;
mod free_dynamics;
mod integrate;
mod newton;
pub mod reference;
mod simulator;
pub mod state;

pub use dynamics::{RigidModel, Workspace};
pub use newton::RigidNewton;
pub use simulator::RigidSimulator;
pub use state::Layout;

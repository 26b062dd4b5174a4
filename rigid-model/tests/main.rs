//! The integration tests of `rigid-model`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one. A new test file is a new `mod` line here
//! (`autotests = false` in Cargo.toml). One binary links the dependencies once instead of
//! once per file, which is most of the test build's time.

mod an_adaptive_runs_budget_is_its_own;
mod free_dynamics_matches_reference_paths;
mod planner_finds_clear_schedules;
mod rigid_physics;
mod rigid_reproduces_paper;
mod structured_newton_matches_dense_jacobian;
mod structured_newton_matches_dense_lu;

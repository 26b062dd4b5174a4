//! The integration tests of `rapier-model`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one. A new test file is a new `mod` line here
//! (`autotests = false` in Cargo.toml). One binary links the dependencies once instead of
//! once per file, which is most of the test build's time.

mod default_step_is_stable_for_any_robot;
mod rapier_model_physics;

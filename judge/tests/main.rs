//! The integration tests of `judge`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one. A new test file is a new `mod` line here
//! (`autotests = false` in Cargo.toml). One binary links the dependencies once instead of
//! once per file, which is most of the test build's time.

mod a_fourth_model_registers_through_the_seam;
mod criteria_failures;

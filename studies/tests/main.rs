//! The integration tests of `studies`, gathered into one test binary (one module per claim
//! group; a new test file is a new `mod` line here, `autotests = false` in Cargo.toml).

mod soft_models_converge_to_rigid;
mod work_precision_study;

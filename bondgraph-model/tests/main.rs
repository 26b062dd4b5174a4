//! The integration tests of `bondgraph-model`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one. A new test file is a new `mod` line here
//! (`autotests = false` in Cargo.toml). One binary links the dependencies once instead of
//! once per file, which is most of the test build's time.

mod bondgraph_physics;
mod bondgraph_reproduces_paper;
mod split_newton_solves_the_whole_jacobian;

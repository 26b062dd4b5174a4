//! `xcheck`: cross-check a bond-graph and a Rapier model of the reconfigurable space robot.
//!
//! Exit codes: 0 success (and, for `compare`, agreement), 1 a simulation failed or the models
//! disagree, 2 bad input.

mod cli;

fn main() {
    std::process::exit(cli::run());
}

//! `xcheck`: cross-check a bond-graph and a Rapier model of the reconfigurable space robot.
//!
//! Exit codes: 0 success (and, for `compare`, agreement), 1 a simulation failed or the models
//! disagree, 2 bad input.

mod cli;

fn main() {
    // Die quietly on a closed pipe (`xcheck compare | head`), as command-line tools do,
    // instead of panicking in println!.
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    std::process::exit(cli::run());
}

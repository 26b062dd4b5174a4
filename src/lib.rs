//! The `xcheck` command line as a library: [`run`] takes the arguments and returns the exit
//! code, so the binary and the Python package's `xcheck.main` run the same code.

mod cli;
mod outputs;
mod sweep_cli;

pub use cli::run;

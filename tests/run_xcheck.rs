//! The binary under test, run with arguments: what every CLI test file shares.

use std::process::{Command, Output, Stdio};

/// `xcheck ARGS`, its standard input inherited.
pub fn output(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xcheck")).args(args).output().expect("xcheck runs")
}

/// `xcheck ARGS` with nothing on standard input.
pub fn output_without_stdin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xcheck")).args(args).stdin(Stdio::null()).output().expect("xcheck runs")
}

/// `xcheck ARGS`: exit code (-1 for a signal), standard output and standard error.
pub fn codes_and_text(args: &[&str]) -> (i32, String, String) {
    let out = output(args);
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

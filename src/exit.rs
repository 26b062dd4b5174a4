//! The exit classes of every command, in one place: an error's own class
//! ([`space_robot::Classify`]) gives 2 or 3; a negative finding is 1 (a command returns
//! `Ok(1)`, or [`Failure::Negative`] with a message).

use space_robot::{Classify, ExitClass};

/// The exit-code scheme of every command.
pub const EXIT_CODES: &str = "Exit codes (every command):
  0  success: models agree, every run certified clear by the exact audit, planned, valid
  1  a negative finding: models disagree, a contact found, a span the audit cannot
     certify, no clear plan
  2  bad input: scenario, trajectory, flag, unusable output path
  3  runtime failure: a simulation diverged, an I/O error while writing";

/// Why a command did not succeed.
#[derive(Debug)]
pub enum Failure {
    /// Exit 2.
    BadInput(anyhow::Error),
    /// Exit 3.
    Runtime(anyhow::Error),
    /// Exit 1, with a message: e.g. no clear plan.
    Negative(anyhow::Error),
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    /// An error that says no class (JSON text, formatting) is the machine's.
    fn from(e: E) -> Self {
        Failure::Runtime(e.into())
    }
}

/// Bad input (exit 2).
pub fn bad(e: impl Into<anyhow::Error>) -> Failure {
    Failure::BadInput(e.into())
}

/// Bad input (exit 2) said in one line.
pub fn bad_msg(message: String) -> Failure {
    Failure::BadInput(anyhow::anyhow!(message))
}

/// The failure of an error that knows its class.
pub fn classed<E: Classify + Into<anyhow::Error>>(e: E) -> Failure {
    match e.class() {
        ExitClass::BadInput => Failure::BadInput(e.into()),
        ExitClass::Runtime => Failure::Runtime(e.into()),
    }
}

/// The failure of an application error: a stage without a clear plan is a negative
/// finding, the rest as their class says.
pub fn failure(e: crate::app::AppError) -> Failure {
    if e.is_negative() { Failure::Negative(e.into()) } else { classed(e) }
}

/// Prints a failure as one line on stderr (with its causes) and returns the exit code.
pub fn code(result: Result<i32, Failure>) -> i32 {
    match result {
        Ok(code) => code,
        Err(Failure::BadInput(e)) => {
            eprintln!("error: {e:#}");
            ExitClass::BadInput.code()
        }
        Err(Failure::Runtime(e)) => {
            eprintln!("error: {e:#}");
            ExitClass::Runtime.code()
        }
        Err(Failure::Negative(e)) => {
            eprintln!("{e:#}");
            1
        }
    }
}

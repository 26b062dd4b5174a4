//! The exit class of every error: the input's fault (exit 2) or the machine's (exit 3, a
//! run that diverged, memory refused, writing that failed). Each error type says its own
//! class through [`Classify`]; the command line maps classes to codes in one place.

use crate::error::{ScenarioError, TrajectoryError};
use crate::output::OutputError;
use crate::run::SimulationError;

/// Whose fault an error is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExitClass {
    /// The input: a scenario, a trajectory, a flag, an unusable output path (exit 2).
    BadInput,
    /// The run or the machine: divergence, a budget, memory, I/O while writing (exit 3).
    Runtime,
}

impl ExitClass {
    /// The process exit code of this class.
    pub fn code(self) -> i32 {
        match self {
            Self::BadInput => 2,
            Self::Runtime => 3,
        }
    }
}

/// An error that knows its [`ExitClass`].
pub trait Classify {
    /// Its class.
    fn class(&self) -> ExitClass;
    /// Whether it is the input's fault.
    fn is_bad_input(&self) -> bool {
        self.class() == ExitClass::BadInput
    }
}

impl Classify for OutputError {
    /// The path itself unusable is bad input; writing failing midway is not.
    fn class(&self) -> ExitClass {
        if matches!(self, Self::Io { .. }) { ExitClass::Runtime } else { ExitClass::BadInput }
    }
}

impl Classify for ScenarioError {
    /// Memory refused is the machine's; everything else the scenario's.
    fn class(&self) -> ExitClass {
        if self.is_out_of_memory() { ExitClass::Runtime } else { ExitClass::BadInput }
    }
}

impl Classify for SimulationError {
    /// A bad setting is the input's; a run that diverged or went over budget is not.
    fn class(&self) -> ExitClass {
        if matches!(self, Self::BadSetting { .. }) { ExitClass::BadInput } else { ExitClass::Runtime }
    }
}

impl Classify for TrajectoryError {
    /// Reading failing is the machine's; writing takes the output's class; the rest is the
    /// file's content.
    fn class(&self) -> ExitClass {
        match self {
            Self::Io { .. } => ExitClass::Runtime,
            Self::Output(o) => o.class(),
            _ => ExitClass::BadInput,
        }
    }
}

//! The one error type of the crate: what went wrong while comparing, auditing or writing.

use space_robot::run::SimulationError;
use space_robot::{OutputError, ScenarioError, TrajectoryError};

/// Why a comparison, an audit or writing its outputs failed.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// The scenario is invalid, or names no such stage.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A trajectory could not be read, parsed or written.
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    /// One model's run failed.
    #[error("{model} model, stage {stage}")]
    Simulation {
        /// `bond graph` or `rapier`.
        model: String,
        /// The stage being run.
        stage: String,
        /// The model's error.
        #[source]
        source: SimulationError,
    },
    /// An outside run's file (`--with NAME=FILE`) cannot be read as a run of the scenario.
    #[error("--with {name}={source_name}")]
    External {
        /// Its name.
        name: String,
        /// The file.
        source_name: String,
        /// What is wrong with it.
        #[source]
        error: TrajectoryError,
    },
    /// An audit could not be made.
    #[error(transparent)]
    Audit(#[from] audit::AuditError),
    /// A trajectory does not fit the scenario it is audited or compared against.
    #[error("{what}: {reason}")]
    Mismatch {
        /// What was being checked, e.g. `audit` or `compare`.
        what: String,
        /// Why it does not fit.
        reason: String,
    },
    /// An output file could not be written, or its path is unusable.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Drawing a plot failed.
    #[error("plot {name}: {message}")]
    Plot {
        /// The plot's file name.
        name: String,
        /// The drawing backend's message.
        message: String,
    },
}

impl space_robot::Classify for CompareError {
    /// Each cause's own class; a plot that cannot be drawn is the machine's, a trajectory
    /// that does not fit the scenario the input's.
    fn class(&self) -> space_robot::ExitClass {
        use space_robot::ExitClass::{BadInput, Runtime};
        match self {
            Self::Scenario(e) => e.class(),
            Self::Trajectory(e) => e.class(),
            Self::Simulation { source, .. } => source.class(),
            Self::Audit(e) => e.class(),
            Self::External { error, .. } => error.class(),
            Self::Output(e) => e.class(),
            Self::Plot { .. } => Runtime,
            Self::Mismatch { .. } => BadInput,
        }
    }
}

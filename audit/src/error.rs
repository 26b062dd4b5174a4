//! Why an audit could not be made.

use space_robot::TrajectoryError;

/// Why an audit failed: the trajectory could not be read, or does not fit the scenario.
#[derive(Debug, thiserror::Error)]
pub enum AuditError {
    /// The trajectory could not be read or parsed, or a sample is unusable.
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    /// A sample does not fit the scenario (joint or obstacle count).
    #[error(
        "audit: line {line}: {joints} joint angles and {obstacles} obstacles, the scenario has {links} links and {scenario_obstacles} obstacles"
    )]
    Mismatch {
        /// 1-based line in the file.
        line: u64,
        /// Joint angles in the sample.
        joints: usize,
        /// Obstacle column groups in the sample.
        obstacles: usize,
        /// Links of the scenario.
        links: usize,
        /// Obstacles of the scenario.
        scenario_obstacles: usize,
    },
    /// More rows than the audit reads (10 × `--limit samples`).
    #[error("audit: line {line}: more than {limit} rows (an audit reads up to 10 × --limit samples; raise it with --limit samples=N)")]
    TooManyRows {
        /// 1-based line in the file.
        line: u64,
        /// Most rows read.
        limit: u64,
    },
    /// The caller stopped the audit ([`crate::audit_samples_until`]).
    #[error("audit: cancelled")]
    Cancelled,
    /// The auditing threads stopped without a report (they only do after an error).
    #[error("audit: the auditors stopped without a report")]
    Stopped,
}

impl space_robot::Classify for AuditError {
    /// The input's fault, but an I/O error while reading and auditors that stopped.
    fn class(&self) -> space_robot::ExitClass {
        match self {
            AuditError::Trajectory(TrajectoryError::Io { .. }) | AuditError::Stopped | AuditError::Cancelled => {
                space_robot::ExitClass::Runtime
            }
            _ => space_robot::ExitClass::BadInput,
        }
    }
}

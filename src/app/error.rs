//! The application's errors, each of one exit class ([`space_robot::Classify`]); a plan
//! that is not clear is a negative finding ([`AppError::is_negative`]).

use engine::planner::PlanError;
use space_robot::run::SimulationError;
use space_robot::{Classify, ExitClass, ScenarioError};

/// Why a flow did not give its outcome.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// An input that cannot be used, named as the caller names it.
    #[error("{key} = {value}: {reason}")]
    Invalid {
        /// The flag or argument.
        key: String,
        /// Its value.
        value: String,
        /// Why.
        reason: String,
    },
    /// An input said of as a whole: `--planner-model: model "x" cannot plan`.
    #[error("{key}: {reason}")]
    About {
        /// The flag or argument.
        key: String,
        /// What is wrong with it.
        reason: String,
    },
    /// `plan` of a scenario without an automatic stage.
    #[error("the scenario has no stage with schedule = \"auto\"")]
    NoAutomaticStage,
    /// The scenario (or a stage named) is not valid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A solver setting that cannot work (bad input) or a run's buffers that cannot be had.
    #[error(transparent)]
    Setting(SimulationError),
    /// A model's run failed at run time.
    #[error("{model} model, stage {stage}")]
    Run {
        /// The model's id.
        model: String,
        /// The stage.
        stage: String,
        /// Why.
        #[source]
        source: SimulationError,
    },
    /// A stage has no clear plan.
    #[error(transparent)]
    Plan(#[from] PlanFailure),
    /// The comparison failed.
    #[error(transparent)]
    Compare(#[from] judge::CompareError),
    /// The audit could not be made (the trajectory is unreadable or not the scenario's).
    #[error(transparent)]
    Audit(#[from] judge::audit::AuditError),
    /// The bond graph's causality is not consistent (a fault of the graph, not of the input).
    #[error(transparent)]
    Graph(#[from] judge::bond_graph::CausalityError),
}

/// A stage without a clear plan: the least-bad schedule stands in (a negative finding), or
/// planning itself failed (a run-time failure).
#[derive(Debug, thiserror::Error)]
#[error("{} {stage}", if *.least_bad { "no clear plan for stage" } else { "planning stage" })]
pub struct PlanFailure {
    /// The stage.
    pub stage: String,
    /// Whether a least-bad schedule was found.
    pub least_bad: bool,
    /// Why.
    #[source]
    pub error: PlanError,
}

impl AppError {
    /// A run's failure as its class gives it: a bad setting as itself, a run-time failure
    /// said of the model and the stage.
    pub fn of_run(source: SimulationError, model: &str, stage: &str) -> Self {
        match source.class() {
            ExitClass::BadInput => Self::Setting(source),
            ExitClass::Runtime => Self::Run { model: model.into(), stage: stage.into(), source },
        }
    }

    /// Whether this is a negative finding (exit 1): a stage without a clear plan.
    pub fn is_negative(&self) -> bool {
        matches!(self, Self::Plan(p) if p.least_bad)
    }
}

impl Classify for AppError {
    fn class(&self) -> ExitClass {
        match self {
            Self::Invalid { .. } | Self::About { .. } | Self::NoAutomaticStage => ExitClass::BadInput,
            Self::Scenario(e) => e.class(),
            Self::Setting(e) | Self::Run { source: e, .. } => e.class(),
            Self::Plan(_) => ExitClass::Runtime,
            Self::Compare(e) => e.class(),
            Self::Audit(e) => e.class(),
            Self::Graph(_) => ExitClass::Runtime,
        }
    }
}

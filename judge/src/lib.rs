//! The judge (model.md §7–§8): the model registry ([`Registry`]), the harness
//! that runs every registered model on a stage ([`compare_stage`]), the criteria that judge
//! every pair against the reference ([`compare_pair`], [`conservation`]), the results
//! ([`StageResult`], [`exit_code`]), and the one place where an automatic stage is planned
//! and its plan spliced into the scenario ([`plan`]). Every run is audited with the exact
//! shapes ([`audit`]). Writing the results is the `report` crate's.
//!
//! Certified here: the verdict's arithmetic (criteria against their tolerances, the exit
//! code from the results). Not certified: that a model is right — only that models agree.

mod criteria;
mod error;
mod external;
mod harness;
mod knobs;
mod registry;
mod result;
mod select;

pub mod plan;

/// The paper's bond graph as data (`xcheck bondgraph`): the bond-graph model's own graph.
pub use bondgraph_model::graph as bond_graph;
/// The reference model (the rigid one), whose dynamics at a given state outside engines are
/// checked against (Python's `xcheck.dynamics`).
pub use rigid_model::RigidModel as ReferenceModel;

/// The exact collision audit (its own crate, re-exported).
pub use ::audit;
pub use ::audit::{AuditReport, AuditSettings, audit};
pub use criteria::{
    Criterion, Judge, Judged, MIN_JUDGED_SAMPLES, StageComparison, Tolerances, compare_pair, conservation, interval_shift, tracking_lost_at,
};
pub use error::CompareError;
pub use external::{ExternalRun, ExternalSpec, RATE_TOLERANCE, read_external};
pub use harness::{CompareOptions, RunNow, RunSource, compare_all, compare_stage, compare_stage_with};
pub use knobs::{Integrator, Knobs, Resolved};
pub use registry::{Build, Capabilities, Entry, ModelSettings, Registry, Setup};
pub use result::{ModelRun, StageResult, exit_code};
pub use select::{Keys, select_models};

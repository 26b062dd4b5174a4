//! Cross-checks any number of models of one scenario (model.md §7–§8): runs every registered
//! model on a stage ([`compare_stage`], the registry [`BUILTIN`]), judges every pair against
//! the reference ([`compare_pair`], [`conservation`]), audits each run's collisions with the
//! exact shapes, between samples too ([`audit`]), and writes CSVs, a JSON report, plots and a
//! self-contained HTML page ([`write_outputs`], [`json`], [`report`], [`plots`],
//! [`animation`]). The studies: [`convergence`], [`work_precision`], [`scale`], campaigns ([`sweep`]).
//!
//! The core (registry, harness, criteria, results, writing) is private modules re-exported
//! here; the subsystems with their own vocabulary stay namespaces.

mod criteria;
mod error;
mod harness;
mod models;
mod result;
mod study;
mod write;

pub mod animation;
pub mod convergence;
pub mod json;
pub mod plan;
pub mod plots;
pub mod report;
pub mod scale;
pub mod sweep;
pub mod work_precision;

/// The exact collision audit (its own crate, re-exported).
pub use ::audit;
pub use ::audit::{AuditReport, AuditSettings, audit};
pub use criteria::{
    Criterion, Judge, Judged, MIN_JUDGED_SAMPLES, StageComparison, Tolerances, compare_pair, conservation, interval_shift, tracking_lost_at,
};
pub use error::CompareError;
pub use harness::{CompareOptions, compare_all, compare_stage};
pub use models::{BUILTIN, ModelSettings, all_builtin, builtin};
pub use result::{ModelRun, StageResult, exit_code};
pub use write::{check_comparison_folder, comparison_set, is_comparison_output, stage_outputs, stage_outputs_with, write_outputs};

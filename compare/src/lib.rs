//! Cross-checks the bond-graph and the Rapier model of one scenario (model.md §7–§8): runs
//! both on a stage ([`harness`]), compares them ([`criteria`]), audits each run's
//! collisions with the exact shapes, between samples too ([`audit`]), and writes CSVs,
//! a JSON report, plots and a self-contained HTML page ([`report`], [`plots`],
//! [`animation`]).

pub mod animation;
pub mod audit;
pub mod convergence;
pub mod criteria;
pub mod error;
pub mod harness;
pub mod json;
pub mod models;
pub mod plots;
pub mod report;
pub mod result;
pub mod sweep;
pub mod work_precision;
pub mod write;

pub use audit::{AuditReport, AuditSettings, audit};
pub use criteria::{StageComparison, Tolerances, compare_pair};
pub use error::CompareError;
pub use harness::{CompareOptions, compare_all, compare_stage};
pub use result::{ModelRun, StageResult, exit_code};
pub use write::write_outputs;

//! The application: one typed function per command flow — [`plan`], [`simulate`],
//! [`compare`], [`audit`], and the small ones ([`Builtin`] scenarios, [`export`],
//! [`bond_graph`]) — that the command line (`commands/`) and the Python package only adapt:
//! they parse, call, and print or convert. It owns what the flows share: planning the
//! automatic stages and splicing their schedules in, the solver knobs turned into the
//! models' settings from what each registered model takes ([`judge::Capabilities`]), the
//! outside runs, and progress, reported to an [`Observer`] the caller implements (its bars,
//! and Python's Ctrl-C check).
//!
//! Errors are [`AppError`]s in the application's words; what is a flag on the command line
//! and an argument in Python is named through the caller's [`Names`].

mod audit;
mod builtin;
mod compare;
mod env;
mod error;
mod plan;
mod simulate;

pub use audit::{AuditSource, audit};
pub use builtin::{Builtin, RobotFormat, bond_graph, export};
pub use compare::{CompareOutcome, CompareRequest, compare};
pub use env::{Env, NEVER, Names, NoObserver, Observer};
pub use error::{AppError, PlanFailure};
pub use plan::{PlanOutcome, PlanRequest, plan, plan_for_run};
pub use simulate::{SimulateOutcome, SimulateRequest, simulate};

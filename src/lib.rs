//! The `xcheck` application and its command line: [`app`] has one typed function per
//! command flow, which the command line here and the Python package only adapt; [`run`]
//! takes the arguments and returns the exit code, so the binary and the Python package's
//! `xcheck.main` run the same code; [`run_with`] runs it with another model registry (a
//! fourth model, in every command).
//!
//! The command line: one module per command (`commands/`); what they share: the flags
//! (`args`), the command line and its dispatch ([`cli`]), the context passed down instead of
//! globals (`context`), the exit classes (`exit`), the paths (`paths`), the progress bars
//! (`progress`, the command line's [`app::Observer`]).

pub mod app;
mod args;
mod cli;
mod commands;
mod context;
mod exit;
mod paths;
mod progress;

pub use cli::{command as cli_command, run, run_with};
pub use context::build_info;
pub use progress::{FlowBars, advance, time_style};

/// Every JSON document's schema as pretty text, by file name (`report.schema.json`, …):
/// the report's, the studies' and the campaign's (docs/schemas holds them).
pub fn schema_files() -> Vec<(String, String)> {
    let mut all = report::json::schemas();
    all.extend(studies::schemas());
    all.extend(campaign::schemas());
    report::json::schema_files(all)
}

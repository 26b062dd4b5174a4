//! `xcheck audit`: any tool's trajectory CSV, streamed through the exact audit ([`app::audit`]).

use std::path::PathBuf;

use clap::Args;
use space_robot::PathRole::{Input, Output};

use crate::app;
use crate::args::{ColumnArgs, ScenarioArgs};
use crate::context::Ctx;
use crate::exit::{Failure, classed};
use crate::paths::{claim_paths, claim_target, write_json};

/// The flags of `xcheck audit`.
#[derive(Args)]
pub struct AuditArgs {
    /// The trajectory CSV, or `-` for standard input. Needs `t, base_x, base_y, base_angle,
    /// q1 … qn`; our other columns (tip_x, clearance_1, …) are checked when present.
    trajectory: PathBuf,
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Write the audit as JSON, with its provenance; `-`: standard output, and nothing else
    /// there.
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    #[command(flatten)]
    read: ColumnArgs,
}

/// Audits, prints the findings, writes the JSON; the audit's exit code.
pub fn run(ctx: &Ctx, a: &AuditArgs) -> Result<i32, Failure> {
    let s = a.scenario.load(ctx)?;
    claim_paths(&[
        (Input, "the trajectory", Some(&a.trajectory)),
        (Input, "--scenario", a.scenario.scenario.as_deref()),
        (Input, "--columns", a.read.columns.as_deref()),
        (Output, "--json", a.json.as_deref()),
    ])?;
    if let Some(path) = &a.json {
        claim_target(ctx, path)?;
    }
    let opts = a.read.read_options()?;
    let source = app::AuditSource::File(&a.trajectory, &opts);
    let report = app::audit(&ctx.env(&app::NoObserver), &s, source).map_err(classed)?;
    if ctx.human() {
        crate::context::out(format_args!("{}", report.text()))?;
    }
    if let Some(path) = &a.json {
        write_json(ctx, path, &report::json::Document::new(&ctx.provenance(&s), &report))?;
    }
    Ok(report.exit_code())
}

//! `xcheck audit`: any tool's trajectory CSV, streamed through the exact audit.

use std::path::{Path, PathBuf};

use clap::Args;
use judge::audit::{AuditError, AuditReport, AuditSettings, audit_reader};
use space_robot::PathRole::{Input, Output};
use space_robot::trajectory::{ReadOptions, SampleReader};
use space_robot::{Limits, Model, Scenario};

use crate::args::{ColumnArgs, ScenarioArgs};
use crate::context::Ctx;
use crate::exit::{Failure, bad_msg, classed};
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
    let report = audit_file(&s, &a.trajectory, &a.read.read_options()?, ctx.limits())?;
    if ctx.human() {
        crate::context::out(format_args!("{}", report.text()))?;
    }
    if let Some(path) = &a.json {
        write_json(ctx, path, &report::json::Document::new(&ctx.provenance(&s), &report))?;
    }
    Ok(report.exit_code())
}

/// The audit of the CSV at `path` (`-`: standard input) against `s`.
fn audit_file(s: &Scenario, path: &Path, opts: &ReadOptions, limits: &Limits) -> Result<AuditReport, Failure> {
    let (n, n_obs) = (s.n_links(), s.obstacles.len());
    let model = Model::new(s);
    let settings = AuditSettings::within(limits);
    let result = if path.as_os_str() == "-" {
        let stdin = std::io::stdin().lock();
        SampleReader::with_source(stdin, "standard input", n, n_obs, opts)
            .map_err(AuditError::from)
            .and_then(|r| audit_reader(&model, r, &settings))
    } else {
        let name = path.display().to_string();
        if path.is_dir() {
            return Err(bad_msg(format!("{name}: is a directory, not a trajectory CSV")));
        }
        let file = std::fs::File::open(path).map_err(|e| bad_msg(format!("{name}: {e}")))?;
        SampleReader::with_source(file, &name, n, n_obs, opts).map_err(AuditError::from).and_then(|r| audit_reader(&model, r, &settings))
    };
    result.map_err(classed)
}

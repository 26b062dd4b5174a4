//! `xcheck plan`: plan the automatic stages ([`crate::app::plan`]) and print their
//! schedules ([`print_plan`], also as `compare` and `simulate` plan).

use std::path::PathBuf;

use clap::Args;
use engine::planner::{FoundBy, Plan};
use space_robot::PathRole::{Input, Output};
use space_robot::Scenario;

use crate::app;
use crate::context::{Ctx, say};
use crate::exit::{Failure, bad, bad_msg, failure};
use crate::paths::{claim_paths, claim_target, write_json};
use crate::progress::Bars;

/// The flags of `xcheck plan`.
#[derive(Args)]
pub struct PlanArgs {
    /// Scenario file (default: the built-in paper scenario with its `auto` stage).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Only this stage.
    #[arg(long)]
    stage: Option<String>,
    /// Write the plans (schedules, decisions, candidates) as JSON, with their provenance;
    /// `-`: standard output, and nothing else there.
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    /// Model of the look-ahead simulations (default: the first registered model that can
    /// plan, the rigid reference).
    #[arg(long, value_name = "MODEL")]
    planner_model: Option<String>,
}

/// Plans, prints, writes the JSON; exit 1 when a stage has no clear plan.
pub fn run(ctx: &Ctx, a: &PlanArgs) -> Result<i32, Failure> {
    let s = match &a.scenario {
        Some(p) => ctx.load(p)?,
        None => ctx.builtin(Scenario::paper_auto())?,
    };
    if let Some(name) = &a.stage
        && !s.stage(name).map_err(bad)?.is_auto()
    {
        return Err(bad_msg(format!("--stage = {name}: that stage has a given schedule, not schedule = \"auto\"")));
    }
    claim_paths(&[(Input, "--scenario", a.scenario.as_deref()), (Output, "--json", a.json.as_deref())])?;
    if let Some(path) = &a.json {
        claim_target(ctx, path)?;
    }
    let stages = a.stage.clone().map(|st| vec![st]);
    let bars = Bars::new(ctx, false);
    let req = app::PlanRequest { scenario: &s, stages: stages.as_deref(), planner: a.planner_model.as_deref() };
    let outcome = app::plan(&ctx.env(&bars), &req);
    bars.finish()?;
    let outcome = outcome.map_err(failure)?;
    if outcome.plans.is_empty() && outcome.failure.is_none() {
        return Err(failure(app::AppError::NoAutomaticStage));
    }
    // Without a clear schedule the JSON still carries every plan, the least-bad ones with
    // their contacts (found_by = least-bad), and the exit code says so.
    if let Some(path) = a.json.as_ref().filter(|_| !outcome.plans.is_empty()) {
        let prov = ctx.provenance(&s);
        write_json(ctx, path, &report::json::Document::new(&prov, report::json::Plans { plans: &outcome.plans }))?;
    }
    outcome.failure.map_or(Ok(0), |f| Err(failure(f.into())))
}

/// One plan's lines: how it was found, each decision, the schedule to paste.
pub(crate) fn print_plan(ctx: &Ctx, p: &Plan, clear: bool) -> Result<(), Failure> {
    let by = match p.found_by {
        FoundBy::Greedy => "planned by the greedy planner",
        FoundBy::Search => "planned by the search",
        FoundBy::LeastBad => "no clear schedule; the least-bad one found",
    };
    let audit = if clear || p.found_by == FoundBy::LeastBad { "" } else { ", NOT certified by the exact audit" };
    say!(ctx, "stage {}: {by}{audit} in {:.2} s ({} look-aheads)", p.stage, p.wall_time, p.simulations);
    for d in &p.decisions {
        say!(ctx, "  {:6.2} s: {}-{} -> {}-{} ({})", d.t, d.from[0], d.from[1], d.to[0], d.to[1], d.reason);
    }
    say!(ctx, "  {}", p.toml_line());
    Ok(())
}

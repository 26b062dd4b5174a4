//! `xcheck plan`: plan the automatic stages and print their schedules; also the planning
//! step of `compare` and `simulate` ([`plan_stages`]).

use std::path::PathBuf;

use clap::Args;
use space_robot::PathRole::{Input, Output};
use space_robot::Scenario;
use space_robot::planner::{FoundBy, Plan};

use crate::context::{Ctx, say};
use crate::exit::{Failure, bad, bad_msg};
use crate::paths::{claim_paths, claim_target, write_json};
use crate::progress::time_bar;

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
    let (plans, failure) = plan_every_stage(ctx, &s, a.stage.as_deref(), a.planner_model.as_deref())?;
    if plans.is_empty() && failure.is_none() {
        return Err(bad_msg("the scenario has no stage with schedule = \"auto\"".into()));
    }
    // Without a clear schedule the JSON still carries every plan, the least-bad ones with
    // their contacts (found_by = least-bad), and the exit code says so.
    if let Some(path) = a.json.as_ref().filter(|_| !plans.is_empty()) {
        write_json(ctx, path, &report::json::Document::new(&ctx.provenance(&s), report::json::Plans { plans: &plans }))?;
    }
    failure.map_or(Ok(0), Err)
}

/// Plans every automatic stage of `s` (or only `only`) with the default planner; the first
/// stage without a clear plan is the failure.
pub fn plan_stages(ctx: &Ctx, s: &Scenario, only: Option<&str>) -> Result<Vec<Plan>, Failure> {
    let (plans, failure) = plan_every_stage(ctx, s, only, None)?;
    failure.map_or(Ok(plans), Err)
}

/// The plans (a stage without a clear schedule giving its least-bad one, with its
/// contacts), printed as they come, and the first failure.
fn plan_every_stage(ctx: &Ctx, s: &Scenario, only: Option<&str>, planner: Option<&str>) -> Result<(Vec<Plan>, Option<Failure>), Failure> {
    if !s.stages.iter().any(|st| st.is_auto() && only.is_none_or(|o| o == st.name)) {
        return Ok((Vec::new(), None));
    }
    let planner = ctx.registry().planner(planner, s, ctx.limits()).map_err(|e| bad_msg(format!("--planner-model: {e}")))?;
    let pb = time_bar(ctx, None, s.duration, "planning");
    let progress = |stage: &str, t: f64| {
        pb.set_prefix(format!("planning {stage}"));
        pb.set_position((t * 100.0).round() as u64);
    };
    let outcomes = judge::plan::plan_each(s, only, &*planner, ctx.limits(), &progress);
    pb.finish_and_clear();
    let (mut plans, mut failure) = (Vec::new(), None);
    for (stage, outcome) in outcomes {
        let clear = outcome.is_ok();
        let p = match outcome {
            Ok(p) => p,
            Err(e) => {
                let least_bad = e.fallback().cloned();
                let context = if least_bad.is_some() { "no clear plan for stage" } else { "planning stage" };
                let e = anyhow::Error::new(e).context(format!("{context} {stage}"));
                failure.get_or_insert(if least_bad.is_some() { Failure::Negative(e) } else { Failure::Runtime(e) });
                match least_bad {
                    Some(p) => p,
                    None => continue,
                }
            }
        };
        print_plan(ctx, &p, clear)?;
        plans.push(p);
    }
    Ok((plans, failure))
}

fn print_plan(ctx: &Ctx, p: &Plan, clear: bool) -> Result<(), Failure> {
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

//! `xcheck simulate`: one registered model on one stage, its trajectory CSV and summary.

use std::path::PathBuf;

use clap::Args;
use space_robot::PathRole::{Input, Output};
use space_robot::run::RunOutput;
use space_robot::summary::RunSummary;

use crate::app;
use crate::args::{ScenarioArgs, SolverArgs};
use crate::context::{Ctx, put, say};
use crate::exit::{Failure, bad_msg, classed, failure};
use crate::paths::{claim_paths, claim_target, is_stdout};
use crate::progress::Bars;

/// The flags of `xcheck simulate`.
#[derive(Args)]
pub struct SimulateArgs {
    /// The model (its help lists the registered ones).
    #[arg(long)]
    model: String,
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Stage name (default: the first).
    #[arg(long)]
    stage: Option<String>,
    #[command(flatten)]
    solver: SolverArgs,
    /// Output CSV (default: out/<stage>-<model>.csv; `-`: standard output, without the summary).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the run's summary (tracking, momentum, intervals, work) as JSON with its
    /// provenance; `-`: standard output, and nothing else there.
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
}

/// Runs the model ([`app::simulate`]), writes the CSV, prints the summary.
pub fn run(ctx: &Ctx, a: &SimulateArgs) -> Result<i32, Failure> {
    let s = a.scenario.load(ctx)?;
    let prov = ctx.provenance(&s);
    let stage = a.stage.clone().unwrap_or_else(|| s.stages[0].name.clone());
    let label = format!("{} {stage}", a.model);
    let part = space_robot::file_name_part;
    let path = a.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("{}-{}.csv", part(&stage), part(&a.model))));
    if a.json.as_deref().is_some_and(is_stdout) && is_stdout(&path) {
        return Err(bad_msg("--out - and --json -: only one of them can go to standard output".into()));
    }
    claim_paths(&[
        (Input, "--scenario", a.scenario.scenario.as_deref()),
        (Output, "--out", Some(&path)),
        (Output, "--json", a.json.as_deref()),
    ])?;
    claim_target(ctx, &path)?;
    if let Some(json) = &a.json {
        claim_target(ctx, json)?;
    }
    let bars = Bars::new(ctx, true);
    let req = app::SimulateRequest { scenario: &s, model: &a.model, stage: Some(&stage), knobs: a.solver.knobs() };
    let run = app::simulate(&ctx.env(&bars), &req);
    bars.finish()?;
    let app::SimulateOutcome { output: out, planned: s, .. } = run.map_err(failure)?;
    // The CSV and the JSON are put in place together or not at all.
    let mut set = space_robot::OutputSet::new();
    out.trajectory.stage_csv(&mut set, &path).map_err(|e| match e {
        e @ space_robot::TrajectoryError::Output(_) => classed(e),
        e => Failure::Runtime(anyhow::Error::new(e).context(format!("writing {}", path.display()))),
    })?;
    let summary = (ctx.human() || a.json.is_some()).then(|| {
        let names: Vec<String> = s.obstacles.iter().map(|o| o.name.clone()).collect();
        RunSummary::of(&out.trajectory, &names)
    });
    if let (Some(json), Some(summary)) = (&a.json, &summary) {
        let doc = report::json::SimulateDocument::of(&prov, &a.model, &stage, &out, summary);
        set.add(json, report::json::to_json(&doc).into_bytes()).map_err(classed)?;
    }
    set.commit().map_err(classed)?;
    if let (true, Some(summary)) = (ctx.human(), &summary) {
        print_summary(&label, &out, summary)?;
        put!("wrote {}", path.display());
    }
    if let Some(json) = a.json.as_deref().filter(|j| !is_stdout(j)) {
        say!(ctx, "wrote {}", json.display());
    }
    Ok(0)
}

/// One screen of numbers about a run.
fn print_summary(label: &str, out: &RunOutput, sum: &RunSummary) -> Result<(), Failure> {
    let st = &out.stats;
    put!("{label}: {}", out.method);
    put!(
        "  steps {} (rejected {}), RHS evaluations {}, Jacobians {}, wall time {:.3} s ({:.3} s of it writing rows)",
        st.steps,
        st.rejected_steps,
        st.rhs_evals,
        st.jacobian_evals,
        st.wall_time,
        st.output_time
    );
    let lost = sum
        .tracking_lost_at
        .map_or(String::new(), |t| format!(", LOST at t = {t:.2} s (error > {} m)", space_robot::summary::LOST_TRACKING));
    put!("  tracking error: rms {:.3e} m, max {:.3e} m{lost}", sum.tracking_rms, sum.tracking_max);
    if let (Some(p), Some(l)) = (sum.max_linear_momentum, sum.max_angular_momentum) {
        put!("  momentum drift: max |P| {p:.3e} kg m/s, max |L| {l:.3e} kg m²/s");
    }
    let describe = space_robot::intervals::describe;
    for o in &sum.obstacles {
        put!(
            "  {}: pseudo<0 {}; along arm {}; exact clearance<0 {}; least clearance {:.4} m (at the samples; `xcheck audit` checks between them)",
            o.name,
            describe(&o.pseudo),
            describe(&o.pseudo_arm),
            describe(&o.clearance),
            o.min_clearance
        );
    }
    Ok(())
}

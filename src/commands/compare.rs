//! `xcheck compare`: every selected model on every stage (or one), planned, judged,
//! audited; the report folder and `report.json`.

use std::path::PathBuf;

use clap::Args;
use engine::planner::Plan;
use space_robot::PathRole::{Folder, Input, Output};
use space_robot::Scenario;
use space_robot::provenance::Provenance;

use crate::app;
use crate::args::{ColumnArgs, ScenarioArgs, SolverArgs};
use crate::context::{Ctx, say};
use crate::exit::{Failure, bad, bad_msg, classed, failure};
use crate::paths::{claim_paths, claim_target, write_json};
use crate::progress::Bars;

/// The flags of `xcheck compare`.
#[derive(Args)]
pub struct CompareArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Stage name, or `all`.
    #[arg(long, default_value = "all")]
    stage: String,
    #[command(flatten)]
    solver: SolverArgs,
    /// Output directory, replaced as a whole: the new run's files go into a new folder
    /// beside it, swapped in at the end. An existing one may hold only a comparison's
    /// outputs (report.*, plans.json, stage folders of CSV, SVG and PNG files).
    #[arg(long, default_value = "out/compare")]
    out: PathBuf,
    /// The models to run, comma-separated (default: every registered model).
    #[arg(long, value_delimiter = ',')]
    models: Option<Vec<String>>,
    /// The model every other is judged against (default: the first of --models).
    #[arg(long)]
    reference: Option<String>,
    /// Tip-position tolerance between the models, m (model.md §7: 1e-3).
    #[arg(long)]
    tip_tol: Option<f64>,
    /// Joint-angle tolerance between the models, deg (model.md §7: 0.1).
    #[arg(long)]
    joint_tol: Option<f64>,
    /// Tolerance on a collision interval's start and end, s (model.md §7: 0.1).
    #[arg(long)]
    interval_tol: Option<f64>,
    /// Also write report.json here; `-`: standard output, and nothing else there.
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    /// An outside tool's run, judged like a model against every other: NAME=FILE, or
    /// NAME=FILE@STAGE when more than one stage is compared (repeatable). The file needs
    /// t, base_x, base_y, base_angle, q1 … qn at any sampling covering the stage; with
    /// base_vx, base_vy, base_omega, dq1 … dqn its momentum is judged too (docs/model.md §10).
    #[arg(long = "with", value_name = "NAME=FILE[@STAGE]")]
    with: Vec<String>,
    #[command(flatten)]
    read: ColumnArgs,
    /// Add the convergence study to the rigid model (pad stiffness, Rapier step) over the
    /// first S seconds of the first stage compared, as a figure of the report.
    #[arg(long, value_name = "S")]
    convergence: Option<f64>,
}

impl CompareArgs {
    /// The criteria's tolerances of the flags, each a finite number > 0.
    fn tolerances(&self) -> Result<judge::Tolerances, Failure> {
        judge::Tolerances::given(self.tip_tol, self.joint_tol, self.interval_tol, ["--tip-tol", "--joint-tol", "--interval-tol"])
            .map_err(bad)
    }
}

/// Checks everything, plans, runs and judges ([`app::compare`]), writes the outputs; the
/// exit code of the results.
pub fn run(ctx: &Ctx, a: &CompareArgs) -> Result<i32, Failure> {
    let s = a.scenario.load(ctx)?;
    let with = parse_with(&a.with)?;
    claim_outputs(ctx, a, &with)?;
    let stages = (a.stage != "all").then(|| vec![a.stage.clone()]);
    if let Some(d) = a.convergence {
        space_robot::check_duration("--convergence", d, s.sample_interval, s.duration, ctx.limits()).map_err(bad)?;
    }
    let tolerances = a.tolerances()?;
    // The provenance holds the scenario as given; the planned schedules are in the report.
    let prov = ctx.provenance(&s);
    let read = a.read.read_options()?;
    let bars = Bars::new(ctx, false);
    let req = app::CompareRequest {
        scenario: &s,
        stages: stages.as_deref(),
        models: a.models.as_deref(),
        reference: a.reference.as_deref(),
        tolerances,
        knobs: a.solver.knobs(),
        external: &with,
        read: &read,
    };
    let outcome = app::compare(&ctx.env(&bars), &req);
    bars.finish()?;
    let app::CompareOutcome { results, planned: s, plans, .. } = outcome.map_err(failure)?;
    if ctx.human() {
        crate::context::out(format_args!("{}", report::text_summary(&results)))?;
    }
    let first = stages.as_ref().map_or_else(|| s.stages[0].name.clone(), |v| v[0].clone());
    write_outputs(ctx, a, &s, &first, &results, &prov, &plans)?;
    Ok(judge::exit_code(&results))
}

/// Claims every path the flags name, and checks that `--out` may be replaced.
fn claim_outputs(ctx: &Ctx, a: &CompareArgs, with: &[judge::ExternalSpec]) -> Result<(), Failure> {
    let mut paths = vec![
        (Input, "--scenario", a.scenario.scenario.as_deref()),
        (Folder, "--out", Some(a.out.as_path())),
        (Output, "--json", a.json.as_deref()),
        (Input, "--columns", a.read.columns.as_deref()),
    ];
    paths.extend(with.iter().map(|w| (Input, "--with", Some(w.file.as_path()))));
    claim_paths(&paths)?;
    report::check_comparison_folder(&a.out).map_err(classed)?;
    if let Some(path) = &a.json {
        claim_target(ctx, path)?;
    }
    Ok(())
}

/// Runs the convergence study when asked, then writes the report folder and `--json`.
fn write_outputs(
    ctx: &Ctx,
    a: &CompareArgs,
    s: &Scenario,
    first: &str,
    results: &[judge::StageResult],
    prov: &Provenance,
    plans: &[Plan],
) -> Result<(), Failure> {
    let mut extra = Vec::new();
    if let Some(d) = a.convergence {
        let study = studies::convergence::run(s, first, d, ctx.limits()).map_err(classed)?;
        if ctx.human() {
            crate::context::out(format_args!("{}", study.to_markdown()))?;
        }
        extra.push(study.figure().map_err(classed)?);
    }
    let files = report::write_comparison(&a.out, s, results, prov, &extra, plans).map_err(classed)?;
    say!(ctx, "wrote {} files; open {}", files.len(), a.out.join("report.html").display());
    if let Some(path) = &a.json {
        write_json(ctx, path, &report::json::report(s, results, prov))?;
    }
    Ok(())
}

/// Splits every `--with NAME=FILE[@STAGE]` (a last `@` followed by a name without `/`
/// starts the stage).
fn parse_with(values: &[String]) -> Result<Vec<judge::ExternalSpec>, Failure> {
    values
        .iter()
        .map(|v| {
            let (name, rest) = v.split_once('=').ok_or_else(|| bad_msg(format!("--with {v}: expected NAME=FILE or NAME=FILE@STAGE")))?;
            let (file, stage) = match rest.rsplit_once('@') {
                Some((f, st)) if !st.is_empty() && !st.contains('/') => (f, Some(st.to_string())),
                _ => (rest, None),
            };
            if file.is_empty() {
                return Err(bad_msg(format!("--with {v}: no file")));
            }
            Ok(judge::ExternalSpec { name: name.into(), file: file.into(), stage, label: None })
        })
        .collect()
}

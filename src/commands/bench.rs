//! `xcheck bench`: the work-precision study, or with `--convergence` / `--scale` those
//! studies (the `studies` crate); progress per run, markdown on stdout, files in `--out`.

use std::path::{Path, PathBuf};

use clap::Args;
use space_robot::PathRole::{Folder, Input};

use crate::args::ScenarioArgs;
use crate::context::{Ctx, say};
use crate::exit::{Failure, bad, bad_msg, classed};
use crate::paths::claim_paths;
use crate::progress::with_count_bar;

/// The flags of `xcheck bench`.
#[derive(Args)]
pub struct BenchArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Stage to run.
    #[arg(long, default_value = "III")]
    stage: String,
    /// Output directory.
    #[arg(long, default_value = "out/bench")]
    out: PathBuf,
    /// Runs per setting (the wall time is their median; with --scale the least is kept).
    #[arg(long, default_value_t = 3)]
    repeats: usize,
    /// A few settings only (a quick look; the full study takes minutes).
    #[arg(long)]
    quick: bool,
    /// Instead: the convergence study to the rigid model (pad stiffness, Rapier step)
    /// over the first S seconds of the stage.
    #[arg(long, value_name = "S")]
    convergence: Option<f64>,
    /// Instead: the scaling study (BENCHMARKS.md): the stage of `xcheck scenario --links
    /// N` for every N of --links and every model of --models; the least in-process time
    /// of --repeats runs (the simulate call plus its CSV text), per simulated second, the
    /// tip error, the fitted exponent of time ∝ N^p; writes scale.{csv,md,json,png,svg}.
    #[arg(long, conflicts_with_all = ["convergence", "quick", "scenario"])]
    scale: bool,
    #[command(flatten)]
    scale_args: ScaleArgs,
}

/// The flags of `xcheck bench --scale` (with `--stage`, `--repeats` and `--out` of `bench`).
#[derive(Args, Clone)]
struct ScaleArgs {
    /// Link counts, comma-separated, each a multiple of 6 within the links limit (default:
    /// 6,12,24,48,96).
    #[arg(long, value_delimiter = ',', value_name = "N,N,…", requires = "scale")]
    links: Option<Vec<usize>>,
    /// The models, comma-separated (default: every registered model).
    #[arg(long, value_delimiter = ',', requires = "scale")]
    models: Option<Vec<String>>,
    /// Simulate only the first S seconds of the stage (default: all 60 s).
    #[arg(long, value_name = "S", requires = "scale")]
    duration: Option<f64>,
    /// Relative tolerance of the timed ODE runs (BDF).
    #[arg(long, default_value = "5e-7", requires = "scale")]
    rtol: f64,
    /// Absolute tolerance of the timed ODE runs (BDF).
    #[arg(long, default_value = "5e-9", requires = "scale")]
    atol: f64,
    /// Run Rapier only up to N links (one run at 96 links takes minutes).
    #[arg(long, value_name = "N", default_value_t = studies::scale::RAPIER_MAX_LINKS, requires = "scale")]
    rapier_max_links: usize,
}

/// Runs the study asked for.
pub fn run(ctx: &Ctx, a: &BenchArgs) -> Result<i32, Failure> {
    if a.scale {
        return scale(ctx, a);
    }
    let s = a.scenario.load(ctx)?;
    if s.stage(&a.stage).map_err(bad)?.is_auto() {
        return Err(bad_msg(format!("--stage = {}: plan it first (xcheck plan) and paste the schedule into the scenario", a.stage)));
    }
    claim_paths(&[(Input, "--scenario", a.scenario.scenario.as_deref()), (Folder, "--out", Some(&a.out))])?;
    if let Some(d) = a.convergence {
        space_robot::check_target(&a.out.join("convergence.md")).map_err(classed)?;
        let study = studies::convergence::run(&s, &a.stage, d, ctx.limits()).map_err(classed)?;
        return study_outputs(ctx, &study.to_markdown(), study.write(&a.out, &ctx.provenance(&s)), &a.out);
    }
    use studies::work_precision::{StudyPlan, run_study};
    let mut plan = if a.quick { StudyPlan::quick(&a.stage) } else { StudyPlan::full(&a.stage) }.within(ctx.limits());
    if !(1..=100).contains(&a.repeats) {
        return Err(bad_msg(format!("--repeats = {}: must lie in 1..=100 (the wall time is their median)", a.repeats)));
    }
    plan.repeats = a.repeats;
    space_robot::check_target(&a.out.join("study.csv")).map_err(classed)?;
    let study = with_count_bar(ctx, plan.settings.len() + 1, "study", |p| run_study(&s, &plan, p))?;
    study_outputs(ctx, &study.to_markdown(), study.write(&a.out, &ctx.provenance(&s)), &a.out)
}

/// `--scale`: the flags into a [`studies::scale::ScalePlan`], checked before anything runs.
fn scale(ctx: &Ctx, a: &BenchArgs) -> Result<i32, Failure> {
    use studies::scale::{ScalePlan, run};
    let f = &a.scale_args;
    let defaults = ScalePlan {
        registry: ctx.registry().clone(),
        models: ctx.registry().ids().iter().map(|s| s.to_string()).collect(),
        ..ScalePlan::default()
    };
    let plan = ScalePlan {
        links: f.links.clone().unwrap_or(defaults.links.clone()),
        models: f.models.clone().unwrap_or(defaults.models.clone()),
        stage: a.stage.clone(),
        duration: f.duration,
        tolerances: engine::integrate::Tolerances::new(f.rtol, f.atol),
        repeats: a.repeats,
        rapier_max_links: f.rapier_max_links,
        limits: *ctx.limits(),
        ..defaults
    };
    plan.check().map_err(bad)?;
    let base = plan.base_scenario().map_err(bad)?;
    space_robot::check_target(&a.out.join("scale.csv")).map_err(classed)?;
    let study = with_count_bar(ctx, plan.run_count(), "scale", |p| run(&plan, p))?;
    study_outputs(ctx, &study.to_markdown(), study.write(&a.out, &ctx.provenance(&base)), &a.out)
}

/// Prints a study's markdown (unless quiet) and says where its files went.
fn study_outputs(ctx: &Ctx, markdown: &str, written: Result<Vec<PathBuf>, judge::CompareError>, out: &Path) -> Result<i32, Failure> {
    if ctx.human() {
        crate::context::out(format_args!("{markdown}"))?;
    }
    let files = written.map_err(classed)?;
    say!(ctx, "wrote {} files in {}", files.len(), out.display());
    Ok(0)
}

//! Command-line parsing and the subcommands. Errors are reported as one line on stderr.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use space_robot::PathRole::{Folder, Input, Output};
use space_robot::Scenario;
use space_robot::run::RunOutput;
use space_robot::summary::RunSummary;

use crate::outputs::say;

/// Cross-check a bond-graph and a Rapier model of a reconfigurable free-floating space robot.
#[derive(Parser)]
#[command(name = "xcheck", version, about, after_help = EXIT_CODES)]
struct Cli {
    /// Raise a work budget, KEY=VALUE: samples (rows per stage, default 200000), links
    /// (128), vertices (per obstacle polygon, 1000), steps (fixed steps per run, 5e7), rhs
    /// (right-hand-side evaluations of an adaptive run per simulated second, 2e6).
    #[arg(long = "limit", global = true, value_name = "KEY=VALUE")]
    limits: Vec<String>,
    /// No progress and no human-readable summary on stdout (errors still go to stderr).
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

/// The exit-code scheme of every command.
pub const EXIT_CODES: &str = "Exit codes (every command):
  0  success: models agree, every run certified clear by the exact audit, planned, valid
  1  a negative finding: models disagree, a contact found, a span the audit cannot
     certify, no clear plan
  2  bad input: scenario, trajectory, flag, unusable output path
  3  runtime failure: a simulation diverged, an I/O error while writing";

#[derive(Subcommand)]
enum Command {
    /// Print the built-in paper scenario as TOML.
    Scenario {
        /// Print the paper scenario with an automatic stage `auto` instead.
        #[arg(long)]
        auto: bool,
        /// Print the paper scenario with an automatic stage and one moving obstacle instead.
        #[arg(long, conflicts_with = "auto")]
        moving: bool,
        /// Print the paper scenario with its arm cut into N equal links (N a multiple of 6;
        /// 3 m and 6 kg in all, the same obstacles, path and stages): the scaling study's.
        #[arg(long, value_name = "N", conflicts_with_all = ["auto", "moving"])]
        links: Option<usize>,
    },
    /// Plan the automatic stages (schedule = "auto") of a scenario and print their schedules.
    Plan {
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
        /// Model of the look-ahead simulations.
        #[arg(long, value_enum, default_value_t = PlannerModel::Rigid)]
        planner_model: PlannerModel,
    },
    /// Validate a scenario file (exit 0, or 2 with the problem).
    Check {
        /// The scenario file.
        file: PathBuf,
    },
    /// Run one model on one stage and write the trajectory CSV.
    Simulate(SimulateArgs),
    /// Run every model on every stage (or one), compare, audit, and write the report.
    Compare(CompareArgs),
    /// Audit any tool's trajectory CSV with the exact shapes, between samples too (exit 0
    /// certified clear, 1 a contact or a span not certified, 2 bad input, 3 I/O failure).
    Audit(AuditArgs),
    /// Work-precision study: every integrator and Rapier step against one reference.
    Bench {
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
    },
    /// Print the bond graph of the scenario's robot (elements, bonds, causality).
    Bondgraph {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// As Graphviz DOT (render with `dot -Tsvg`).
        #[arg(long)]
        dot: bool,
        /// Only the part at this joint (its pad, rotation, torque and the two bodies).
        #[arg(long)]
        joint: Option<usize>,
    },
    /// Validation campaign: every case of a sweep file, judged and audited; `merge` joins
    /// shard folders, `report` writes one case's full report.
    Sweep(crate::sweep_cli::SweepArgs),
}

/// Which model to run.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
pub enum ModelKind {
    /// The bond graph with soft pads (model.md §6).
    Bondgraph,
    /// The rapier2d-f64 multibody.
    Rapier,
    /// The rigid reference: reduced coordinates, no pads (articulated-body algorithm).
    Rigid,
}

/// Model of the planner's look-ahead simulations.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug, Default)]
pub enum PlannerModel {
    /// The rigid reference (default, faster). Its plans can differ from the bond graph's: on
    /// the paper's automatic stage the switch times agree but it picks 4-5 and 1-5 where the
    /// bond graph picks 4-6 and 1-6.
    #[default]
    Rigid,
    /// The bond graph with soft pads.
    Bondgraph,
}

/// Bond-graph integrators.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
pub enum IntegratorKind {
    /// Adaptive BDF (stiff; default).
    Bdf,
    /// Adaptive ESDIRK3(4) (stiff).
    Esdirk34,
    /// Adaptive explicit Tsit5(4).
    Tsit45,
    /// Fixed-step RK4 (needs --dt).
    Rk4,
}

#[derive(Args, Clone)]
struct ScenarioArgs {
    /// Scenario file (default: the built-in paper scenario).
    #[arg(long)]
    scenario: Option<PathBuf>,
}

impl ScenarioArgs {
    fn load(&self) -> Result<Scenario, Failure> {
        match &self.scenario {
            Some(p) => load(p),
            None => builtin(Scenario::paper()),
        }
    }
}

/// The flags of `xcheck bench --scale` (with `--stage`, `--repeats` and `--out` of `bench`).
#[derive(Args, Clone)]
struct ScaleArgs {
    /// Link counts, comma-separated, each a multiple of 6 within the links limit (default:
    /// 6,12,24,48,96).
    #[arg(long, value_delimiter = ',', value_name = "N,N,…", requires = "scale")]
    links: Option<Vec<usize>>,
    /// The models, comma-separated (default: every built-in model).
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

#[derive(Args, Clone)]
struct SolverArgs {
    /// Bond-graph integrator.
    #[arg(long, value_enum, default_value_t = IntegratorKind::Bdf)]
    integrator: IntegratorKind,
    /// Step, s: RK4's fixed step (default 5e-6) or Rapier's time step (default 1e-3).
    /// Refused when nothing run takes it (an adaptive integrator without Rapier).
    #[arg(long)]
    dt: Option<f64>,
    /// Relative tolerance of the adaptive integrators, in [1e-13, 1e-2].
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Absolute tolerance of the adaptive integrators (m, rad, kg m/s), in [1e-15, 1e-3].
    #[arg(long, default_value_t = 1e-10)]
    atol: f64,
    /// Rapier solver substeps per step.
    #[arg(long, default_value_t = 1)]
    substeps: usize,
}

#[derive(Args)]
struct SimulateArgs {
    /// The model.
    #[arg(long, value_enum)]
    model: ModelKind,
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

#[derive(Args)]
struct AuditArgs {
    /// The trajectory CSV, or `-` for standard input. Needs `t, base_x, base_y, base_angle,
    /// q1 … qn`; our other columns (tip_x, clearance_1, …) are checked when present.
    trajectory: PathBuf,
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Write the audit as JSON, with its provenance; `-`: standard output, and nothing else
    /// there.
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    /// Our column name = the file's, e.g. `--column q1=theta1` (repeatable; overrides --columns).
    #[arg(long = "column", value_name = "OURS=THEIRS")]
    column: Vec<String>,
    /// A TOML file of such pairs, one `q1 = "theta1"` per line.
    #[arg(long, value_name = "FILE")]
    columns: Option<PathBuf>,
    /// base_angle and q1 … qn are in degrees.
    #[arg(long)]
    degrees: bool,
    /// q1 … qn are absolute link angles ψ_i = φ + θ_1 + … + θ_i, not relative joint angles.
    #[arg(long)]
    absolute_angles: bool,
}

#[derive(Args)]
struct CompareArgs {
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
    /// The models to run, comma-separated (default: every built-in model).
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
    /// Add the convergence study to the rigid model (pad stiffness, Rapier step) over the
    /// first S seconds of the first stage compared, as a figure of the report.
    #[arg(long, value_name = "S")]
    convergence: Option<f64>,
}

/// Failure classes, mapped to exit codes (a negative finding is not a failure: the command
/// returns `Ok(1)`).
pub enum Failure {
    /// Exit 2.
    BadInput(anyhow::Error),
    /// Exit 3.
    Runtime(anyhow::Error),
    /// Exit 1, with a message: e.g. no clear plan.
    Negative(anyhow::Error),
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure::Runtime(e.into())
    }
}

fn bad(e: impl Into<anyhow::Error>) -> Failure {
    Failure::BadInput(e.into())
}

/// An unusable output path is bad input (2); writing failing midway is a runtime failure (3).
fn write_failure(e: space_robot::OutputError) -> Failure {
    if e.is_bad_input() { bad(e) } else { Failure::Runtime(e.into()) }
}

/// Runs the command line on `args` (the program's name first); returns the exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let mut limits = space_robot::Limits::default();
    for l in &cli.limits {
        if let Err(e) = limits.set(l) {
            eprintln!("error: {e}");
            return 2;
        }
    }
    LIMITS.set(limits).ok();
    space_robot::integrate::set_rhs_budget(limits.max_rhs_per_second);
    crate::outputs::set_quiet(cli.quiet);
    let result = match cli.command {
        Command::Scenario { auto, moving, links: Some(n) } if !auto && !moving => scenario_links(n),
        Command::Scenario { auto, moving, .. } => {
            print!(
                "{}",
                match (auto, moving) {
                    (_, true) => space_robot::scenario::PAPER_MOVING_TOML,
                    (true, false) => space_robot::scenario::PAPER_AUTO_TOML,
                    (false, false) => space_robot::scenario::PAPER_TOML,
                }
            );
            Ok(0)
        }
        Command::Plan { scenario, stage, json, planner_model } => {
            plan(scenario.as_deref(), stage.as_deref(), json.as_deref(), planner_model)
        }
        Command::Check { file } => check(&file),
        Command::Simulate(a) => simulate(&a),
        Command::Bondgraph { scenario, dot, joint } => bondgraph(&scenario, dot, joint),
        Command::Compare(a) => compare(&a),
        Command::Bench { stage, out, repeats, scale: true, scale_args, .. } => scale(&scale_args, &stage, &out, repeats),
        Command::Bench { scenario, stage, out, convergence: Some(d), .. } => convergence(&scenario, &stage, &out, d),
        Command::Bench { scenario, stage, out, repeats, quick, .. } => bench(&scenario, &stage, &out, repeats, quick),
        Command::Audit(a) => audit(&a),
        Command::Sweep(a) => crate::sweep_cli::sweep(&a, limits),
    };
    match result {
        Ok(code) => code,
        Err(Failure::BadInput(e)) => {
            eprintln!("error: {e:#}");
            2
        }
        Err(Failure::Runtime(e)) => {
            eprintln!("error: {e:#}");
            3
        }
        Err(Failure::Negative(e)) => {
            eprintln!("{e:#}");
            1
        }
    }
}

/// The budgets of this invocation (`--limit`).
static LIMITS: std::sync::OnceLock<space_robot::Limits> = std::sync::OnceLock::new();

fn limits() -> space_robot::Limits {
    LIMITS.get().copied().unwrap_or_default()
}

/// Prints the paper scenario with `n` links.
fn scenario_links(n: usize) -> Result<i32, Failure> {
    print!("{}", Scenario::paper_links_with(n, &limits()).map_err(bad)?.to_toml_string());
    Ok(0)
}

/// A built-in scenario, checked against this invocation's limits like a file (a lowered
/// `--limit` refuses it as it would refuse the same file).
fn builtin(s: Scenario) -> Result<Scenario, Failure> {
    s.validate_with(&limits()).map_err(|e| bad(anyhow::Error::new(e).context("the built-in scenario")))?;
    Ok(s)
}

/// Loads a scenario file within this invocation's limits.
fn load(path: &Path) -> Result<Scenario, Failure> {
    Scenario::from_file_with(path, &limits()).map_err(|e| if e.is_out_of_memory() { Failure::Runtime(e.into()) } else { bad(e) })
}

/// Plans every automatic stage of `s` (or only `only`), printing progress and the result.
pub fn plan_stages(s: &Scenario, only: Option<&str>, planner: PlannerModel) -> Result<Vec<space_robot::planner::Plan>, Failure> {
    let (plans, failure) = plan_every_stage(s, only, planner);
    failure.map_or(Ok(plans), Err)
}

/// Plans every automatic stage of `s` (or only `only`): the plans, a stage without a clear
/// schedule giving its least-bad one (with its contacts), and the first failure.
fn plan_every_stage(s: &Scenario, only: Option<&str>, planner: PlannerModel) -> (Vec<space_robot::planner::Plan>, Option<Failure>) {
    let (rigid, bond_graph) = match planner {
        PlannerModel::Rigid => (Some(rigid_model::RigidModel::new(s)), None),
        PlannerModel::Bondgraph => (None, Some(bondgraph_model::BondGraphModel::new(s))),
    };
    let mut plans = Vec::new();
    let mut failure = None;
    for (st, strategy) in s.stages.iter().filter_map(|st| Some((st, st.strategy()?))).filter(|(st, _)| only.is_none_or(|o| o == st.name)) {
        let pb = progress_bar(s.duration, &format!("planning {}", st.name));
        let progress = |t: f64| pb.set_position((t * 100.0).round() as u64);
        let method = space_robot::integrate::Method::default();
        let p = match (&rigid, &bond_graph) {
            (Some(m), _) => judge::plan::plan_certified(m, &st.name, strategy, method, &Default::default(), &progress),
            (_, Some(m)) => judge::plan::plan_certified(m, &st.name, strategy, method, &Default::default(), &progress),
            (None, None) => unreachable!("one planner model is built"),
        };
        pb.finish_and_clear();
        let clear = p.is_ok();
        let p = match p {
            Ok(p) => p,
            Err(e) => {
                let least_bad = e.fallback().cloned();
                let context = if least_bad.is_some() { "no clear plan for stage" } else { "planning stage" };
                let e = anyhow::Error::new(e).context(format!("{context} {}", st.name));
                failure.get_or_insert(if least_bad.is_some() { Failure::Negative(e) } else { Failure::Runtime(e) });
                match least_bad {
                    Some(p) => p,
                    None => continue,
                }
            }
        };
        let by = match p.found_by {
            space_robot::planner::FoundBy::Greedy => "planned by the greedy planner",
            space_robot::planner::FoundBy::Search => "planned by the search",
            space_robot::planner::FoundBy::LeastBad => "no clear schedule; the least-bad one found",
        };
        let audit = if clear || p.found_by == space_robot::planner::FoundBy::LeastBad { "" } else { ", NOT certified by the exact audit" };
        say!("stage {}: {by}{audit} in {:.2} s ({} look-aheads)", st.name, p.wall_time, p.simulations);
        for d in &p.decisions {
            say!("  {:6.2} s: {}-{} -> {}-{} ({})", d.t, d.from[0], d.from[1], d.to[0], d.to[1], d.reason);
        }
        say!("  {}", p.toml_line());
        plans.push(p);
    }
    (plans, failure)
}

/// The scenario with every automatic stage replaced by its plan.
pub fn with_plans(s: &Scenario, plans: &[space_robot::planner::Plan]) -> Scenario {
    judge::plan::splice_all(s, plans)
}

fn plan(scenario: Option<&Path>, stage: Option<&str>, json: Option<&Path>, planner: PlannerModel) -> Result<i32, Failure> {
    let s = match scenario {
        Some(p) => load(p)?,
        None => builtin(Scenario::paper_auto())?,
    };
    if let Some(name) = stage {
        let st = s.stage(name).map_err(bad)?;
        if !st.is_auto() {
            return Err(bad(anyhow::anyhow!("--stage = {name}: that stage has a given schedule, not schedule = \"auto\"")));
        }
    }
    claim_paths(&[(Input, "--scenario", scenario), (Output, "--json", json)])?;
    if let Some(path) = json {
        claim_json_target(path)?;
    }
    let (plans, failure) = plan_every_stage(&s, stage, planner);
    if plans.is_empty() && failure.is_none() {
        return Err(bad(anyhow::anyhow!("the scenario has no stage with schedule = \"auto\"")));
    }
    // Without a clear schedule the JSON still carries every plan, the least-bad ones with
    // their contacts (found_by = least-bad), and the exit code says so.
    if let Some(path) = json.filter(|_| !plans.is_empty()) {
        let prov = crate::outputs::provenance(&s);
        write_json(path, &report::json::Document::new(&prov, report::json::Plans { plans: &plans }))?;
    }
    failure.map_or(Ok(0), Err)
}

fn bondgraph(scenario: &ScenarioArgs, dot: bool, joint: Option<usize>) -> Result<i32, Failure> {
    let s = scenario.load()?;
    let robot = space_robot::robot::Robot::from_scenario(&s);
    let mut g = bondgraph_model::graph::BondGraph::of_robot(&robot, s.pads.stiffness, s.pads.damping);
    g.check_causality()?;
    if let Some(j) = joint {
        if !(1..=robot.n).contains(&j) {
            return Err(bad(anyhow::anyhow!("--joint = {j}: must be in 1..{}", robot.n)));
        }
        g = g.around_joint(j);
    }
    if dot {
        print!("{}", g.to_dot());
    } else {
        println!("{} elements, {} bonds; causality consistent (all I and C integral)", g.elements.len(), g.bonds.len());
        for e in &g.elements {
            println!("  {:<28} {:?} {}", e.name, e.kind, e.parameter);
        }
    }
    Ok(0)
}

fn check(file: &Path) -> Result<i32, Failure> {
    let s = load(file)?;
    say!(
        "{}: valid scenario '{}' ({} links, {} obstacles, stages {})",
        file.display(),
        s.name,
        s.n_links(),
        s.obstacles.len(),
        s.stages.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
    );
    Ok(0)
}

/// A progress bar over simulated time, drawn only on a terminal.
pub fn progress_bar(duration: f64, label: &str) -> ProgressBar {
    bar_in(None, duration, label)
}

/// A progress bar over simulated time, drawn in `multi` if given (else on stderr).
fn bar_in(multi: Option<&indicatif::MultiProgress>, duration: f64, label: &str) -> ProgressBar {
    let len = (duration * 100.0).round() as u64;
    // Styled while hidden, so nothing is drawn before it has its place.
    let pb = ProgressBar::with_draw_target(Some(len), indicatif::ProgressDrawTarget::hidden());
    if crate::outputs::quiet() {
        return pb;
    }
    pb.set_style(ProgressStyle::with_template("{prefix:>22} [{bar:40}] {msg} ({elapsed})").expect("valid template").progress_chars("=> "));
    pb.set_prefix(label.to_string());
    match multi {
        Some(m) => m.add(pb),
        None => {
            pb.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            pb
        }
    }
}

/// The bond-graph method and Rapier step of the command line for a stage of `s`: Rapier's
/// default step comes from the scenario ([`rapier_model::StepSettings::for_stage`]); a given
/// step beyond the explicit stability limit is warned about. Fixed-step work beyond the
/// `steps` budget, tolerances out of their bounds and a `--dt` that nothing run takes
/// (`rapier`: whether Rapier runs) are refused.
fn methods(
    solver: &SolverArgs,
    s: &Scenario,
    stage: Option<&str>,
    rapier: bool,
) -> Result<(bondgraph_model::Method, rapier_model::StepSettings), Failure> {
    let tol = bondgraph_model::Tolerances { rtol: solver.rtol, atol: solver.atol };
    let method = match solver.integrator {
        IntegratorKind::Bdf => bondgraph_model::Method::Bdf(tol),
        IntegratorKind::Esdirk34 => bondgraph_model::Method::Esdirk34(tol),
        IntegratorKind::Tsit45 => bondgraph_model::Method::Tsit45(tol),
        IntegratorKind::Rk4 => bondgraph_model::Method::Rk4 { dt: solver.dt.unwrap_or(5e-6) },
    };
    method.check(s.sample_interval).map_err(bad)?;
    if let Some(dt) = solver.dt
        && !rapier
        && solver.integrator != IntegratorKind::Rk4
    {
        return Err(bad(anyhow::anyhow!(
            "--dt = {dt}: --integrator {} chooses its own steps and nothing else run takes one; set its accuracy with --rtol and --atol, or use --integrator rk4 (a fixed step) or the rapier model",
            method.label().split(' ').next().unwrap_or("")
        )));
    }
    let max_steps = limits().max_steps;
    if let bondgraph_model::Method::Rk4 { dt } = method
        && dt > 0.0
        && s.duration / dt > max_steps as f64
    {
        return Err(bad(anyhow::anyhow!(
            "--dt = {dt}: RK4 needs {:.3e} steps for {} s, over the limit of {max_steps} (raise it with --limit steps=N)",
            s.duration / dt,
            s.duration
        )));
    }
    let model = space_robot::Model::new(s);
    let pairs = stage_pairs(s, stage);
    let mut step = rapier_model::StepSettings::for_stage(&model, &pairs);
    step.substeps = solver.substeps;
    step.max_steps = max_steps;
    if let Some(dt) = solver.dt
        && !(dt > 0.0 && dt.is_finite())
    {
        return Err(bad(anyhow::anyhow!("--dt = {dt:e}: must be a finite number > 0")));
    }
    if let Some(dt) = if solver.integrator == IntegratorKind::Rk4 { None } else { solver.dt.filter(|_| rapier) } {
        let limit = rapier_model::stability_limit(&model, &pairs);
        if dt > limit {
            eprintln!(
                "warning: --dt = {dt} s is beyond the explicit tip controller's stability limit 2 m_eff/K_D = {limit:.3e} s of this scenario; Rapier will likely diverge (default here: {:.3e} s)",
                step.dt
            );
        }
        step.dt = dt;
    }
    Ok((method, step))
}

/// Every active pair the stage (or, with `None`, every stage) can drive: its schedule's
/// pairs, or every pair for an automatic stage.
fn stage_pairs(s: &Scenario, stage: Option<&str>) -> Vec<[usize; 2]> {
    let n = s.n_links();
    let all: Vec<[usize; 2]> = (1..=n).flat_map(|a| (a + 1..=n).map(move |b| [a, b])).collect();
    let mut pairs = Vec::new();
    for st in s.stages.iter().filter(|st| stage.is_none_or(|name| name == st.name)) {
        match st.switches() {
            Some(sw) => pairs.extend(sw.iter().map(|e| space_robot::control::sorted(e.active))),
            None => pairs.extend(all.iter().copied()),
        }
    }
    pairs.sort();
    pairs.dedup();
    pairs
}

/// Maps a comparison error to an exit class: bad input (2) or a runtime failure (3).
pub(crate) fn compare_failure(e: judge::CompareError) -> Failure {
    match &e {
        judge::CompareError::Output(o) | judge::CompareError::Trajectory(space_robot::TrajectoryError::Output(o)) => {
            if o.is_bad_input() {
                bad(e)
            } else {
                Failure::Runtime(e.into())
            }
        }
        judge::CompareError::Simulation { source, .. } if source.is_runtime() => Failure::Runtime(e.into()),
        judge::CompareError::Plot { .. } => Failure::Runtime(e.into()),
        _ => bad(e),
    }
}

fn compare(a: &CompareArgs) -> Result<i32, Failure> {
    let s = a.scenario.load()?;
    claim_paths(&[
        (Input, "--scenario", a.scenario.scenario.as_deref()),
        (Folder, "--out", Some(&a.out)),
        (Output, "--json", a.json.as_deref()),
    ])?;
    report::check_comparison_folder(&a.out).map_err(compare_failure)?;
    if let Some(path) = &a.json {
        claim_json_target(path)?;
    }
    let stages: Option<Vec<String>> = (a.stage != "all").then(|| vec![a.stage.clone()]);
    if let Some(names) = &stages {
        s.stage(&names[0]).map_err(bad)?;
    }
    if let Some(d) = a.convergence {
        space_robot::check_duration("--convergence", d, s.sample_interval, s.duration, &limits()).map_err(bad)?;
    }
    let runs_rapier = a.models.as_ref().is_none_or(|m| m.iter().any(|id| id == "rapier"));
    let (method, step) = methods(&a.solver, &s, stages.as_ref().map(|v| v[0].as_str()), runs_rapier)?;
    // The provenance holds the scenario as given; the planned schedules are in the report.
    let prov = crate::outputs::provenance(&s);
    let plans = plan_stages(&s, stages.as_ref().map(|v| v[0].as_str()), PlannerModel::default())?;
    let s = with_plans(&s, &plans);
    if a.solver.integrator == IntegratorKind::Rk4 && a.solver.dt.is_some() {
        eprintln!("note: --dt sets RK4's step; Rapier keeps its default {} s", step.dt);
    }
    let mut tolerances = judge::Tolerances::default();
    for (key, value) in [("--tip-tol", a.tip_tol), ("--joint-tol", a.joint_tol), ("--interval-tol", a.interval_tol)] {
        if let Some(v) = value
            && !(v > 0.0 && v.is_finite())
        {
            return Err(bad(anyhow::anyhow!("{key} = {v}: must be a finite number > 0")));
        }
    }
    tolerances.tip = a.tip_tol;
    tolerances.joint_angle_deg = a.joint_tol;
    tolerances.interval_end = a.interval_tol.unwrap_or(tolerances.interval_end);
    let models = models_of(a, method, step)?;
    let ids: Vec<String> = models.iter().map(|m| m.id()).collect();
    let opts = judge::CompareOptions { models, tolerances, limits: limits(), ..Default::default() };
    let multi = indicatif::MultiProgress::new();
    let first = stages.as_ref().map_or(s.stages[0].name.clone(), |v| v[0].clone());
    let bars: Vec<(&str, ProgressBar)> =
        ids.iter().map(|m| (m.as_str(), bar_in(Some(&multi), s.duration, &format!("stage {first}, {m}")))).collect();
    let progress = |stage: &str, model: &str, t: f64| {
        if let Some((_, pb)) = bars.iter().find(|(m, _)| *m == model) {
            pb.set_prefix(format!("stage {stage}, {model}"));
            pb.set_position((t * 100.0).round() as u64);
        }
    };
    let results = judge::compare_all(&s, stages.as_deref(), &opts, &progress);
    bars.iter().for_each(|(_, pb)| pb.finish_and_clear());
    let results = results.map_err(compare_failure)?;
    if crate::outputs::human() {
        print!("{}", report::page::text_summary(&results));
    }
    let mut extra = Vec::new();
    if let Some(d) = a.convergence {
        let study = studies::convergence::run(&s, &first, d, &limits()).map_err(compare_failure)?;
        if crate::outputs::human() {
            print!("{}", study.to_markdown());
        }
        extra.push(study.figure().map_err(compare_failure)?);
    }
    let mut set = report::comparison_set(&a.out).map_err(compare_failure)?;
    report::stage_outputs_with(&mut set, &a.out, &s, &results, &prov, &extra).map_err(compare_failure)?;
    if !plans.is_empty() {
        // How each automatic schedule was chosen: decisions and every candidate's scores.
        let doc = report::json::Document::new(&prov, report::json::Plans { plans: &plans });
        set.add(&a.out.join("plans.json"), report::json::to_json(&doc).into_bytes()).map_err(write_failure)?;
    }
    let files = set.commit().map_err(write_failure)?;
    say!("wrote {} files; open {}", files.len(), a.out.join("report.html").display());
    if let Some(path) = &a.json {
        write_json(path, &report::json::report(&s, &results, &prov))?;
    }
    Ok(judge::exit_code(&results))
}

/// The models of `--models`, the reference (`--reference`) first, with the command line's
/// settings.
fn models_of(
    a: &CompareArgs,
    method: bondgraph_model::Method,
    step: rapier_model::StepSettings,
) -> Result<Vec<std::sync::Arc<dyn space_robot::simulator::Simulator>>, Failure> {
    let settings = judge::ModelSettings {
        rigid: rigid_model::RigidSimulator { method, ..Default::default() },
        bondgraph: bondgraph_model::BondGraphSimulator { method },
        rapier: rapier_model::RapierSimulator {
            dt: a.solver.dt.filter(|_| a.solver.integrator != IntegratorKind::Rk4),
            substeps: Some(step.substeps),
            max_steps: Some(step.max_steps),
        },
    };
    let mut ids: Vec<String> = a.models.clone().unwrap_or_else(|| judge::BUILTIN.iter().map(|s| s.to_string()).collect());
    if let Some(r) = &a.reference {
        if !ids.contains(r) {
            return Err(bad(anyhow::anyhow!("--reference = {r}: not among the models run ({})", ids.join(", "))));
        }
        ids.retain(|i| i != r);
        ids.insert(0, r.clone());
    }
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for id in &ids {
        if !seen.insert(id.clone()) {
            return Err(bad(anyhow::anyhow!("--models: {id} is named twice")));
        }
        let m = judge::builtin(id, &settings)
            .ok_or_else(|| bad(anyhow::anyhow!("--models: unknown model {id:?}; the models are {}", judge::BUILTIN.join(", "))))?;
        out.push(m);
    }
    if out.len() < 2 {
        return Err(bad(anyhow::anyhow!("--models: a comparison needs at least two models, got {}", ids.join(", "))));
    }
    Ok(out)
}

fn convergence(scenario: &ScenarioArgs, stage: &str, out: &Path, duration: f64) -> Result<i32, Failure> {
    let s = scenario.load()?;
    if s.stage(stage).map_err(bad)?.is_auto() {
        return Err(bad(anyhow::anyhow!("--stage = {stage}: plan it first (xcheck plan) and paste the schedule into the scenario")));
    }
    claim_paths(&[(Input, "--scenario", scenario.scenario.as_deref()), (Folder, "--out", Some(out))])?;
    space_robot::check_target(&out.join("convergence.md")).map_err(write_failure)?;
    let study = studies::convergence::run(&s, stage, duration, &limits()).map_err(compare_failure)?;
    if crate::outputs::human() {
        print!("{}", study.to_markdown());
    }
    let files = study.write(out, &crate::outputs::provenance(&s)).map_err(compare_failure)?;
    say!("wrote {} files in {}", files.len(), out.display());
    Ok(0)
}

fn bench(scenario: &ScenarioArgs, stage: &str, out: &Path, repeats: usize, quick: bool) -> Result<i32, Failure> {
    use studies::work_precision::{StudyPlan, run_study};
    let s = scenario.load()?;
    if s.stage(stage).map_err(bad)?.is_auto() {
        return Err(bad(anyhow::anyhow!("--stage = {stage}: plan it first (xcheck plan) and paste the schedule into the scenario")));
    }
    let mut plan = if quick { StudyPlan::quick(stage) } else { StudyPlan::full(stage) };
    if !(1..=100).contains(&repeats) {
        return Err(bad(anyhow::anyhow!("--repeats = {repeats}: must lie in 1..=100 (the wall time is their median)")));
    }
    plan.repeats = repeats;
    claim_paths(&[(Input, "--scenario", scenario.scenario.as_deref()), (Folder, "--out", Some(out))])?;
    space_robot::check_target(&out.join("study.csv")).map_err(write_failure)?;
    let study = with_count_bar(plan.settings.len() + 1, "study", |p| run_study(&s, &plan, p))?;
    study_outputs(&study.to_markdown(), study.write(out, &crate::outputs::provenance(&s)), out)
}

/// Runs a study under a [`count_bar`].
fn with_count_bar<S>(
    len: usize,
    prefix: &str,
    run: impl FnOnce(&dyn Fn(usize, &str)) -> Result<S, judge::CompareError>,
) -> Result<S, Failure> {
    let pb = count_bar(len, prefix);
    let study = run(&|i, label| {
        pb.set_position(i as u64);
        pb.set_message(label.to_string());
    });
    pb.finish_and_clear();
    study.map_err(compare_failure)
}

/// Prints a study's markdown (unless quiet) and says where its files went.
fn study_outputs(markdown: &str, written: Result<Vec<PathBuf>, judge::CompareError>, out: &Path) -> Result<i32, Failure> {
    if crate::outputs::human() {
        print!("{markdown}");
    }
    let files = written.map_err(compare_failure)?;
    say!("wrote {} files in {}", files.len(), out.display());
    Ok(0)
}

/// A progress bar over `len` runs of a study (`xcheck bench`, `--scale`), drawn only on a
/// terminal (hidden with `--quiet`); its message names the current run.
fn count_bar(len: usize, prefix: &str) -> ProgressBar {
    if crate::outputs::quiet() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len as u64);
    pb.set_style(
        ProgressStyle::with_template("{prefix:>12} [{bar:40}] {pos}/{len} {msg} ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    pb.set_prefix(prefix.to_string());
    // A run can take minutes (Rapier at 48 links): the elapsed time keeps moving meanwhile.
    pb.enable_steady_tick(std::time::Duration::from_secs(1));
    pb
}

/// `xcheck bench --scale`: the flags into a [`studies::scale::ScalePlan`], checked before
/// anything runs; progress per run; the outputs.
fn scale(a: &ScaleArgs, stage: &str, out: &Path, repeats: usize) -> Result<i32, Failure> {
    use studies::scale::{ScalePlan, run};
    let defaults = ScalePlan::default();
    let plan = ScalePlan {
        links: a.links.clone().unwrap_or(defaults.links),
        models: a.models.clone().unwrap_or(defaults.models),
        stage: stage.into(),
        duration: a.duration,
        tolerances: bondgraph_model::Tolerances { rtol: a.rtol, atol: a.atol },
        repeats,
        rapier_max_links: a.rapier_max_links,
        limits: limits(),
        ..defaults
    };
    plan.check().map_err(bad)?;
    let base = plan.base_scenario().map_err(bad)?;
    space_robot::check_target(&out.join("scale.csv")).map_err(write_failure)?;
    let study = with_count_bar(plan.run_count(), "scale", |p| run(&plan, p))?;
    study_outputs(&study.to_markdown(), study.write(out, &crate::outputs::provenance(&base)), out)
}

/// `xcheck audit`: streams the trajectory through the audit.
fn audit(a: &AuditArgs) -> Result<i32, Failure> {
    use judge::audit::{AuditSettings, audit_reader};
    use space_robot::trajectory::{ReadOptions, SampleReader};
    let io_failure = |e: &dyn std::fmt::Display| Err(Failure::Runtime(anyhow::anyhow!("{e}")));
    let s = a.scenario.load()?;
    claim_paths(&[
        (Input, "the trajectory", Some(&a.trajectory)),
        (Input, "--scenario", a.scenario.scenario.as_deref()),
        (Input, "--columns", a.columns.as_deref()),
        (Output, "--json", a.json.as_deref()),
    ])?;
    if let Some(path) = &a.json {
        claim_json_target(path)?;
    }
    let mut opts = ReadOptions { degrees: a.degrees, absolute_angles: a.absolute_angles, ..ReadOptions::default() };
    if let Some(path) = &a.columns {
        let text = match space_robot::scenario::read_small_text(path) {
            Ok(t) => t,
            Err(e) => return Err(bad(anyhow::anyhow!("--columns {}: {e}", path.display()))),
        };
        opts.add_columns_toml(&text).map_err(|e| bad(anyhow::Error::new(e).context(format!("--columns {}", path.display()))))?;
    }
    for c in &a.column {
        opts.add_column_arg(c).map_err(bad)?;
    }
    let (n, n_obs) = (s.n_links(), s.obstacles.len());
    let model = space_robot::Model::new(&s);
    let settings = AuditSettings::default();
    let result = if a.trajectory.as_os_str() == "-" {
        SampleReader::with_source(std::io::stdin().lock(), "standard input", n, n_obs, &opts)
            .map_err(judge::audit::AuditError::from)
            .and_then(|r| audit_reader(&model, r, &settings))
    } else {
        let name = a.trajectory.display().to_string();
        if a.trajectory.is_dir() {
            return Err(bad(anyhow::anyhow!("{name}: is a directory, not a trajectory CSV")));
        }
        match std::fs::File::open(&a.trajectory) {
            Ok(f) => SampleReader::with_source(f, &name, n, n_obs, &opts)
                .map_err(judge::audit::AuditError::from)
                .and_then(|r| audit_reader(&model, r, &settings)),
            Err(e) => return Err(bad(anyhow::anyhow!("{name}: {e}"))),
        }
    };
    let report = match result {
        Ok(r) => r,
        Err(e) if !e.is_bad_input() => return io_failure(&e),
        Err(e) => return Err(bad(e)),
    };
    if crate::outputs::human() {
        print!("{}", report.text());
    }
    if let Some(path) = &a.json {
        let prov = crate::outputs::provenance(&s);
        write_json(path, &report::json::Document::new(&prov, &report))?;
    }
    Ok(report.exit_code())
}

fn run_model(model: ModelKind, s: &Scenario, stage: &str, solver: &SolverArgs, pb: &ProgressBar) -> Result<RunOutput, Failure> {
    let st = s.stage(stage).map_err(bad)?;
    // Called at every sample: nothing when hidden, the message each 0.1 s of simulated time.
    let progress = |t: f64| {
        if pb.is_hidden() {
            return;
        }
        let pos = (t * 100.0).round() as u64;
        if pos / 10 != pb.position() / 10 {
            pb.set_message(format!("t = {t:5.2} s"));
        }
        pb.set_position(pos);
    };
    let (method, step) = methods(solver, s, Some(stage), model == ModelKind::Rapier)?;
    let out = match model {
        ModelKind::Bondgraph => bondgraph_model::simulate(&bondgraph_model::BondGraphModel::new(s), st, method, &progress),
        ModelKind::Rapier => rapier_model::simulate(&rapier_model::RapierModel::new(s), st, step, &progress),
        ModelKind::Rigid => space_robot::integrate::simulate(&rigid_model::RigidModel::new(s), st, method, &progress),
    };
    out.map_err(|e| match e {
        e if !e.is_runtime() => bad(e),
        e => Failure::Runtime(anyhow::Error::new(e).context(format!("{model:?} model, stage {stage}"))),
    })
}

fn simulate(a: &SimulateArgs) -> Result<i32, Failure> {
    let s = a.scenario.load()?;
    let prov = crate::outputs::provenance(&s);
    let stage = a.stage.clone().unwrap_or_else(|| s.stages[0].name.clone());
    let s =
        if s.stage(&stage).map_err(bad)?.is_auto() { with_plans(&s, &plan_stages(&s, Some(&stage), PlannerModel::default())?) } else { s };
    let label = format!("{} {stage}", format!("{:?}", a.model).to_lowercase());
    let model = format!("{:?}", a.model).to_lowercase();
    let path = a.out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!("{}-{}.csv", space_robot::file_name_part(&stage), space_robot::file_name_part(&model)))
    });
    if let Some(json) = &a.json
        && is_stdout(json)
        && is_stdout(&path)
    {
        return Err(bad(anyhow::anyhow!("--out - and --json -: only one of them can go to standard output")));
    }
    claim_paths(&[
        (Input, "--scenario", a.scenario.scenario.as_deref()),
        (Output, "--out", Some(&path)),
        (Output, "--json", a.json.as_deref()),
    ])?;
    space_robot::check_target(&path).map_err(write_failure)?;
    if is_stdout(&path) {
        crate::outputs::take_stdout();
    }
    if let Some(json) = &a.json {
        claim_json_target(json)?;
    }
    let pb = progress_bar(s.duration, &label);
    let out = run_model(a.model, &s, &stage, &a.solver, &pb);
    pb.finish_and_clear();
    let out = out?;
    let csv = out.trajectory.to_csv_parts().with_context(|| format!("writing {}", path.display()))?;
    space_robot::write_file_parts(&path, csv.into_iter().map(String::into_bytes).collect()).map_err(write_failure)?;
    let names: Vec<String> = s.obstacles.iter().map(|o| o.name.clone()).collect();
    let summary = RunSummary::of(&out.trajectory, &names);
    if crate::outputs::human() {
        print_summary(&label, &out, &summary);
        println!("wrote {}", path.display());
    }
    if let Some(json) = &a.json {
        write_json(json, &report::json::SimulateDocument::of(&prov, &model, &stage, &out, &summary))?;
    }
    Ok(0)
}

/// `-`: the output goes to standard output, which then carries nothing else of ours.
fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Refuses, before anything runs, an output that is an input or another output, or any path
/// inside an output folder, by file identity ([`space_robot::check_paths`]). Every command
/// passes every path it reads and writes.
fn claim_paths(paths: &[(space_robot::PathRole, &str, Option<&Path>)]) -> Result<(), Failure> {
    let given: Vec<(space_robot::PathRole, &str, &Path)> = paths.iter().filter_map(|&(r, l, p)| Some((r, l, p?))).collect();
    space_robot::check_paths(&given).map_err(write_failure)
}

/// Checks a `--json` target up front; `-` takes standard output from the human text.
fn claim_json_target(path: &Path) -> Result<(), Failure> {
    space_robot::check_target(path).map_err(write_failure)?;
    if is_stdout(path) {
        crate::outputs::take_stdout();
    }
    Ok(())
}

/// Writes a JSON document to `path` (`-`: standard output) and says so on a file.
fn write_json<T: serde::Serialize>(path: &Path, doc: &T) -> Result<(), Failure> {
    space_robot::write_file(path, report::json::to_json(doc).as_bytes()).map_err(write_failure)?;
    if !is_stdout(path) {
        say!("wrote {}", path.display());
    }
    Ok(())
}

/// One screen of numbers about a run.
pub fn print_summary(label: &str, out: &RunOutput, sum: &RunSummary) {
    let st = &out.stats;
    println!("{label}: {}", out.method);
    println!(
        "  steps {} (rejected {}), RHS evaluations {}, Jacobians {}, wall time {:.3} s ({:.3} s of it writing rows)",
        st.steps, st.rejected_steps, st.rhs_evals, st.jacobian_evals, st.wall_time, st.output_time
    );
    println!(
        "  tracking error: rms {:.3e} m, max {:.3e} m{}",
        sum.tracking_rms,
        sum.tracking_max,
        sum.tracking_lost_at
            .map_or(String::new(), |t| format!(", LOST at t = {t:.2} s (error > {} m)", space_robot::summary::LOST_TRACKING))
    );
    if let (Some(p), Some(l)) = (sum.max_linear_momentum, sum.max_angular_momentum) {
        println!("  momentum drift: max |P| {p:.3e} kg m/s, max |L| {l:.3e} kg m²/s");
    }
    for o in &sum.obstacles {
        println!(
            "  {}: pseudo<0 {}; along arm {}; exact clearance<0 {}; least clearance {:.4} m (at the samples; `xcheck audit` checks between them)",
            o.name,
            space_robot::intervals::describe(&o.pseudo),
            space_robot::intervals::describe(&o.pseudo_arm),
            space_robot::intervals::describe(&o.clearance),
            o.min_clearance
        );
    }
}

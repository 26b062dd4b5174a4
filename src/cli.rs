//! Command-line parsing and the subcommands. Errors are reported as one line on stderr.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use space_robot::Scenario;
use space_robot::run::RunOutput;
use space_robot::summary::RunSummary;

/// Cross-check a bond-graph and a Rapier model of a reconfigurable free-floating space robot.
#[derive(Parser)]
#[command(name = "xcheck", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the built-in paper scenario as TOML.
    Scenario {
        /// Print the paper scenario with an automatic stage `auto` instead.
        #[arg(long)]
        auto: bool,
    },
    /// Plan the automatic stages (schedule = "auto") of a scenario and print their schedules.
    Plan {
        /// Scenario file (default: the built-in paper scenario with its `auto` stage).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Only this stage.
        #[arg(long)]
        stage: Option<String>,
        /// Write the plans (schedules, decisions, candidates) as JSON.
        #[arg(long)]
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
    /// Run both models on every stage (or one), compare, audit, and write the report.
    Compare(CompareArgs),
    /// Audit any trajectory CSV (SPEC §10) with the exact shapes, between samples too.
    Audit {
        /// The trajectory.
        trajectory: PathBuf,
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Write the audit as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
    },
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
        /// Runs per setting (the wall time is their median).
        #[arg(long, default_value_t = 3)]
        repeats: usize,
        /// A few settings only (a quick look; the full study takes minutes).
        #[arg(long)]
        quick: bool,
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
}

/// Which model to run.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
pub enum ModelKind {
    /// The bond graph with soft pads (SPEC §6).
    Bondgraph,
    /// The rapier2d-f64 multibody.
    Rapier,
    /// The rigid reference: reduced coordinates, no pads (CRBA + RNEA).
    Rigid,
}

/// Model of the planner's look-ahead simulations.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug, Default)]
pub enum PlannerModel {
    /// The rigid reference (default: the same plans as the bond graph, faster).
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
    fn load(&self) -> Result<Scenario, space_robot::ScenarioError> {
        match &self.scenario {
            Some(p) => Scenario::from_file(p),
            None => Ok(Scenario::paper()),
        }
    }
}

#[derive(Args, Clone)]
struct SolverArgs {
    /// Bond-graph integrator.
    #[arg(long, value_enum, default_value_t = IntegratorKind::Bdf)]
    integrator: IntegratorKind,
    /// Step, s: RK4's fixed step (default 5e-6) or Rapier's time step (default 1e-3).
    #[arg(long)]
    dt: Option<f64>,
    /// Relative tolerance of the adaptive integrators.
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Absolute tolerance of the adaptive integrators.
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
    /// Output CSV (default: out/<stage>-<model>.csv).
    #[arg(long)]
    out: Option<PathBuf>,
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
    /// Output directory.
    #[arg(long, default_value = "out/compare")]
    out: PathBuf,
    /// Tip-position tolerance between the models, m (SPEC §7: 1e-3).
    #[arg(long)]
    tip_tol: Option<f64>,
    /// Joint-angle tolerance between the models, deg (SPEC §7: 0.1).
    #[arg(long)]
    joint_tol: Option<f64>,
    /// Tolerance on a collision interval's start and end, s (SPEC §7: 0.1).
    #[arg(long)]
    interval_tol: Option<f64>,
}

/// Failure classes, mapped to exit codes.
pub enum Failure {
    BadInput(anyhow::Error),
    Failed(anyhow::Error),
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure::Failed(e.into())
    }
}

fn bad(e: impl Into<anyhow::Error>) -> Failure {
    Failure::BadInput(e.into())
}

/// Runs the command line; returns the exit code.
pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let result = match cli.command {
        Command::Scenario { auto } => {
            print!("{}", if auto { space_robot::scenario::PAPER_AUTO_TOML } else { space_robot::scenario::PAPER_TOML });
            Ok(0)
        }
        Command::Plan { scenario, stage, json, planner_model } => {
            plan(scenario.as_deref(), stage.as_deref(), json.as_deref(), planner_model)
        }
        Command::Check { file } => check(&file),
        Command::Simulate(a) => simulate(&a),
        Command::Bondgraph { scenario, dot, joint } => bondgraph(&scenario, dot, joint),
        Command::Compare(a) => compare(&a),
        Command::Bench { scenario, stage, out, repeats, quick } => bench(&scenario, &stage, &out, repeats, quick),
        Command::Audit { trajectory, scenario, json } => audit(&trajectory, &scenario, json.as_deref()),
    };
    match result {
        Ok(code) => code,
        Err(Failure::BadInput(e)) => {
            eprintln!("error: {e:#}");
            2
        }
        Err(Failure::Failed(e)) => {
            eprintln!("error: {e:#}");
            1
        }
    }
}

/// Plans every automatic stage of `s` (or only `only`), printing progress and the result.
pub fn plan_stages(s: &Scenario, only: Option<&str>, planner: PlannerModel) -> Result<Vec<space_robot::planner::Plan>, Failure> {
    let (rigid, bond_graph) = match planner {
        PlannerModel::Rigid => (Some(rigid_model::RigidModel::new(s)), None),
        PlannerModel::Bondgraph => (None, Some(bondgraph_model::BondGraphModel::new(s))),
    };
    let mut plans = Vec::new();
    for st in s.stages.iter().filter(|st| st.is_auto() && only.is_none_or(|o| o == st.name)) {
        let strategy = st.strategy.as_ref().expect("validated: an auto stage has a strategy");
        let pb = progress_bar(s.duration, &format!("planning {}", st.name));
        let progress = |t: f64| pb.set_position((t * 100.0).round() as u64);
        let method = space_robot::integrate::Method::default();
        let p = match (&rigid, &bond_graph) {
            (Some(m), _) => space_robot::planner::plan(m, &st.name, strategy, method, &progress),
            (_, Some(m)) => space_robot::planner::plan(m, &st.name, strategy, method, &progress),
            (None, None) => unreachable!("one planner model is built"),
        };
        pb.finish_and_clear();
        let p = p.map_err(|e| Failure::Failed(anyhow::Error::new(e).context(format!("planning stage {}", st.name))))?;
        println!("stage {}: planned in {:.2} s ({} look-ahead simulations)", st.name, p.wall_time, p.simulations);
        for d in &p.decisions {
            println!("  {:6.2} s: {}-{} -> {}-{} ({})", d.t, d.from[0], d.from[1], d.to[0], d.to[1], d.reason);
        }
        println!("  {}", p.toml_line());
        plans.push(p);
    }
    Ok(plans)
}

/// The scenario with every automatic stage replaced by its plan.
pub fn with_plans(s: &Scenario, plans: &[space_robot::planner::Plan]) -> Scenario {
    let mut out = s.clone();
    for p in plans {
        if let Some(st) = out.stages.iter_mut().find(|st| st.name == p.stage) {
            *st = p.stage();
        }
    }
    out
}

fn plan(scenario: Option<&Path>, stage: Option<&str>, json: Option<&Path>, planner: PlannerModel) -> Result<i32, Failure> {
    let s = match scenario {
        Some(p) => Scenario::from_file(p).map_err(bad)?,
        None => Scenario::paper_auto(),
    };
    if let Some(name) = stage {
        let st = s.stage(name).map_err(bad)?;
        if !st.is_auto() {
            return Err(bad(anyhow::anyhow!("--stage = {name}: that stage has a given schedule, not schedule = \"auto\"")));
        }
    }
    let plans = plan_stages(&s, stage, planner)?;
    if plans.is_empty() {
        return Err(bad(anyhow::anyhow!("the scenario has no stage with schedule = \"auto\"")));
    }
    if let Some(path) = json {
        let text = serde_json::to_string_pretty(&plans)?;
        space_robot::trajectory::write_atomically(path, &text)?;
        println!("wrote {}", path.display());
    }
    Ok(0)
}

fn bondgraph(scenario: &ScenarioArgs, dot: bool, joint: Option<usize>) -> Result<i32, Failure> {
    let s = scenario.load().map_err(bad)?;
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
    let s = Scenario::from_file(file).map_err(bad)?;
    println!(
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

/// The bond-graph method and Rapier step of the command line.
fn methods(solver: &SolverArgs) -> (bondgraph_model::Method, rapier_model::StepSettings) {
    let tol = bondgraph_model::Tolerances { rtol: solver.rtol, atol: solver.atol };
    let method = match solver.integrator {
        IntegratorKind::Bdf => bondgraph_model::Method::Bdf(tol),
        IntegratorKind::Esdirk34 => bondgraph_model::Method::Esdirk34(tol),
        IntegratorKind::Tsit45 => bondgraph_model::Method::Tsit45(tol),
        IntegratorKind::Rk4 => bondgraph_model::Method::Rk4 { dt: solver.dt.unwrap_or(5e-6) },
    };
    let step = rapier_model::StepSettings {
        dt: if solver.integrator == IntegratorKind::Rk4 { None } else { solver.dt }.unwrap_or(rapier_model::StepSettings::default().dt),
        substeps: solver.substeps,
    };
    (method, step)
}

/// Maps a comparison error to an exit class: bad input (2) or a failed run (1).
fn compare_failure(e: compare::CompareError) -> Failure {
    match &e {
        compare::CompareError::Simulation { source: space_robot::run::SimulationError::Diverged { .. }, .. }
        | compare::CompareError::Plot { .. } => Failure::Failed(e.into()),
        _ => bad(e),
    }
}

fn compare(a: &CompareArgs) -> Result<i32, Failure> {
    let s = a.scenario.load().map_err(bad)?;
    let stages: Option<Vec<String>> = (a.stage != "all").then(|| vec![a.stage.clone()]);
    if let Some(names) = &stages {
        s.stage(&names[0]).map_err(bad)?;
    }
    let plans = plan_stages(&s, stages.as_ref().map(|v| v[0].as_str()), PlannerModel::default())?;
    let s = with_plans(&s, &plans);
    let (method, step) = methods(&a.solver);
    if a.solver.integrator == IntegratorKind::Rk4 && a.solver.dt.is_some() {
        eprintln!("note: --dt sets RK4's step; Rapier keeps its default {} s", step.dt);
    }
    let mut tolerances = compare::Tolerances::default();
    for (key, value, slot) in [
        ("--tip-tol", a.tip_tol, &mut tolerances.tip),
        ("--joint-tol", a.joint_tol, &mut tolerances.joint_angle_deg),
        ("--interval-tol", a.interval_tol, &mut tolerances.interval_end),
    ] {
        if let Some(v) = value {
            if !(v > 0.0 && v.is_finite()) {
                return Err(bad(anyhow::anyhow!("{key} = {v}: must be a finite number > 0")));
            }
            *slot = v;
        }
    }
    let opts = compare::harness::CompareOptions { method, step, tolerances, ..Default::default() };
    let multi = indicatif::MultiProgress::new();
    let first = stages.as_ref().map_or(s.stages[0].name.clone(), |v| v[0].clone());
    let bars: Vec<(&str, ProgressBar)> =
        ["bond graph", "rapier"].into_iter().map(|m| (m, bar_in(Some(&multi), s.duration, &format!("stage {first}, {m}")))).collect();
    let progress = |stage: &str, model: &str, t: f64| {
        if let Some((_, pb)) = bars.iter().find(|(m, _)| *m == model) {
            pb.set_prefix(format!("stage {stage}, {model}"));
            pb.set_position((t * 100.0).round() as u64);
        }
    };
    let results = compare::harness::compare_all(&s, stages.as_deref(), &opts, &progress);
    bars.iter().for_each(|(_, pb)| pb.finish_and_clear());
    let results = results.map_err(compare_failure)?;
    print!("{}", compare::report::text_summary(&results));
    let mut files = compare::harness::write_outputs(&a.out, &s, &results).map_err(compare_failure)?;
    if !plans.is_empty() {
        // How each automatic schedule was chosen: decisions and every candidate's scores.
        let path = a.out.join("plans.json");
        space_robot::trajectory::write_atomically(&path, &serde_json::to_string_pretty(&plans)?)?;
        files.push(path);
    }
    println!("wrote {} files; open {}", files.len(), a.out.join("report.html").display());
    Ok(compare::harness::exit_code(&results))
}

fn bench(scenario: &ScenarioArgs, stage: &str, out: &Path, repeats: usize, quick: bool) -> Result<i32, Failure> {
    use compare::work_precision::{StudyPlan, run_study};
    let s = scenario.load().map_err(bad)?;
    if s.stage(stage).map_err(bad)?.is_auto() {
        return Err(bad(anyhow::anyhow!("--stage = {stage}: plan it first (xcheck plan) and paste the schedule into the scenario")));
    }
    let mut plan = if quick { StudyPlan::quick(stage) } else { StudyPlan::full(stage) };
    if repeats == 0 {
        return Err(bad(anyhow::anyhow!("--repeats = 0: needs at least one run per setting")));
    }
    plan.repeats = repeats;
    let pb = ProgressBar::new(plan.settings.len() as u64 + 1);
    pb.set_style(
        ProgressStyle::with_template("{prefix:>12} [{bar:40}] {pos}/{len} {msg} ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    pb.set_prefix("study");
    let study = run_study(&s, &plan, &|i, label| {
        pb.set_position(i as u64);
        pb.set_message(label.to_string());
    });
    pb.finish_and_clear();
    let study = study.map_err(compare_failure)?;
    print!("{}", study.to_markdown());
    let files = study.write(out).map_err(compare_failure)?;
    println!("wrote {} files in {}", files.len(), out.display());
    Ok(0)
}

fn audit(trajectory: &Path, scenario: &ScenarioArgs, json: Option<&Path>) -> Result<i32, Failure> {
    let s = scenario.load().map_err(bad)?;
    let report = compare::audit::audit_csv(&s, trajectory, &compare::audit::AuditSettings::default()).map_err(compare_failure)?;
    print!("{}", report.text());
    if let Some(path) = json {
        report.write_json(path).map_err(compare_failure)?;
        println!("wrote {}", path.display());
    }
    Ok(report.exit_code())
}

fn run_model(model: ModelKind, s: &Scenario, stage: &str, solver: &SolverArgs, pb: &ProgressBar) -> Result<RunOutput, Failure> {
    let st = s.stage(stage).map_err(bad)?;
    let progress = |t: f64| {
        pb.set_position((t * 100.0).round() as u64);
        pb.set_message(format!("t = {t:5.2} s"));
    };
    let (method, step) = methods(solver);
    let out = match model {
        ModelKind::Bondgraph => bondgraph_model::simulate(&bondgraph_model::BondGraphModel::new(s), st, method, &progress),
        ModelKind::Rapier => rapier_model::simulate(&rapier_model::RapierModel::new(s), st, step, &progress),
        ModelKind::Rigid => space_robot::integrate::simulate(&rigid_model::RigidModel::new(s), st, method, &progress),
    };
    out.map_err(|e| match e {
        space_robot::run::SimulationError::BadSetting { .. } => bad(e),
        e => Failure::Failed(anyhow::Error::new(e).context(format!("{model:?} model, stage {stage}"))),
    })
}

fn simulate(a: &SimulateArgs) -> Result<i32, Failure> {
    let s = a.scenario.load().map_err(bad)?;
    let stage = a.stage.clone().unwrap_or_else(|| s.stages[0].name.clone());
    let s =
        if s.stage(&stage).map_err(bad)?.is_auto() { with_plans(&s, &plan_stages(&s, Some(&stage), PlannerModel::default())?) } else { s };
    let label = format!("{} {stage}", format!("{:?}", a.model).to_lowercase());
    let pb = progress_bar(s.duration, &label);
    let out = run_model(a.model, &s, &stage, &a.solver, &pb);
    pb.finish_and_clear();
    let out = out?;
    let path = a.out.clone().unwrap_or_else(|| PathBuf::from(format!("out/{stage}-{}.csv", format!("{:?}", a.model).to_lowercase())));
    out.trajectory.write_csv(&path).with_context(|| format!("writing {}", path.display()))?;
    let names: Vec<String> = s.obstacles.iter().map(|o| o.name.clone()).collect();
    print_summary(&label, &out, &RunSummary::of(&out.trajectory, &names));
    println!("wrote {}", path.display());
    Ok(0)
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
            "  {}: pseudo<0 {}; along arm {}; exact clearance<0 {}; least clearance {:.4} m",
            o.name,
            space_robot::intervals::describe(&o.pseudo),
            space_robot::intervals::describe(&o.pseudo_arm),
            space_robot::intervals::describe(&o.clearance),
            o.min_clearance
        );
    }
}

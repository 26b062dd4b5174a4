//! The command line: its flags (clap), the model names in its help texts taken from the
//! registry, and the dispatch to one module per command. Errors are one line on stderr.

use std::ffi::OsString;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use judge::{Registry, Setup};

use crate::commands;
use crate::context::Ctx;
use crate::exit::{EXIT_CODES, Failure};

/// Cross-check models of a reconfigurable free-floating space robot: a rigid reference, a
/// bond graph, a Rapier multibody, and any other tool's run through the exact audit.
#[derive(Parser)]
#[command(name = "xcheck", version, after_help = EXIT_CODES)]
struct Cli {
    /// Raise a work budget, KEY=VALUE: samples (rows per stage, default 200000), links
    /// (128), vertices (per obstacle polygon, 1000), steps (fixed steps per run, 5e7), rhs
    /// (right-hand-side evaluations of an adaptive run per simulated second, 2e6), search
    /// (signed distances of the audit's search between samples, per kind of pair, 2^24), leap
    /// (m the base may move between two audited samples and the interval be searched, 1000).
    #[arg(long = "limit", global = true, value_name = "KEY=VALUE")]
    limits: Vec<String>,
    /// No progress and no human-readable summary on stdout (errors still go to stderr).
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the built-in paper scenario as TOML.
    Scenario(commands::scenario::ScenarioCmd),
    /// Plan the automatic stages (schedule = "auto") of a scenario and print their schedules.
    Plan(commands::plan::PlanArgs),
    /// Validate a scenario file (exit 0, or 2 with the problem).
    Check(commands::check::CheckArgs),
    /// Run one model on one stage and write the trajectory CSV.
    Simulate(commands::simulate::SimulateArgs),
    /// Run every model on every stage (or one), compare, audit, and write the report.
    Compare(commands::compare::CompareArgs),
    /// Audit any tool's trajectory CSV with the exact shapes, between samples too (exit 0
    /// certified clear, 1 a contact or a span not certified, 2 bad input, 3 I/O failure).
    Audit(commands::audit::AuditArgs),
    /// Work-precision study: every integrator and Rapier step against one reference (or,
    /// with --convergence or --scale, those studies).
    Bench(commands::bench::BenchArgs),
    /// Print the bond graph of the scenario's robot (elements, bonds, causality).
    Bondgraph(commands::bondgraph::BondgraphArgs),
    /// Validation campaign: every case of a sweep file, judged and audited; `merge` joins
    /// shard folders, `report` writes one case's full report.
    Sweep(commands::sweep::SweepArgs),
    /// Write the scenario's robot as MJCF (MuJoCo) or URDF (Pinocchio, ROS tools) for an
    /// outside engine (docs/model.md §11).
    Export(commands::export::ExportArgs),
}

/// The command line, its model flags' help naming the registered models.
pub fn command(registry: &Registry) -> clap::Command {
    let models: Vec<String> = registry.entries().iter().map(|e| format!("{} ({})", e.id, e.about)).collect();
    let ids = registry.ids().join(", ");
    let planners = registry.planners().join(", ");
    Cli::command()
        .mut_subcommand("simulate", |c| c.mut_arg("model", |a| a.help(format!("The model: {}", models.join("; ")))))
        .mut_subcommand("compare", |c| {
            c.mut_arg("models", |a| a.help(format!("The models to run, comma-separated (default: all of {ids})")))
        })
        .mut_subcommand("plan", |c| {
            c.mut_arg("planner_model", |a| a.help(format!("Model of the look-ahead simulations, one of {planners} (default: the first)")))
        })
}

/// Runs the command line on `args` (the program's name first) with the built-in models;
/// returns the exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    run_with(Registry::builtin(), args)
}

/// [`run`] with the models of `registry`: every command finds its models there.
pub fn run_with<I, T>(registry: Registry, args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let cli = match command(&registry).try_get_matches_from(&args).and_then(|m| Cli::from_arg_matches(&m)) {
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
    let ctx = Ctx::new(Setup { limits, registry }, cli.quiet, args.iter().map(|a| a.to_string_lossy().into_owned()).collect());
    crate::exit::code(dispatch(&ctx, cli.command))
}

fn dispatch(ctx: &Ctx, command: Command) -> Result<i32, Failure> {
    match command {
        Command::Scenario(a) => commands::scenario::run(ctx, &a),
        Command::Plan(a) => commands::plan::run(ctx, &a),
        Command::Check(a) => commands::check::run(ctx, &a),
        Command::Simulate(a) => commands::simulate::run(ctx, &a),
        Command::Compare(a) => commands::compare::run(ctx, &a),
        Command::Audit(a) => commands::audit::run(ctx, &a),
        Command::Bench(a) => commands::bench::run(ctx, &a),
        Command::Bondgraph(a) => commands::bondgraph::run(ctx, &a),
        Command::Sweep(a) => commands::sweep::run(ctx, &a),
        Command::Export(a) => commands::export::run(ctx, &a),
    }
}

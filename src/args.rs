//! The flags several commands share: the scenario, the solver knobs, how another tool's
//! trajectory is read.

use std::path::PathBuf;

use clap::Args;
use space_robot::Scenario;

use crate::context::Ctx;
use crate::exit::Failure;

/// `--scenario FILE`, shared by most commands.
#[derive(Args, Clone)]
pub struct ScenarioArgs {
    /// Scenario file (default: the built-in paper scenario).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

impl ScenarioArgs {
    /// The scenario file, or the paper's.
    pub fn load(&self, ctx: &Ctx) -> Result<Scenario, Failure> {
        match &self.scenario {
            Some(p) => ctx.load(p),
            None => ctx.builtin(Scenario::paper()),
        }
    }
}

/// How another tool's trajectory file is read (`audit`, `compare --with`).
#[derive(Args, Clone)]
pub struct ColumnArgs {
    /// Our column name = the file's, e.g. `--column q1=theta1` (repeatable; overrides --columns).
    #[arg(long = "column", value_name = "OURS=THEIRS")]
    pub column: Vec<String>,
    /// A TOML file of such pairs, one `q1 = "theta1"` per line.
    #[arg(long, value_name = "FILE")]
    pub columns: Option<PathBuf>,
    /// base_angle and q1 … qn (and their rates) are in degrees.
    #[arg(long)]
    pub degrees: bool,
    /// q1 … qn are absolute link angles ψ_i = φ + θ_1 + … + θ_i, not relative joint angles.
    #[arg(long)]
    pub absolute_angles: bool,
}

impl ColumnArgs {
    /// How the file's columns are read: the column map and the angle conventions.
    pub fn read_options(&self) -> Result<space_robot::trajectory::ReadOptions, Failure> {
        use crate::exit::{bad, bad_msg};
        let mut opts =
            space_robot::trajectory::ReadOptions { degrees: self.degrees, absolute_angles: self.absolute_angles, ..Default::default() };
        if let Some(path) = &self.columns {
            let text = space_robot::scenario::read_small_text(path).map_err(|e| bad_msg(format!("--columns {}: {e}", path.display())))?;
            opts.add_columns_toml(&text).map_err(|e| bad(anyhow::Error::new(e).context(format!("--columns {}", path.display()))))?;
        }
        for (i, c) in self.column.iter().enumerate() {
            let ours = c.split_once('=').map(|(o, _)| o.trim());
            if let Some(earlier) = self.column[..i].iter().find(|e| e.split_once('=').map(|(o, _)| o.trim()) == ours) {
                return Err(bad_msg(format!(
                    "--column {c}: {} is mapped already (--column {earlier}); give each of our columns once",
                    ours.unwrap_or("")
                )));
            }
            opts.add_column_arg(c).map_err(bad)?;
        }
        Ok(opts)
    }
}

/// `--integrator`'s values: the judge's integrators by name, each with its help line.
fn integrators() -> clap::builder::PossibleValuesParser {
    clap::builder::PossibleValuesParser::new(
        judge::Integrator::ALL.map(|(name, _, about)| clap::builder::PossibleValue::new(name).help(about)),
    )
}

/// The solver knobs of `simulate` and `compare`.
#[derive(Args, Clone)]
pub struct SolverArgs {
    /// Integrator of the ODE models (the rigid model and the bond graph).
    #[arg(long, value_parser = integrators(), default_value = "bdf")]
    pub integrator: String,
    /// Step, s: RK4's fixed step (default 5e-6) or Rapier's time step (default 1e-3).
    /// Refused when nothing run takes it (an adaptive integrator without Rapier).
    #[arg(long)]
    pub dt: Option<f64>,
    /// Relative tolerance of the adaptive integrators, in [1e-13, 1e-2].
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// Absolute tolerance of the adaptive integrators (m, rad, kg m/s), in [1e-15, 1e-3].
    #[arg(long, default_value_t = 1e-10)]
    pub atol: f64,
    /// Rapier solver substeps per step.
    #[arg(long, default_value_t = 1)]
    pub substeps: usize,
}

impl SolverArgs {
    /// The knobs, for [`judge::Knobs::resolve`].
    pub fn knobs(&self) -> judge::Knobs {
        // clap has checked the name against the same list.
        let integrator = judge::Integrator::from_name(&self.integrator).unwrap_or_default();
        judge::Knobs { integrator, dt: self.dt, rtol: self.rtol, atol: self.atol, substeps: self.substeps }
    }
}

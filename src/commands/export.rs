//! `xcheck export mjcf|urdf`: the robot of a scenario as MJCF (MuJoCo) or URDF (Pinocchio,
//! ROS tools), docs/model.md §11.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use space_robot::PathRole::{Input, Output};

use crate::app;
use crate::args::ScenarioArgs;
use crate::context::{Ctx, say};
use crate::exit::{Failure, bad, classed};
use crate::paths::{claim_paths, claim_target, is_stdout};

/// The file formats `xcheck export` writes.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
pub enum Format {
    /// MuJoCo's MJCF: planar base as slide x, slide y, hinge z; one motor per joint; no
    /// gravity, no contact; moving obstacles as mocap bodies.
    Mjcf,
    /// URDF: a planar base joint, one continuous joint per link; obstacles fixed at their
    /// t = 0 pose.
    Urdf,
}

/// The flags of `xcheck export`.
#[derive(Args)]
pub struct ExportArgs {
    /// The format.
    #[arg(value_enum)]
    format: Format,
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Output file (default: standard output; `-` too).
    #[arg(long, value_name = "FILE|-")]
    out: Option<PathBuf>,
}

/// Writes the robot of the scenario in the format asked for.
pub fn run(ctx: &Ctx, a: &ExportArgs) -> Result<i32, Failure> {
    let s = a.scenario.load(ctx)?;
    let path = a.out.clone().unwrap_or_else(|| PathBuf::from("-"));
    claim_paths(&[(Input, "--scenario", a.scenario.scenario.as_deref()), (Output, "--out", Some(&path))])?;
    claim_target(ctx, &path)?;
    let format = match a.format {
        Format::Mjcf => app::RobotFormat::Mjcf,
        Format::Urdf => app::RobotFormat::Urdf,
    };
    let xml = app::export(&s, format).map_err(bad)?;
    space_robot::write_file(&path, xml.as_bytes()).map_err(classed)?;
    if !is_stdout(&path) {
        say!(ctx, "wrote {}", path.display());
    }
    Ok(0)
}

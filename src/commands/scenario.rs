//! `xcheck scenario`: the built-in paper scenario as TOML.

use clap::Args;

use crate::app::Builtin;
use crate::context::Ctx;
use crate::exit::{Failure, bad};

/// The flags of `xcheck scenario`.
#[derive(Args)]
pub struct ScenarioCmd {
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
}

/// Prints the scenario asked for.
pub fn run(ctx: &Ctx, a: &ScenarioCmd) -> Result<i32, Failure> {
    let which = match (a.links, a.auto, a.moving) {
        (Some(n), ..) => Builtin::Links(n),
        (None, _, true) => Builtin::Moving,
        (None, true, false) => Builtin::Auto,
        (None, false, false) => Builtin::Paper,
    };
    let text = which.toml(ctx.limits()).map_err(bad)?;
    crate::context::out(format_args!("{text}"))?;
    Ok(0)
}

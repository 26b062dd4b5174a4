//! `xcheck bondgraph`: the bond graph of the scenario's robot.

use clap::Args;

use crate::args::ScenarioArgs;
use crate::context::{Ctx, put};
use crate::exit::{Failure, classed};

/// The flags of `xcheck bondgraph`.
#[derive(Args)]
pub struct BondgraphArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// As Graphviz DOT (render with `dot -Tsvg`).
    #[arg(long)]
    dot: bool,
    /// Only the part at this joint (its pad, rotation, torque and the two bodies).
    #[arg(long)]
    joint: Option<usize>,
}

/// Prints the graph: elements, bonds and causality, or DOT.
pub fn run(ctx: &Ctx, a: &BondgraphArgs) -> Result<i32, Failure> {
    let s = a.scenario.load(ctx)?;
    let g = crate::app::bond_graph(&s, a.joint, "--joint").map_err(classed)?;
    if a.dot {
        crate::context::out(format_args!("{}", g.to_dot()))?;
    } else {
        put!("{} elements, {} bonds; causality consistent (all I and C integral)", g.elements.len(), g.bonds.len());
        for e in &g.elements {
            put!("  {:<28} {:?} {}", e.name, e.kind, e.parameter);
        }
    }
    Ok(0)
}

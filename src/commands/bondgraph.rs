//! `xcheck bondgraph`: the bond graph of the scenario's robot.

use clap::Args;

use crate::args::ScenarioArgs;
use crate::context::{Ctx, put};
use crate::exit::{Failure, bad_msg};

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
    let robot = space_robot::robot::Robot::from_scenario(&s);
    let mut g = judge::bond_graph::BondGraph::of_robot(&robot, s.pads.stiffness, s.pads.damping);
    g.check_causality()?;
    if let Some(j) = a.joint {
        if !(1..=robot.n).contains(&j) {
            return Err(bad_msg(format!("--joint = {j}: must be in 1..{}", robot.n)));
        }
        g = g.around_joint(j);
    }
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

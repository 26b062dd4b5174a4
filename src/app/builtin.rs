//! The small flows: the built-in scenarios (`scenario`), the robot for an outside engine
//! (`export`) and the bond graph as data (`bondgraph`).

use judge::bond_graph::BondGraph;
use space_robot::{Limits, Scenario, ScenarioError};

use super::error::AppError;

/// One of the built-in scenarios (`xcheck scenario`, Python's `Scenario.paper`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Builtin {
    /// The paper's scenario, model.md §9.
    Paper,
    /// With its automatic stage (`--auto`).
    Auto,
    /// With a moving obstacle (`--moving`).
    Moving,
    /// Its arm cut into this many equal links (`--links N`).
    Links(usize),
}

impl Builtin {
    /// The scenario, within `limits` (a cut arm's link count).
    pub fn scenario(self, limits: &Limits) -> Result<Scenario, ScenarioError> {
        Ok(match self {
            Builtin::Paper => Scenario::paper(),
            Builtin::Auto => Scenario::paper_auto(),
            Builtin::Moving => Scenario::paper_moving(),
            Builtin::Links(n) => Scenario::paper_links_with(n, limits)?,
        })
    }

    /// Its TOML: the commented file for the paper's three, the canonical TOML for a cut arm.
    pub fn toml(self, limits: &Limits) -> Result<String, ScenarioError> {
        Ok(match self {
            Builtin::Paper => space_robot::scenario::PAPER_TOML.into(),
            Builtin::Auto => space_robot::scenario::PAPER_AUTO_TOML.into(),
            Builtin::Moving => space_robot::scenario::PAPER_MOVING_TOML.into(),
            Builtin::Links(n) => Scenario::paper_links_with(n, limits)?.to_toml_string(),
        })
    }
}

/// The formats of the robot for outside engines (docs/model.md §11).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobotFormat {
    /// MuJoCo's.
    Mjcf,
    /// Pinocchio's and ROS tools'.
    Urdf,
}

/// The robot of `scenario` as `format`.
pub fn export(scenario: &Scenario, format: RobotFormat) -> Result<String, export::ExportError> {
    match format {
        RobotFormat::Mjcf => export::mjcf(scenario),
        RobotFormat::Urdf => export::urdf(scenario),
    }
}

/// The bond graph of `scenario`'s robot, its causality checked, around joint `joint` (named
/// `key` in the error) or whole.
pub fn bond_graph(scenario: &Scenario, joint: Option<usize>, key: &str) -> Result<BondGraph, AppError> {
    let robot = space_robot::robot::Robot::from_scenario(scenario);
    let g = BondGraph::of_robot(&robot, scenario.pads.stiffness, scenario.pads.damping);
    g.check_causality()?;
    match joint {
        Some(j) if !(1..=robot.n).contains(&j) => {
            Err(AppError::Invalid { key: key.into(), value: j.to_string(), reason: format!("must be in 1..{}", robot.n) })
        }
        Some(j) => Ok(g.around_joint(j)),
        None => Ok(g),
    }
}

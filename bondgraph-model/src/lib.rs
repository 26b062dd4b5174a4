//! The paper's bond graph of the free-floating robot, in maximal coordinates with soft
//! pads at the joints (model.md §6): the graph as data ([`graph`]), its hand-derived state
//! equations ([`equations`]) and integrators ([`integrate`]).

pub mod equations;
pub mod graph;
pub mod integrate;
mod newton;
pub mod state;

pub use equations::{BondGraphModel, Workspace};
pub use integrate::{InitialCondition, Method, Tolerances, simulate, simulate_span};
pub mod planner;
pub mod reference;
mod simulator;

pub use simulator::BondGraphSimulator;

//! Automatic reconfiguration, now model-generic: see [`engine::planner`]. Re-exported
//! here so `bondgraph_model::planner::plan(&bond_graph, …)` keeps working.

pub use engine::planner::{Candidate, Decision, Plan, PlanError, plan};

//! Automatic reconfiguration, now model-generic: see [`space_robot::planner`]. Re-exported
//! here so `bondgraph_model::planner::plan(&bond_graph, …)` keeps working.

pub use space_robot::planner::{Candidate, Decision, Plan, PlanError, plan};

//! The registry of built-in models: `--models` names them. A new model is one file
//! implementing [`Simulator`] in its crate and one line in [`builtin`].

use std::sync::Arc;

use bondgraph_model::BondGraphSimulator;
use rapier_model::RapierSimulator;
use rigid_model::RigidSimulator;
use space_robot::simulator::Simulator;

/// Settings of every built-in model; [`Default`] gives each model's defaults.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelSettings {
    /// The rigid reference.
    pub rigid: RigidSimulator,
    /// The bond graph.
    pub bondgraph: BondGraphSimulator,
    /// Rapier.
    pub rapier: RapierSimulator,
}

/// The ids of the built-in models, the default reference first.
pub const BUILTIN: &[&str] = &["rigid", "bondgraph", "rapier"];

/// The built-in model `id` with `settings`, or `None` for an unknown id.
pub fn builtin(id: &str, settings: &ModelSettings) -> Option<Arc<dyn Simulator>> {
    match id {
        "rigid" => Some(Arc::new(settings.rigid.clone())),
        "bondgraph" => Some(Arc::new(settings.bondgraph)),
        "rapier" => Some(Arc::new(settings.rapier)),
        _ => None,
    }
}

/// Every built-in model, in [`BUILTIN`] order.
pub fn all_builtin(settings: &ModelSettings) -> Vec<Arc<dyn Simulator>> {
    BUILTIN.iter().filter_map(|id| builtin(id, settings)).collect()
}

//! The models of one comparison: chosen by id from the registry, the reference first, each
//! once, at least two (counting the outside runs that join them).

use std::sync::Arc;

use engine::simulator::Simulator;
use space_robot::ScenarioError;

use crate::registry::{ModelSettings, Registry};

/// How the caller names the two choices in errors (`--models`, `--reference` on the command
/// line; `models`, `reference` in Python).
#[derive(Debug, Clone, Copy)]
pub struct Keys<'a> {
    /// The list of models.
    pub models: &'a str,
    /// The reference.
    pub reference: &'a str,
}

impl Keys<'static> {
    /// The command line's flags.
    pub const FLAGS: Self = Self { models: "--models", reference: "--reference" };
}

fn invalid(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid { key: key.into(), value: value.to_string(), reason: reason.into() }
}

/// The models `ids` (default: every registered one) with `settings`, `reference` (default
/// the first of them) first, every other judged against it; `outside` runs join them.
pub fn select_models(
    registry: &Registry,
    ids: Option<&[String]>,
    reference: Option<&str>,
    settings: &ModelSettings,
    keys: Keys,
    outside: usize,
) -> Result<Vec<Arc<dyn Simulator>>, ScenarioError> {
    let mut ids: Vec<String> = ids.map_or_else(|| registry.ids().iter().map(|s| s.to_string()).collect(), <[String]>::to_vec);
    if let Some(r) = reference {
        if !ids.iter().any(|i| i == r) {
            return Err(invalid(keys.reference, r, format!("not among the models run ({})", ids.join(", "))));
        }
        ids.retain(|i| i != r);
        ids.insert(0, r.to_string());
    }
    let mut out = Vec::new();
    for (i, id) in ids.iter().enumerate() {
        if ids[..i].contains(id) {
            return Err(invalid(keys.models, id, "is named twice"));
        }
        let unknown = || invalid(keys.models, format!("{id:?}"), format!("unknown model; the models are {}", registry.ids().join(", ")));
        out.push(registry.build(id, settings).ok_or_else(unknown)?);
    }
    if out.len() + outside < 2 {
        return Err(invalid(keys.models, ids.join(","), "a comparison needs at least two models (or outside runs)"));
    }
    Ok(out)
}

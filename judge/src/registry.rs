//! The one model registry: every command (`simulate`, `compare`, `sweep`, `bench --scale`,
//! and `plan` for a model that can plan) finds its models here by id. A new model is one
//! file implementing [`Simulator`] in its crate and one [`Registry::register`] line in
//! [`Registry::builtin`] (or, from outside, on a registry handed to the command line).

use std::sync::Arc;

use bondgraph_model::BondGraphSimulator;
use engine::integrate::Method;
use engine::planner::Planner;
use engine::simulator::Simulator;
use rapier_model::RapierSimulator;
use rigid_model::RigidSimulator;
use space_robot::{Limits, Scenario};

/// The knobs of a run that every model takes its settings from, built once per command
/// from the command line or the sweep file.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelSettings {
    /// The ODE models' integrator and tolerances; default BDF at rtol 1e-8, atol 1e-10.
    pub method: Method,
    /// A stepping model's (Rapier's) fixed time step, s; default: from each stage's
    /// stability limit.
    pub step: Option<f64>,
    /// A stepping model's solver substeps per step; default 1.
    pub substeps: Option<usize>,
    /// Most fixed steps of one run; default: the `steps` limit (5e7).
    pub max_steps: Option<u64>,
}

/// How a registered model is built from the run's settings.
pub type Build = Arc<dyn Fn(&ModelSettings) -> Arc<dyn Simulator> + Send + Sync>;

/// Which of the run's knobs a model takes, declared where it is registered: every command
/// asks this, never the model's id.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capabilities {
    /// It steps at a fixed time step of its own ([`ModelSettings::step`], `--dt`) with
    /// solver substeps (`--substeps`), as Rapier does; default false.
    pub fixed_step: bool,
    /// It is integrated by the shared ODE driver ([`ModelSettings::method`], `--integrator`,
    /// `--rtol`, `--atol`); default true.
    pub integrator: bool,
}

impl Default for Capabilities {
    fn default() -> Self {
        Self { fixed_step: false, integrator: true }
    }
}

/// One registered model.
#[derive(Clone)]
pub struct Entry {
    /// Its id (`--models`, `--model`, the CSV's and the report's name).
    pub id: String,
    /// One line for help texts.
    pub about: String,
    /// The knobs it takes.
    pub capabilities: Capabilities,
    build: Build,
}

/// The models a command may run, in order: the first is the default reference.
#[derive(Clone)]
pub struct Registry {
    entries: Vec<Entry>,
}

impl Registry {
    /// An empty registry.
    pub fn empty() -> Self {
        Self { entries: Vec::new() }
    }

    /// The built-in models: the rigid reference, the bond graph, Rapier.
    pub fn builtin() -> Self {
        let mut r = Self::empty();
        r.register("rigid", "the rigid reference: reduced coordinates, articulated-body algorithm", |k| {
            Arc::new(RigidSimulator { method: k.method, ..Default::default() })
        });
        r.register("bondgraph", "the paper's bond graph with soft pads", |k| Arc::new(BondGraphSimulator { method: k.method }));
        let stepping = Capabilities { fixed_step: true, integrator: false };
        r.register_with("rapier", "a rapier2d-f64 multibody, locks as implicit springs", stepping, |k| {
            Arc::new(RapierSimulator { dt: k.step, substeps: k.substeps, max_steps: k.max_steps })
        });
        r
    }

    /// Adds model `id` (replacing one of that id), built by `build` from the run's settings;
    /// an ODE model ([`Capabilities::default`]).
    pub fn register(&mut self, id: &str, about: &str, build: impl Fn(&ModelSettings) -> Arc<dyn Simulator> + Send + Sync + 'static) {
        self.register_with(id, about, Capabilities::default(), build);
    }

    /// [`Registry::register`] of a model that takes the knobs `capabilities` says.
    pub fn register_with(
        &mut self,
        id: &str,
        about: &str,
        capabilities: Capabilities,
        build: impl Fn(&ModelSettings) -> Arc<dyn Simulator> + Send + Sync + 'static,
    ) {
        let entry = Entry { id: id.into(), about: about.into(), capabilities, build: Arc::new(build) };
        match self.entries.iter_mut().find(|e| e.id == id) {
            Some(e) => *e = entry,
            None => self.entries.push(entry),
        }
    }

    /// The ids, in order.
    pub fn ids(&self) -> Vec<&str> {
        self.entries.iter().map(|e| e.id.as_str()).collect()
    }

    /// The entries, in order.
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// Whether any of `ids` (default: every registered model) takes a fixed step (`--dt` as
    /// its time step, `--substeps`).
    pub fn any_fixed_step(&self, ids: Option<&[String]>) -> bool {
        self.entries.iter().filter(|e| ids.is_none_or(|ids| ids.contains(&e.id))).any(|e| e.capabilities.fixed_step)
    }

    /// Whether `id` is registered.
    pub fn contains(&self, id: &str) -> bool {
        self.entries.iter().any(|e| e.id == id)
    }

    /// Model `id` with `settings`, or `None` for an unknown id.
    pub fn build(&self, id: &str, settings: &ModelSettings) -> Option<Arc<dyn Simulator>> {
        self.entries.iter().find(|e| e.id == id).map(|e| (e.build)(settings))
    }

    /// Every model, in order.
    pub fn all(&self, settings: &ModelSettings) -> Vec<Arc<dyn Simulator>> {
        self.entries.iter().map(|e| (e.build)(settings)).collect()
    }

    /// The look-aheads of model `id` for planning `scenario` (default: of the first model
    /// that can plan, the rigid reference among the built-in ones), at the default settings
    /// within the work budgets of `limits`;
    /// `Err` says why there is none.
    pub fn planner(&self, id: Option<&str>, scenario: &Scenario, limits: &Limits) -> Result<Box<dyn Planner>, String> {
        let settings = ModelSettings { method: Method::default().within(limits), max_steps: Some(limits.max_steps), ..Default::default() };
        match id {
            Some(id) => {
                let m = self.build(id, &settings).ok_or_else(|| self.unknown(id))?;
                m.planner(scenario).ok_or_else(|| format!("model {id:?} cannot plan (the models that can: {})", self.planners().join(", ")))
            }
            None => self.all(&settings).iter().find_map(|m| m.planner(scenario)).ok_or_else(|| "no registered model can plan".into()),
        }
    }

    /// The ids of the models that can plan.
    pub fn planners(&self) -> Vec<&str> {
        let probe = Scenario::paper();
        self.entries.iter().filter(|e| (e.build)(&ModelSettings::default()).planner(&probe).is_some()).map(|e| e.id.as_str()).collect()
    }

    /// `unknown model "x"; the models are a, b, c` for an error message.
    pub fn unknown(&self, id: &str) -> String {
        format!("unknown model {id:?}; the models are {}", self.ids().join(", "))
    }
}

impl Default for Registry {
    fn default() -> Self {
        Self::builtin()
    }
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.ids()).finish()
    }
}

/// What a command runs within: the budgets of `--limit` and the registered models.
#[derive(Debug, Clone, Default)]
pub struct Setup {
    /// The budgets every scenario is validated within; default [`Limits::default`].
    pub limits: Limits,
    /// The models; default [`Registry::builtin`].
    pub registry: Registry,
}

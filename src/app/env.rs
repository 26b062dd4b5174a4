//! What every application function runs within: the budgets, the registered models, the
//! caller's observer and the caller's names for its flags.

use engine::planner::Plan;
use std::sync::atomic::AtomicBool;

use judge::Registry;
use space_robot::Limits;

/// One call's environment.
pub struct Env<'a> {
    /// The budgets every scenario is validated and run within (`--limit`).
    pub limits: Limits,
    /// The models.
    pub registry: &'a Registry,
    /// Told of the work as it goes.
    pub observer: &'a dyn Observer,
    /// How the caller names its inputs in messages.
    pub names: &'a Names,
    /// Set by the caller to stop the work (Python's Ctrl-C): the audit polls it; the runs
    /// stop through the observer.
    pub cancel: &'a AtomicBool,
}

/// A flag nobody sets: the command line's (its Ctrl-C ends the process, removing every
/// temporary file).
pub static NEVER: AtomicBool = AtomicBool::new(false);

/// How the caller spells the inputs an error names.
#[derive(Debug, Clone, Copy)]
pub struct Names {
    /// The one model of `simulate`.
    pub model: &'static str,
    /// The models of `compare`.
    pub models: &'static str,
    /// The reference of `compare`.
    pub reference: &'static str,
    /// A stage.
    pub stage: &'static str,
    /// The stages of `compare`.
    pub stages: &'static str,
    /// The planner's model.
    pub planner_model: &'static str,
}

impl Names {
    /// The command line's flags.
    pub const FLAGS: Self = Self {
        model: "--model",
        models: "--models",
        reference: "--reference",
        stage: "--stage",
        stages: "--stage",
        planner_model: "--planner-model",
    };
    /// Python's arguments.
    pub const ARGUMENTS: Self =
        Self { model: "model", models: "models", reference: "reference", stage: "stage", stages: "stages", planner_model: "planner_model" };

    /// The names of `compare`'s model choices for [`judge::select_models`].
    pub fn keys(&self) -> judge::Keys<'static> {
        judge::Keys { models: self.models, reference: self.reference }
    }
}

/// What the caller is told while a flow runs: progress over simulated time, and each plan
/// as it is made. Every method may unwind to stop the work (Python's Ctrl-C).
pub trait Observer: Sync {
    /// Whether progress is shown at all: when not, the runs report none (no callback per
    /// sample); default true.
    fn shows_progress(&self) -> bool {
        true
    }
    /// A warning or note about the settings, one line (e.g. a step beyond Rapier's limit).
    fn note(&self, _line: &str) {}
    /// Planning begins: `duration` s of simulated time per stage.
    fn planning_started(&self, _duration: f64) {}
    /// Planning `stage` has reached `t` s.
    fn planning(&self, _stage: &str, _t: f64) {}
    /// Planning is over (before the plans are reported).
    fn planning_finished(&self) {}
    /// A stage's plan: `clear` when certified, else the least-bad one of a failed stage.
    fn planned(&self, _plan: &Plan, _clear: bool) {}
    /// The runs begin: `models` on stages of `duration` s, `first` the first stage.
    fn runs_started(&self, _models: &[String], _first: &str, _duration: f64) {}
    /// `model`'s run of `stage` has reached `t` s.
    fn running(&self, _stage: &str, _model: &str, _t: f64) {}
    /// The runs are over.
    fn runs_finished(&self) {}
}

/// An observer that is told nothing.
pub struct NoObserver;

impl Observer for NoObserver {}

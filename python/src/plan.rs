//! `plan`: the automatic stages planned as `xcheck plan` plans them ([`xcheck::app::plan`]).

use engine::planner::Plan;
use pyo3::prelude::*;
use space_robot::Scenario;

use crate::observe::PyObserver;
use crate::scenario::Scenario as PyScenario;
use crate::{SimulationError, app_error, chain, limits_of, provenance, run_detached, value_error};

/// The scenario with every automatic stage replaced by its plan.
pub(crate) fn with_plans(s: &Scenario, plans: &[Plan]) -> Scenario {
    judge::plan::splice_all(s, plans)
}

/// The plans of `xcheck plan`: the plans as the `--json` document gives them.
#[pyclass(module = "xcheck._native", name = "PlanResult", frozen)]
pub struct PlanResult {
    plans: Vec<Plan>,
    scenario: Scenario,
    command: Vec<String>,
    /// The failure message, when a stage has no clear plan.
    #[pyo3(get)]
    message: Option<String>,
    /// Whether every stage has a clear, certified plan (`xcheck plan` exit 0).
    #[pyo3(get)]
    clear: bool,
}

#[pymethods]
impl PlanResult {
    /// The `xcheck plan --json` document (provenance, plans), as a string.
    fn to_json(&self) -> String {
        let prov = provenance(&self.scenario, self.command.clone());
        report::json::Document::new(&prov, report::json::Plans { plans: &self.plans }).to_json()
    }

    /// Each plan's schedule line to paste into the scenario, e.g. `schedule = [[0.0, [1, 4]], …]`.
    fn toml_lines(&self) -> Vec<String> {
        self.plans.iter().map(Plan::toml_line).collect()
    }

    /// The scenario with every planned stage's schedule spliced in.
    fn planned_scenario(&self) -> PyScenario {
        PyScenario { inner: with_plans(&self.scenario, &self.plans), path: None }
    }
}

/// `xcheck plan`: plans the automatic stages of `scenario` (default: the paper's `auto`).
#[pyfunction]
#[pyo3(signature = (scenario, stage=None, planner_model="rigid", progress=false, limits=None))]
fn plan(
    py: Python<'_>,
    scenario: &PyScenario,
    stage: Option<String>,
    planner_model: &str,
    progress: bool,
    limits: crate::LimitsArg,
) -> PyResult<PlanResult> {
    let l = limits_of(limits)?;
    let s = scenario.inner.clone();
    s.validate_with(&l).map_err(|e| crate::ScenarioError::new_err(chain(&e)))?;
    if let Some(name) = &stage {
        let st = s.stage(name).map_err(|e| crate::ScenarioError::new_err(chain(&e)))?;
        if !st.is_auto() {
            return Err(value_error(format!("stage = {name}: that stage has a given schedule, not schedule = \"auto\"")));
        }
    }
    let mut command = vec!["plan".to_string()];
    if let Some(p) = &scenario.path {
        command.extend(["--scenario".into(), p.clone()]);
    }
    if let Some(st) = &stage {
        command.extend(["--stage".into(), st.clone()]);
    }
    let registry = judge::Registry::builtin();
    let outcome = run_detached(py, |cancel| {
        let observer = PyObserver::new(cancel, progress);
        let stages = stage.clone().map(|st| vec![st]);
        let req = xcheck::app::PlanRequest { scenario: &s, stages: stages.as_deref(), planner: Some(planner_model) };
        xcheck::app::plan(&observer.env(l, &registry), &req).map_err(app_error)
    })?;
    if outcome.plans.is_empty() && outcome.failure.is_none() {
        return Err(value_error(xcheck::app::AppError::NoAutomaticStage.to_string()));
    }
    let (clear, message) = match outcome.failure {
        None => (true, None),
        Some(f) if f.least_bad => (false, Some(chain(&f))),
        Some(f) => return Err(SimulationError::new_err(chain(&f))),
    };
    let plans = outcome.plans;
    Ok(PlanResult { plans, scenario: s, command, message, clear })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PlanResult>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)
}

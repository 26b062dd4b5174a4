//! `plan`: the automatic stages planned as `xcheck plan` plans them (judge::plan).

use pyo3::prelude::*;
use space_robot::Scenario;
use space_robot::planner::Plan;

use crate::scenario::Scenario as PyScenario;
use crate::{Cancel, SimulationError, bar, chain, limits_of, provenance, run_detached, value_error};

/// Why planning gave no clear plan: a negative finding (a least-bad schedule stands in) or
/// a run-time failure.
pub(crate) enum PlanFailure {
    NoClearPlan(String),
    Failed(String),
}

/// Every automatic stage of `s` (or only `only`) planned by `planner` (default: the
/// registry's first model that can plan), as `xcheck plan` plans them
/// ([`judge::plan::plan_each`]): the plans, a stage without a clear schedule giving its
/// least-bad one, and the first failure.
pub(crate) fn plan_every_stage(
    s: &Scenario,
    only: Option<&str>,
    limits: &space_robot::Limits,
    planner: Option<&str>,
    cancel: &Cancel,
    show: bool,
) -> PyResult<(Vec<Plan>, Option<PlanFailure>)> {
    if !s.stages.iter().any(|st| st.is_auto() && only.is_none_or(|o| o == st.name)) {
        return Ok((Vec::new(), None));
    }
    let planner = judge::Registry::builtin().planner(planner, s, limits).map_err(|e| value_error(format!("planner_model: {e}")))?;
    let pb = bar(show, (s.duration * 100.0).round() as u64, "planning");
    let progress = |stage: &str, t: f64| {
        cancel.check();
        pb.set_prefix(format!("planning {stage}"));
        pb.set_position((t * 100.0).round() as u64);
    };
    let outcomes = judge::plan::plan_each(s, only, &*planner, limits, &progress);
    pb.finish_and_clear();
    let (mut plans, mut failure) = (Vec::new(), None);
    for (stage, outcome) in outcomes {
        match outcome {
            Ok(p) => plans.push(p),
            Err(e) => {
                let least_bad = e.fallback().cloned();
                let context = if least_bad.is_some() { "no clear plan for stage" } else { "planning stage" };
                let msg = format!("{context} {stage}: {}", chain(&e));
                failure.get_or_insert(if least_bad.is_some() { PlanFailure::NoClearPlan(msg) } else { PlanFailure::Failed(msg) });
                plans.extend(least_bad);
            }
        }
    }
    Ok((plans, failure))
}

/// The scenario with every automatic stage replaced by its plan.
pub(crate) fn with_plans(s: &Scenario, plans: &[Plan]) -> Scenario {
    judge::plan::splice_all(s, plans)
}

/// Plans that must be clear for a run to go on: a stage without one is a `SimulationError`
/// (the command line's exit 1 or 3 before a `simulate` or `compare`).
pub(crate) fn plan_for_run(
    s: &Scenario,
    only: Option<&str>,
    limits: &space_robot::Limits,
    cancel: &Cancel,
    show: bool,
) -> PyResult<(Scenario, Vec<Plan>)> {
    let (plans, failure) = plan_every_stage(s, only, limits, None, cancel, show)?;
    match failure {
        Some(PlanFailure::NoClearPlan(m) | PlanFailure::Failed(m)) => Err(SimulationError::new_err(m)),
        None => Ok((with_plans(s, &plans), plans)),
    }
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
    let (plans, failure) = run_detached(py, |cancel| plan_every_stage(&s, stage.as_deref(), &l, Some(planner_model), cancel, progress))?;
    if plans.is_empty() && failure.is_none() {
        return Err(value_error("scenario: has no stage with schedule = \"auto\""));
    }
    let (clear, message) = match failure {
        None => (true, None),
        Some(PlanFailure::NoClearPlan(m)) => (false, Some(m)),
        Some(PlanFailure::Failed(m)) => return Err(SimulationError::new_err(m)),
    };
    Ok(PlanResult { plans, scenario: s, command, message, clear })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PlanResult>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)
}

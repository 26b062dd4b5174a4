//! `compare`: every model on every stage, judged and audited ([`xcheck::app::compare`]), the
//! report's JSON, its folder (`report.html`, `report.json`, CSVs, plots) and its figures.

use engine::planner::Plan;
use pyo3::prelude::*;
use space_robot::Scenario;

use crate::observe::PyObserver;
use crate::scenario::Scenario as PyScenario;
use crate::simulate::{Solver, Trajectory, simulation_error};
use crate::{OutputError, ScenarioError, chain, guarded, limits_of, provenance, run_detached, value_error};

/// A comparison error as its exception, by its class ([`space_robot::Classify`]): bad
/// input a `ValueError`, a run that failed a `SimulationError`, writing an `OutputError`.
pub(crate) fn compare_error(e: judge::CompareError) -> PyErr {
    use space_robot::{Classify, ExitClass};
    match e {
        judge::CompareError::Simulation { source, model, stage } => simulation_error(source, &format!("{model} model, stage {stage}")),
        e if e.class() == ExitClass::BadInput => value_error(chain(&e)),
        e => OutputError::new_err(chain(&e)),
    }
}

/// The results of a comparison (`xcheck compare`).
#[pyclass(module = "xcheck._native", name = "CompareReport", frozen)]
pub struct CompareReport {
    results: Vec<judge::StageResult>,
    /// The scenario with its automatic stages planned.
    planned: Scenario,
    /// The scenario as given (the provenance's).
    given: Scenario,
    plans: Vec<Plan>,
    command: Vec<String>,
}

impl CompareReport {
    fn result(&self, stage: &str) -> PyResult<&judge::StageResult> {
        self.results
            .iter()
            .find(|r| r.stage == stage)
            .ok_or_else(|| value_error(format!("stage = {stage:?}: not compared; the stages are {}", self.stage_names().join(", "))))
    }
    fn stage_names(&self) -> Vec<String> {
        self.results.iter().map(|r| r.stage.clone()).collect()
    }
}

#[pymethods]
impl CompareReport {
    /// `report.json`, as `xcheck compare` writes it (and `--json` prints).
    fn to_json(&self) -> String {
        let prov = provenance(&self.given, self.command.clone());
        report::json::to_json(&report::json::report(&self.planned, &self.results, &prov))
    }

    /// `plans.json` of the automatic stages, or None when none was planned.
    fn plans_json(&self) -> Option<String> {
        (!self.plans.is_empty()).then(|| {
            let prov = provenance(&self.given, self.command.clone());
            report::json::Document::new(&prov, report::json::Plans { plans: &self.plans }).to_json()
        })
    }

    /// Writes the folder `xcheck compare --out DIR` writes (report.html, report.json,
    /// plans.json, per stage CSVs, SVG and PNG plots), replacing `dir` as a whole; returns
    /// the paths written.
    fn write(&self, py: Python<'_>, dir: std::path::PathBuf) -> PyResult<Vec<std::path::PathBuf>> {
        py.detach(|| {
            guarded(|| {
                report::check_comparison_folder(&dir).map_err(compare_error)?;
                let prov = provenance(&self.given, self.command.clone());
                report::write_comparison(&dir, &self.planned, &self.results, &prov, &[], &self.plans).map_err(compare_error)
            })
        })
    }

    /// The text `xcheck compare` prints.
    fn text(&self) -> String {
        report::text_summary(&self.results)
    }

    /// `xcheck compare`'s exit code: 0 the models agree and every run is certified clear.
    #[getter]
    fn exit_code(&self) -> i32 {
        judge::exit_code(&self.results)
    }

    /// The stages compared, in order.
    #[getter]
    fn stages(&self) -> Vec<String> {
        self.stage_names()
    }

    /// The models run, the reference first.
    #[getter]
    fn models(&self) -> Vec<String> {
        self.results.first().map_or_else(Vec::new, |r| r.runs.iter().map(|m| m.id.clone()).collect())
    }

    /// One model's run of one stage as a `Trajectory`.
    fn run(&self, stage: &str, model: &str) -> PyResult<Trajectory> {
        let r = self.result(stage)?;
        let m =
            r.run(model).ok_or_else(|| value_error(format!("model = {model:?}: not run; the models are {}", self.models().join(", "))))?;
        Ok(Trajectory {
            out: m.output.clone(),
            scenario: self.given.clone(),
            model: m.id.clone(),
            stage: stage.to_string(),
            command: vec!["simulate".into(), "--model".into(), m.id.clone(), "--stage".into(), stage.to_string()],
        })
    }

    /// The report's figure `name` of a stage as SVG text: `tip_path` (tip paths, obstacles,
    /// barriers and the arm), `distances`, `joints` or `drift`.
    #[pyo3(signature = (stage, name="tip_path"))]
    fn figure_svg(&self, py: Python<'_>, stage: &str, name: &str) -> PyResult<String> {
        let r = self.result(stage)?;
        py.detach(|| {
            guarded(|| {
                let model = space_robot::Model::new(&self.planned);
                let plots = report::plots::stage_plots(&model, r, false).map_err(compare_error)?;
                let names: Vec<&str> = plots.iter().map(|p| p.name.as_str()).collect();
                plots
                    .iter()
                    .find(|p| p.name == name)
                    .map(|p| p.svg.clone())
                    .ok_or_else(|| value_error(format!("name = {name:?}: no such figure; the figures are {}", names.join(", "))))
            })
        })
    }
}

/// An outside run as Python passes it: name, file, stage, label.
type ExternalTuple = (String, std::path::PathBuf, Option<String>, Option<String>);

/// The outside runs' specifications from Python's tuples.
fn external_specs(external: Option<Vec<ExternalTuple>>) -> Vec<judge::ExternalSpec> {
    external.unwrap_or_default().into_iter().map(|(name, file, stage, label)| judge::ExternalSpec { name, file, stage, label }).collect()
}

/// The `xcheck compare` command line of this call (for the provenance).
fn command_of(
    path: Option<&String>,
    stages: Option<&[String]>,
    ids: &[String],
    tolerances: [(&str, Option<f64>); 3],
    solver: &Solver,
    specs: &[judge::ExternalSpec],
) -> Vec<String> {
    let mut command = vec!["compare".to_string()];
    if let Some(p) = path {
        command.extend(["--scenario".into(), p.clone()]);
    }
    if let Some(st) = stages {
        command.extend(["--stage".into(), st.join(",")]);
    }
    command.extend(["--models".into(), ids.join(",")]);
    for (flag, v) in tolerances {
        if let Some(v) = v {
            command.extend([flag.into(), v.to_string()]);
        }
    }
    command.extend(solver.flags());
    for w in specs {
        let file = w.label.clone().unwrap_or_else(|| w.file.display().to_string());
        let stage = w.stage.as_ref().map_or(String::new(), |st| format!("@{st}"));
        command.extend(["--with".into(), format!("{}={file}{stage}", w.name)]);
    }
    command
}

/// `xcheck compare`: every model (the first the reference) on every stage or those named.
#[pyfunction(name = "compare")]
#[pyo3(signature = (scenario, models=None, stages=None, reference=None, tip_tol=None, joint_tol=None, interval_tol=None,
    integrator="bdf", dt=None, rtol=1e-8, atol=1e-10, substeps=None, progress=false, limits=None, external=None))]
#[allow(clippy::too_many_arguments)]
fn compare_py(
    py: Python<'_>,
    scenario: &PyScenario,
    models: Option<Vec<String>>,
    stages: Option<Vec<String>>,
    reference: Option<String>,
    tip_tol: Option<f64>,
    joint_tol: Option<f64>,
    interval_tol: Option<f64>,
    integrator: &str,
    dt: Option<f64>,
    rtol: f64,
    atol: f64,
    substeps: Option<&Bound<'_, PyAny>>,
    progress: bool,
    limits: crate::LimitsArg,
    external: Option<Vec<ExternalTuple>>,
) -> PyResult<CompareReport> {
    let substeps = crate::substeps_arg(substeps)?;
    let l = limits_of(limits)?;
    let stages = stages.filter(|v| v.as_slice() != ["all"]);
    let s = scenario.inner.clone();
    s.validate_with(&l).map_err(|e| ScenarioError::new_err(chain(&e)))?;
    let solver = Solver { integrator: integrator.into(), dt, rtol, atol, substeps };
    let tolerances = judge::Tolerances::given(tip_tol, joint_tol, interval_tol, ["tip_tol", "joint_tol", "interval_tol"])
        .map_err(|e| value_error(e.to_string()))?;
    let specs = external_specs(external);
    let registry = judge::Registry::builtin();
    let req = xcheck::app::CompareRequest {
        scenario: &s,
        stages: stages.as_deref(),
        models: models.as_deref(),
        reference: reference.as_deref(),
        tolerances,
        knobs: solver.knobs()?,
        external: &specs,
        read: &Default::default(),
    };
    let outcome = run_detached(py, |cancel| {
        let observer = PyObserver::new(cancel, progress);
        xcheck::app::compare(&observer.env(l, &registry), &req).map_err(crate::app_error)
    })?;
    let tols = [("--tip-tol", tip_tol), ("--joint-tol", joint_tol), ("--interval-tol", interval_tol)];
    let command = command_of(scenario.path.as_ref(), stages.as_deref(), &outcome.models, tols, &solver, &specs);
    Ok(CompareReport { results: outcome.results, planned: outcome.planned, given: s, plans: outcome.plans, command })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CompareReport>()?;
    m.add_function(wrap_pyfunction!(compare_py, m)?)
}

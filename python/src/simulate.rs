//! `simulate`: one model on one stage ([`xcheck::app::simulate`]), the trajectory as NumPy
//! arrays and the CSV of model.md §10.

use std::collections::BTreeMap;

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use space_robot::Scenario;
use space_robot::run::RunOutput;
use space_robot::summary::RunSummary;

use crate::observe::PyObserver;
use crate::scenario::Scenario as PyScenario;
use crate::{OutputError, ScenarioError, chain, guarded, limits_of, provenance, run_detached, value_error};

/// The solver settings of `simulate` and `compare` (the command line's `--integrator --dt
/// --rtol --atol --substeps`).
#[derive(Clone, Debug)]
pub(crate) struct Solver {
    pub integrator: String,
    pub dt: Option<f64>,
    pub rtol: f64,
    pub atol: f64,
    pub substeps: usize,
}

impl Solver {
    /// The command-line flags that give these settings (for the provenance).
    pub(crate) fn flags(&self) -> Vec<String> {
        let mut f = Vec::new();
        if self.integrator != "bdf" {
            f.extend(["--integrator".into(), self.integrator.clone()]);
        }
        if let Some(dt) = self.dt {
            f.extend(["--dt".into(), dt.to_string()]);
        }
        if self.rtol != 1e-8 {
            f.extend(["--rtol".into(), self.rtol.to_string()]);
        }
        if self.atol != 1e-10 {
            f.extend(["--atol".into(), self.atol.to_string()]);
        }
        if self.substeps != 1 {
            f.extend(["--substeps".into(), self.substeps.to_string()]);
        }
        f
    }

    /// The knobs, the integrator named as the command line names it; the application
    /// checks the rest as the command line's ([`judge::Knobs::resolve`]).
    pub(crate) fn knobs(&self) -> PyResult<judge::Knobs> {
        let name = &self.integrator;
        let integrator = judge::Integrator::from_name(name).map_err(|reason| value_error(format!("integrator = {name:?}: {reason}")))?;
        Ok(judge::Knobs { integrator, dt: self.dt, rtol: self.rtol, atol: self.atol, substeps: self.substeps })
    }
}

/// The built-in models' ids, the default reference first.
pub(crate) fn builtin_ids() -> Vec<String> {
    judge::Registry::builtin().ids().iter().map(|s| s.to_string()).collect()
}

/// A simulation error as its exception: a bad setting is a `ValueError`, the rest a
/// `SimulationError`.
pub(crate) fn simulation_error(e: space_robot::run::SimulationError, context: &str) -> PyErr {
    if space_robot::Classify::class(&e) == space_robot::ExitClass::Runtime {
        crate::SimulationError::new_err(format!("{context}: {}", chain(&e)))
    } else {
        value_error(chain(&e))
    }
}

/// A sampled run: every column of the trajectory CSV (docs/model.md §10) as NumPy arrays.
#[pyclass(module = "xcheck._native", name = "Trajectory", frozen)]
pub struct Trajectory {
    pub(crate) out: RunOutput,
    pub(crate) scenario: Scenario,
    /// The model's id.
    #[pyo3(get)]
    pub(crate) model: String,
    /// The stage's name.
    #[pyo3(get)]
    pub(crate) stage: String,
    pub(crate) command: Vec<String>,
}

fn col<'py>(
    py: Python<'py>,
    rows: &[space_robot::trajectory::Row],
    f: impl Fn(&space_robot::trajectory::Row) -> f64,
) -> Bound<'py, PyArray1<f64>> {
    rows.iter().map(f).collect::<Array1<f64>>().into_pyarray(py)
}

fn mat<'py>(
    py: Python<'py>,
    rows: &[space_robot::trajectory::Row],
    k: usize,
    f: impl Fn(&space_robot::trajectory::Row, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((rows.len(), k), |(i, j)| f(&rows[i], j)).into_pyarray(py)
}

#[pymethods]
impl Trajectory {
    /// The method's label, e.g. `bdf rtol=1e-8 atol=1e-10`.
    #[getter]
    fn method(&self) -> String {
        self.out.method.clone()
    }

    /// Number of samples N.
    fn __len__(&self) -> usize {
        self.out.trajectory.rows.len()
    }

    /// Time, s: shape (N,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        col(py, &self.out.trajectory.rows, |r| r.t)
    }

    /// Base pose: shape (N, 3), columns x (m), y (m), angle φ (rad).
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        mat(py, &self.out.trajectory.rows, 3, |r, j| [r.base.x, r.base.y, r.phi][j])
    }

    /// Relative joint angles θ_1 … θ_n, rad: shape (N, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        mat(py, &self.out.trajectory.rows, self.scenario.n_links(), |r, j| r.q[j])
    }

    /// Tip position, m: shape (N, 2).
    #[getter]
    fn tip<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        mat(py, &self.out.trajectory.rows, 2, |r, j| [r.tip.x, r.tip.y][j])
    }

    /// Reference tip position, m: shape (N, 2).
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        mat(py, &self.out.trajectory.rows, 2, |r, j| [r.reference.x, r.reference.y][j])
    }

    /// Active pair (a, b), 1-based: shape (N, 2), int64.
    #[getter]
    fn active<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let rows = &self.out.trajectory.rows;
        Array2::from_shape_fn((rows.len(), 2), |(i, j)| rows[i].active[j] as i64).into_pyarray(py)
    }

    /// Every CSV column by its name (`t`, `base_x`, …, `q1` … `qn`, `tip_x`, …,
    /// `pseudo_k`, `pseudo_arm_k`, `clearance_k`, `active` as text `a-b`, and the model's
    /// extra columns), each of shape (N,), in the CSV's order.
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = &self.out.trajectory.rows;
        let d = PyDict::new(py);
        let Some(first) = rows.first() else { return Ok(d) };
        let (n, n_obs) = (first.q.len(), first.obstacles.len());
        let extras = first.momentum.is_some() && first.angular_momentum.is_some();
        for name in space_robot::trajectory::header(n, n_obs, extras) {
            let value: Bound<'py, PyAny> = match name.as_str() {
                "t" => col(py, rows, |r| r.t).into_any(),
                "base_x" => col(py, rows, |r| r.base.x).into_any(),
                "base_y" => col(py, rows, |r| r.base.y).into_any(),
                "base_angle" => col(py, rows, |r| r.phi).into_any(),
                "tip_x" => col(py, rows, |r| r.tip.x).into_any(),
                "tip_y" => col(py, rows, |r| r.tip.y).into_any(),
                "ref_x" => col(py, rows, |r| r.reference.x).into_any(),
                "ref_y" => col(py, rows, |r| r.reference.y).into_any(),
                "active" => pyo3::types::PyList::new(py, rows.iter().map(|r| format!("{}-{}", r.active[0], r.active[1])))?.into_any(),
                "momentum_x" => col(py, rows, |r| r.momentum.map_or(f64::NAN, |m| m.x)).into_any(),
                "momentum_y" => col(py, rows, |r| r.momentum.map_or(f64::NAN, |m| m.y)).into_any(),
                "angular_momentum" => col(py, rows, |r| r.angular_momentum.unwrap_or(f64::NAN)).into_any(),
                other => {
                    let (kind, k) = other.rsplit_once('_').map_or((other, ""), |(a, b)| (a, b));
                    if let Some(j) = other.strip_prefix('q').and_then(|j| j.parse::<usize>().ok()) {
                        col(py, rows, |r| r.q[j - 1]).into_any()
                    } else {
                        let k: usize = k.parse().map_err(|_| crate::InternalError::new_err(format!("unexpected column {other}")))?;
                        match kind {
                            "pseudo" => col(py, rows, |r| r.obstacles[k - 1].pseudo).into_any(),
                            "pseudo_arm" => col(py, rows, |r| r.obstacles[k - 1].pseudo_arm).into_any(),
                            "clearance" => col(py, rows, |r| r.obstacles[k - 1].clearance).into_any(),
                            _ => return Err(crate::InternalError::new_err(format!("unexpected column {other}"))),
                        }
                    }
                }
            };
            d.set_item(name, value)?;
        }
        for (i, name) in self.out.trajectory.extra_columns.iter().enumerate() {
            d.set_item(name, col(py, rows, |r| r.extra[i]))?;
        }
        Ok(d)
    }

    /// The trajectory CSV, the bytes `xcheck simulate --out` writes.
    fn to_csv(&self, py: Python<'_>) -> PyResult<String> {
        py.detach(|| guarded(|| self.out.trajectory.to_csv().map_err(|e| value_error(chain(&e)))))
    }

    /// Writes the CSV to `path` whole or not at all (temporary file + rename), as `xcheck
    /// simulate --out PATH` does.
    fn write_csv(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        py.detach(|| {
            guarded(|| {
                space_robot::check_target(&path).map_err(|e| OutputError::new_err(chain(&e)))?;
                self.out.trajectory.write_csv_file(&path).map_err(|e| match e {
                    space_robot::TrajectoryError::Output(o) => OutputError::new_err(chain(&o)),
                    e => value_error(chain(&e)),
                })
            })
        })
    }

    /// The run's summary document, as `xcheck simulate --json` writes it (provenance,
    /// tracking, momentum, intervals, work counters).
    fn to_json(&self) -> String {
        let names: Vec<String> = self.scenario.obstacles.iter().map(|o| o.name.clone()).collect();
        let summary = RunSummary::of(&self.out.trajectory, &names);
        let prov = provenance(&self.scenario, self.command.clone());
        report::json::to_json(&report::json::SimulateDocument::of(&prov, &self.model, &self.stage, &self.out, &summary))
    }

    /// Work counters: steps, rejected_steps, rhs_evals, jacobian_evals, wall_time (s),
    /// output_time (s).
    #[getter]
    fn stats(&self) -> BTreeMap<&'static str, f64> {
        let s = &self.out.stats;
        BTreeMap::from([
            ("steps", s.steps as f64),
            ("rejected_steps", s.rejected_steps as f64),
            ("rhs_evals", s.rhs_evals as f64),
            ("jacobian_evals", s.jacobian_evals as f64),
            ("wall_time", s.wall_time),
            ("output_time", s.output_time),
        ])
    }

    /// The extra columns' names of this model (e.g. the bond graph's pad deflection).
    #[getter]
    fn extra_columns(&self) -> Vec<String> {
        self.out.trajectory.extra_columns.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory(model={:?}, stage={:?}, {} samples, {})",
            self.model,
            self.stage,
            self.out.trajectory.rows.len(),
            self.out.method
        )
    }
}

/// `xcheck simulate`: one model on one stage (an automatic stage planned first).
#[pyfunction]
#[pyo3(signature = (scenario, model="rigid", stage=None, integrator="bdf", dt=None, rtol=1e-8, atol=1e-10, substeps=None, progress=false, limits=None))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    scenario: &PyScenario,
    model: &str,
    stage: Option<String>,
    integrator: &str,
    dt: Option<f64>,
    rtol: f64,
    atol: f64,
    substeps: Option<&Bound<'_, PyAny>>,
    progress: bool,
    limits: crate::LimitsArg,
) -> PyResult<Trajectory> {
    let substeps = crate::substeps_arg(substeps)?;
    let l = limits_of(limits)?;
    let s = scenario.inner.clone();
    s.validate_with(&l).map_err(|e| ScenarioError::new_err(chain(&e)))?;
    let stage = stage.unwrap_or_else(|| s.stages[0].name.clone());
    let solver = Solver { integrator: integrator.into(), dt, rtol, atol, substeps };
    let knobs = solver.knobs()?;
    let mut command = vec!["simulate".to_string(), "--model".into(), model.into(), "--stage".into(), stage.clone()];
    if let Some(p) = &scenario.path {
        command.extend(["--scenario".into(), p.clone()]);
    }
    command.extend(solver.flags());
    let registry = judge::Registry::builtin();
    let run = run_detached(py, |cancel| {
        let observer = PyObserver::new(cancel, progress);
        let req = xcheck::app::SimulateRequest { scenario: &s, model, stage: Some(&stage), knobs };
        xcheck::app::simulate(&observer.env(l, &registry), &req).map_err(crate::app_error)
    })?;
    // The provenance holds the scenario as given, as the command line's does.
    Ok(Trajectory { out: run.output, scenario: s, model: model.to_string(), stage, command })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Trajectory>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add("MODELS", builtin_ids())
}

//! `audit`: the exact collision audit ([`xcheck::app::audit`]) of a trajectory held in NumPy arrays,
//! streamed from the arrays without a copy, on the threads `xcheck audit` uses.

use numpy::PyReadonlyArray1;
use numpy::PyReadonlyArray2;
use numpy::ndarray::{ArrayView1, ArrayView2};
use pyo3::prelude::*;
use space_robot::math::Vec2;
use space_robot::trajectory::{ANGLE_LIMIT, POSITION_LIMIT, ReadOptions, Sample, TIME_LIMIT};

use crate::observe::PyObserver;
use crate::scenario::Scenario as PyScenario;
use crate::{Cancel, ScenarioError, chain, limits_of, provenance, run_detached, value_error};

/// The arrays as a sample source: row i is sample i (its `line` i + 2, the line it would have
/// in a CSV with a header). Checked before the audit starts ([`check`]).
struct Arrays<'a> {
    t: ArrayView1<'a, f64>,
    base: ArrayView2<'a, f64>,
    q: ArrayView2<'a, f64>,
    opts: ReadOptions,
    next: usize,
    sample: Sample,
    cancel: &'a Cancel,
}

impl judge::audit::SampleSource for Arrays<'_> {
    fn next_sample(&mut self) -> Result<Option<&Sample>, space_robot::TrajectoryError> {
        let i = self.next;
        if i == self.t.len() {
            return Ok(None);
        }
        if i % 4096 == 0 {
            self.cancel.check();
        }
        self.next += 1;
        let s = &mut self.sample;
        s.line = i as u64 + 2;
        s.t = self.t[i];
        s.base = Vec2::new(self.base[(i, 0)], self.base[(i, 1)]);
        s.phi = self.opts.radians(self.base[(i, 2)]);
        let mut prev = s.phi;
        for j in 0..s.q.len() {
            let v = self.opts.radians(self.q[(i, j)]);
            s.q[j] = self.opts.relative(v, prev);
            prev = v;
        }
        Ok(Some(&self.sample))
    }
}

/// Refuses what a CSV reader would refuse, naming the argument, the row and the column: a
/// wrong shape, a value that is not finite or beyond the reader's limits, times that do not
/// increase.
fn check(t: &ArrayView1<f64>, base: &ArrayView2<f64>, q: &ArrayView2<f64>, n: usize, opts: &ReadOptions, max_rows: u64) -> PyResult<()> {
    let rows = t.len();
    if rows < 2 {
        return Err(value_error(format!("t: {rows} sample(s): at least two are needed (there is no motion between samples to audit)")));
    }
    if rows as u64 > max_rows {
        return Err(value_error(format!(
            "t: {rows} samples, more than the audit reads ({max_rows}, 10 × limits['samples']; raise it with limits={{'samples': N}})"
        )));
    }
    if base.dim() != (rows, 3) {
        return Err(value_error(format!("base: shape {:?}, expected ({rows}, 3) (x, y, angle per sample of t)", base.dim())));
    }
    if q.dim() != (rows, n) {
        return Err(value_error(format!(
            "q: shape {:?}, expected ({rows}, {n}): one row per sample of t, one column per joint of the scenario's {n} links",
            q.dim()
        )));
    }
    let bad = |what: String, v: f64, why: &str| Err(value_error(format!("{what} = {}: {why}", space_robot::error::short_number(v))));
    let mut previous = f64::NEG_INFINITY;
    for i in 0..rows {
        let ti = t[i];
        if !ti.is_finite() {
            return bad(format!("t[{i}]"), ti, "not a finite number");
        }
        if ti.abs() > TIME_LIMIT {
            return bad(format!("t[{i}]"), ti, &format!("beyond the limit ±{TIME_LIMIT:e} s"));
        }
        if ti <= previous {
            return bad(format!("t[{i}]"), ti, &format!("not after t[{}] = {previous}", i - 1));
        }
        previous = ti;
        for j in 0..3 {
            let v = base[(i, j)];
            let (limit, unit) = if j < 2 { (POSITION_LIMIT, "m") } else { (ANGLE_LIMIT, "rad") };
            let r = if j < 2 { v } else { opts.radians(v) };
            if !v.is_finite() {
                return bad(format!("base[{i}, {j}]"), v, "not a finite number");
            }
            if r.abs() > limit {
                return bad(format!("base[{i}, {j}]"), v, &format!("beyond the limit ±{limit:e} {unit}"));
            }
        }
        for j in 0..n {
            let v = q[(i, j)];
            if !v.is_finite() {
                return bad(format!("q[{i}, {j}]"), v, "not a finite number");
            }
            if opts.radians(v).abs() > ANGLE_LIMIT {
                return bad(format!("q[{i}, {j}]"), v, &format!("beyond the limit ±{ANGLE_LIMIT:e} rad"));
            }
        }
    }
    Ok(())
}

/// The audit report (`xcheck audit --json`).
#[pyclass(module = "xcheck._native", name = "AuditReport", frozen)]
pub struct AuditReport {
    pub(crate) report: judge::AuditReport,
    pub(crate) scenario: space_robot::Scenario,
    pub(crate) command: Vec<String>,
}

#[pymethods]
impl AuditReport {
    /// The `xcheck audit --json` document (provenance and the audit), as a string.
    fn to_json(&self) -> String {
        let prov = provenance(&self.scenario, self.command.clone());
        report::json::Document::new(&prov, &self.report).to_json()
    }

    /// The human-readable text `xcheck audit` prints.
    fn text(&self) -> String {
        self.report.text()
    }

    /// `xcheck audit`'s exit code: 0 certified clear, 1 a contact or a span not certified.
    #[getter]
    fn exit_code(&self) -> i32 {
        self.report.exit_code()
    }
}

/// `xcheck audit` of arrays: `t` (N,), `base` (N, 3) as x, y, angle, `q` (N, n) joint angles.
#[pyfunction]
#[pyo3(signature = (scenario, t, base, q, degrees=false, absolute_angles=false, limits=None))]
#[allow(clippy::too_many_arguments)]
fn audit(
    py: Python<'_>,
    scenario: &PyScenario,
    t: PyReadonlyArray1<'_, f64>,
    base: PyReadonlyArray2<'_, f64>,
    q: PyReadonlyArray2<'_, f64>,
    degrees: bool,
    absolute_angles: bool,
    limits: crate::LimitsArg,
) -> PyResult<AuditReport> {
    let l = limits_of(limits)?;
    let s = scenario.inner.clone();
    s.validate_with(&l).map_err(|e| ScenarioError::new_err(chain(&e)))?;
    let (t, base, q) = (t.as_array(), base.as_array(), q.as_array());
    let opts = ReadOptions { degrees, absolute_angles, ..ReadOptions::default() };
    let n = s.n_links();
    let mut command = vec!["audit".to_string(), "(arrays)".into()];
    if let Some(p) = &scenario.path {
        command.extend(["--scenario".into(), p.clone()]);
    }
    if degrees {
        command.push("--degrees".into());
    }
    if absolute_angles {
        command.push("--absolute-angles".into());
    }
    let report = run_detached(py, |cancel| {
        let settings = judge::AuditSettings::within(&l);
        check(&t, &base, &q, n, &opts, settings.max_rows)?;
        let sample = Sample {
            q: vec![0.0; n],
            obstacles: vec![space_robot::trajectory::OptionalObstacleColumns::default(); s.obstacles.len()],
            ..Sample::default()
        };
        let mut source = Arrays { t, base, q, opts, next: 0, sample, cancel };
        let (registry, observer) = (judge::Registry::builtin(), PyObserver::new(cancel, false));
        let env = observer.env(l, &registry);
        xcheck::app::audit(&env, &s, xcheck::app::AuditSource::Samples(&mut source)).map_err(crate::app_error)
    })?;
    Ok(AuditReport { report, scenario: s, command })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<AuditReport>()?;
    m.add_function(wrap_pyfunction!(audit, m)?)
}

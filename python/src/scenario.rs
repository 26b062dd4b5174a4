//! `Scenario`: the built-in paper scenario and its variants, a TOML file or string, to TOML.

use pyo3::prelude::*;
use space_robot::Scenario as Inner;
use xcheck::app::Builtin;

use crate::{ScenarioError, chain, guarded, limits_of};

/// A validated scenario (docs/model.md §9).
#[pyclass(module = "xcheck._native", name = "Scenario", frozen)]
#[derive(Clone)]
pub struct Scenario {
    pub(crate) inner: Inner,
    /// The file it came from, if any (the command line's `--scenario`).
    pub(crate) path: Option<String>,
}

fn invalid(e: space_robot::ScenarioError) -> PyErr {
    ScenarioError::new_err(chain(&e))
}

#[pymethods]
impl Scenario {
    /// The built-in paper scenario (`xcheck scenario`); `links=N` cuts its arm into N equal
    /// links (`--links N`), `auto` gives the automatic stage (`--auto`), `moving` the moving
    /// obstacle (`--moving`).
    #[staticmethod]
    #[pyo3(signature = (links=None, auto=false, moving=false, limits=None))]
    fn paper(links: Option<&Bound<'_, PyAny>>, auto: bool, moving: bool, limits: crate::LimitsArg) -> PyResult<Self> {
        guarded(|| {
            let l = limits_of(limits)?;
            let top = l.max_links as u64;
            let links = links.map(|v| crate::whole_arg("links", v, (1, top), &top.to_string(), ScenarioError::new_err)).transpose()?;
            let links = links.map(|n| n as usize);
            let key = |k: &str| crate::value_error(format!("{k}: combine at most one of links, auto and moving"));
            let which = match (links, auto, moving) {
                (Some(n), false, false) => Builtin::Links(n),
                (None, true, false) => Builtin::Auto,
                (None, false, true) => Builtin::Moving,
                (None, false, false) => Builtin::Paper,
                (Some(_), _, _) => return Err(key("links")),
                _ => return Err(key("auto, moving")),
            };
            let inner = which.scenario(&l).map_err(invalid)?;
            inner.validate_with(&l).map_err(|e| ScenarioError::new_err(format!("the built-in scenario: {}", chain(&e))))?;
            Ok(Self { inner, path: None })
        })
    }

    /// Loads and validates a scenario file (`--scenario FILE`).
    #[staticmethod]
    #[pyo3(signature = (path, limits=None))]
    fn load(path: std::path::PathBuf, limits: crate::LimitsArg) -> PyResult<Self> {
        guarded(|| {
            let l = limits_of(limits)?;
            let inner = Inner::from_file_with(&path, &l).map_err(invalid)?;
            Ok(Self { inner, path: Some(path.display().to_string()) })
        })
    }

    /// Parses and validates scenario TOML text.
    #[staticmethod]
    #[pyo3(signature = (text, limits=None))]
    fn from_toml(text: &str, limits: crate::LimitsArg) -> PyResult<Self> {
        guarded(|| {
            let l = limits_of(limits)?;
            Ok(Self { inner: Inner::from_toml_str_with(text, &l).map_err(invalid)?, path: None })
        })
    }

    /// The scenario as canonical TOML (`Scenario.from_toml` reads it back to the same scenario).
    fn to_toml(&self) -> String {
        self.inner.to_toml_string()
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Number of links n (joints q1 … qn).
    #[getter]
    fn n_links(&self) -> usize {
        self.inner.n_links()
    }

    /// The stages' names, in order.
    #[getter]
    fn stages(&self) -> Vec<String> {
        self.inner.stages.iter().map(|s| s.name.clone()).collect()
    }

    /// The stages whose schedule is `"auto"` (planned before they run).
    #[getter]
    fn auto_stages(&self) -> Vec<String> {
        self.inner.stages.iter().filter(|s| s.is_auto()).map(|s| s.name.clone()).collect()
    }

    /// The obstacles' names, in order (column k of `clearance_k` is obstacle k).
    #[getter]
    fn obstacles(&self) -> Vec<String> {
        self.inner.obstacles.iter().map(|o| o.name.clone()).collect()
    }

    /// Simulated time of every stage, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration
    }

    /// Time between samples (CSV rows), s.
    #[getter]
    fn sample_interval(&self) -> f64 {
        self.inner.sample_interval
    }

    /// The file the scenario was loaded from, or None.
    #[getter]
    fn path(&self) -> Option<String> {
        self.path.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}: {} links, {} obstacles, stages {})",
            self.inner.name,
            self.inner.n_links(),
            self.inner.obstacles.len(),
            self.stages().join(", ")
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner.to_toml_string() == other.inner.to_toml_string()
    }

    fn __reduce__(&self, py: Python<'_>) -> PyResult<(Py<PyAny>, (String,))> {
        let from_toml = py.get_type::<Self>().getattr("from_toml")?.unbind();
        Ok((from_toml, (self.inner.to_toml_string(),)))
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scenario>()
}

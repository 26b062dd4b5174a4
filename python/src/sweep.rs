//! `sweep`: validation campaigns. The campaign itself runs as `xcheck sweep` in a child
//! process (the Python side starts it: its own signal handling, exit codes and resumable
//! folder, as on a cluster); here are what the Python side needs of ::compare::sweep.

use pyo3::prelude::*;

use crate::{chain, limits_of, value_error};

/// A sweep file given as a dict (in JSON) as TOML text, checked as `xcheck sweep` checks a
/// file (the base scenario is resolved against `dir`).
#[pyfunction]
#[pyo3(signature = (json, dir, limits=None))]
fn sweep_toml(json: &str, dir: std::path::PathBuf, limits: crate::LimitsArg) -> PyResult<String> {
    crate::guarded(|| {
        let value: toml::Value = serde_json::from_str(json)
            .map_err(|e| value_error(format!("sweep: cannot be written as TOML ({e}); use numbers, strings, lists and dicts")))?;
        let text = toml::to_string(&value).map_err(|e| value_error(format!("sweep: cannot be written as TOML ({e})")))?;
        let l = limits_of(limits)?;
        let invalid = |e: campaign::SweepError| crate::ScenarioError::new_err(chain(&e));
        let file = campaign::SweepFile::from_toml_str(&text).map_err(invalid)?;
        let base = campaign::load_base(&file.base, &dir, &l).map_err(invalid)?;
        campaign::Sweep::new(file, base, &judge::Setup { limits: l, ..Default::default() }).map_err(invalid)?;
        Ok(text)
    })
}

/// The commented example sweep file (`xcheck sweep --example`).
#[pyfunction]
fn sweep_example() -> &'static str {
    campaign::EXAMPLE
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sweep_toml, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_example, m)?)
}

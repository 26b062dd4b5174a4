//! The robot as MJCF and URDF (`xcheck export`), and the rigid model's dynamics at a given
//! state for an outside engine's check (docs/model.md §11): `export_mjcf`, `export_urdf`,
//! `mass_matrix`, `free_accelerations`.

use judge::ReferenceModel as RigidModel;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use xcheck::app::RobotFormat;

use crate::scenario::Scenario;
use crate::{STATE_LIMIT, guarded, value_error, vector};

/// The robot of `scenario` as MJCF text (`xcheck export mjcf`).
#[pyfunction]
fn export_mjcf(scenario: &Scenario) -> PyResult<String> {
    guarded(|| xcheck::app::export(&scenario.inner, RobotFormat::Mjcf).map_err(|e| value_error(e.to_string())))
}

/// The robot of `scenario` as URDF text (`xcheck export urdf`).
#[pyfunction]
fn export_urdf(scenario: &Scenario) -> PyResult<String> {
    guarded(|| xcheck::app::export(&scenario.inner, RobotFormat::Urdf).map_err(|e| value_error(e.to_string())))
}

/// Largest |τ_j| given to the dynamics, N m: 1e6 × the largest gain's reach.
const TORQUE_LIMIT: f64 = 1e18;

fn pose(base: &Bound<'_, PyAny>) -> PyResult<[f64; 3]> {
    let b = vector("base", base, 3, STATE_LIMIT)?;
    Ok([b[0], b[1], b[2]])
}

/// The rigid model's mass matrix M(q), (n + 3, n + 3), at `base` = (X, Y, phi) and relative
/// joint angles `q` (n,), in the coordinates (X, Y, phi, theta_1..n) with the base CM's
/// velocity in world axes.
#[pyfunction]
fn mass_matrix<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    base: Bound<'py, PyAny>,
    q: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = guarded(|| {
        let n = scenario.inner.n_links();
        Ok(RigidModel::new(&scenario.inner).mass_matrix_at(pose(&base)?, &vector("q", &q, n, STATE_LIMIT)?))
    })?;
    Ok(Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py))
}

/// The rigid model's accelerations (n + 3,) of the free robot (no controller, no damping)
/// under joint torques `tau` (n,, N m), at `base`, `q`, `base_velocity` (Xdot, Ydot, phidot)
/// and `qdot` (n,).
#[pyfunction]
fn free_accelerations<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    base: Bound<'py, PyAny>,
    q: Bound<'py, PyAny>,
    base_velocity: Bound<'py, PyAny>,
    qdot: Bound<'py, PyAny>,
    tau: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let a = guarded(|| {
        let n = scenario.inner.n_links();
        let v = vector("base_velocity", &base_velocity, 3, STATE_LIMIT)?;
        let (q, qdot) = (vector("q", &q, n, STATE_LIMIT)?, vector("qdot", &qdot, n, STATE_LIMIT)?);
        let tau = vector("tau", &tau, n, TORQUE_LIMIT)?;
        Ok(RigidModel::new(&scenario.inner).free_accelerations(pose(&base)?, &q, [v[0], v[1], v[2]], &qdot, &tau))
    })?;
    Ok(a.iter().copied().collect::<Vec<f64>>().into_pyarray(py))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(export_mjcf, m)?)?;
    m.add_function(wrap_pyfunction!(export_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(mass_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(free_accelerations, m)?)?;
    Ok(())
}

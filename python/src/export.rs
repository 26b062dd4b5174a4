//! The robot as MJCF and URDF (`xcheck export`), and the rigid model's dynamics at a given
//! state for an outside engine's check (docs/model.md §11): `export_mjcf`, `export_urdf`,
//! `mass_matrix`, `free_accelerations`.

use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1};
use pyo3::prelude::*;
use rigid_model::RigidModel;

use crate::scenario::Scenario;
use crate::{guarded, value_error, vector};

/// The robot of `scenario` as MJCF text (`xcheck export mjcf`).
#[pyfunction]
fn export_mjcf(scenario: &Scenario) -> PyResult<String> {
    guarded(|| export::mjcf(&scenario.inner).map_err(|e| value_error(e.to_string())))
}

/// The robot of `scenario` as URDF text (`xcheck export urdf`).
#[pyfunction]
fn export_urdf(scenario: &Scenario) -> PyResult<String> {
    guarded(|| export::urdf(&scenario.inner).map_err(|e| value_error(e.to_string())))
}

fn pose(base: &PyArrayLike1<'_, f64, AllowTypeChange>) -> PyResult<[f64; 3]> {
    let b = vector("base", base, 3)?;
    Ok([b[0], b[1], b[2]])
}

/// The rigid model's mass matrix M(q), (n + 3, n + 3), at `base` = (X, Y, phi) and relative
/// joint angles `q` (n,), in the coordinates (X, Y, phi, theta_1..n) with the base CM's
/// velocity in world axes.
#[pyfunction]
fn mass_matrix<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    base: PyArrayLike1<'py, f64, AllowTypeChange>,
    q: PyArrayLike1<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = guarded(|| {
        let n = scenario.inner.n_links();
        Ok(RigidModel::new(&scenario.inner).mass_matrix_at(pose(&base)?, vector("q", &q, n)?))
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
    base: PyArrayLike1<'py, f64, AllowTypeChange>,
    q: PyArrayLike1<'py, f64, AllowTypeChange>,
    base_velocity: PyArrayLike1<'py, f64, AllowTypeChange>,
    qdot: PyArrayLike1<'py, f64, AllowTypeChange>,
    tau: PyArrayLike1<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let a = guarded(|| {
        let n = scenario.inner.n_links();
        let v = vector("base_velocity", &base_velocity, 3)?;
        let (q, qdot, tau) = (vector("q", &q, n)?, vector("qdot", &qdot, n)?, vector("tau", &tau, n)?);
        Ok(RigidModel::new(&scenario.inner).free_accelerations(pose(&base)?, q, [v[0], v[1], v[2]], qdot, tau))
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

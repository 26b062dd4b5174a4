//! `xcheck._native`: the Python package's native module. The Python part (`python/xcheck/`)
//! wraps it into the public API; every function here is a thin call of the crates the command
//! line uses.
//!
//! One module per API area, and only these name the crates' paths (`use judge::…` lives in
//! `simulate.rs`, `audit.rs`, `compare.rs`, `plan.rs` and `sweep.rs`): [`scenario`],
//! [`simulate`], [`audit`], [`compare`], [`plan`], [`sweep`], [`controller`], [`cli`].
//!
//! What every call shares lives here: the exceptions, [`run_detached`] (the work on a Rust
//! thread with the GIL released, Ctrl-C turned into `KeyboardInterrupt` through a
//! cancellation flag that the work's progress callback checks) and [`guarded`] (no Rust panic
//! ever reaches Python: it becomes `xcheck.InternalError`).

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, mpsc};
use std::time::Duration;

use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use space_robot::error::short_number;

mod audit;
mod cli;
mod compare;
mod controller;
mod export;
mod observe;
mod plan;
mod scenario;
mod simulate;
mod sweep;

pyo3::create_exception!(
    _native,
    ScenarioError,
    PyValueError,
    "A scenario that does not validate: the message is the command line's one line naming the key and the value."
);
pyo3::create_exception!(
    _native,
    SimulationError,
    PyRuntimeError,
    "A run failed at run time (diverged, over its work budget, out of memory): the command line's exit 3."
);
pyo3::create_exception!(
    _native,
    OutputError,
    PyOSError,
    "Writing an output failed (the command line's exit 3) or its path is unusable; nothing was half-written."
);
pyo3::create_exception!(_native, InternalError, PyRuntimeError, "A Rust panic inside xcheck (a bug): caught before it reached Python.");

pub(crate) use space_robot::error::chain;

/// An application error as its exception: a scenario's a `ScenarioError`, a run's or a
/// plan's failure a `SimulationError`, a comparison's by its class, other bad input a
/// `ValueError`.
pub(crate) fn app_error(e: xcheck::app::AppError) -> PyErr {
    use space_robot::{Classify, ExitClass};
    use xcheck::app::AppError;
    match e {
        AppError::Scenario(e) => ScenarioError::new_err(chain(&e)),
        AppError::Compare(e) => compare::compare_error(e),
        e if matches!(e, AppError::Plan(_) | AppError::Run { .. }) || e.class() == ExitClass::Runtime => {
            SimulationError::new_err(chain(&e))
        }
        e => value_error(chain(&e)),
    }
}

pub(crate) fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// Largest |value| of a state vector given to the controller or the dynamics (positions m,
/// angles rad, rates m/s and rad/s): the trajectory reader's bounds, the same everywhere.
pub(crate) const STATE_LIMIT: f64 = space_robot::trajectory::ANGLE_LIMIT;

/// A 1-D argument `name` of `n` finite real numbers within ±`limit`, from a NumPy array or
/// anything NumPy reads as one, or a one-line `ValueError` naming it: a masked array (its
/// mask would be ignored), complex or non-numeric values, another shape.
pub(crate) fn vector(name: &str, obj: &Bound<'_, PyAny>, n: usize, limit: f64) -> PyResult<Vec<f64>> {
    let py = obj.py();
    let exact = obj.get_type().name().is_ok_and(|t| t.to_string() == "ndarray");
    let arr = if exact {
        obj.clone()
    } else {
        if obj.is_instance(&py.import("numpy.ma")?.getattr("MaskedArray")?)? {
            return Err(value_error(format!("{name}: a masked array (its mask would be ignored): pass {name}.filled(...)")));
        }
        let first_line = |e: PyErr| e.to_string().lines().next().unwrap_or("").to_string();
        py.import("numpy")?
            .call_method1("asarray", (obj,))
            .map_err(|e| value_error(format!("{name}: not an array of numbers ({})", first_line(e))))?
    };
    let dtype = arr.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u" | "f") {
        return Err(value_error(format!("{name}: values of dtype {} (expected real numbers)", dtype.str()?)));
    }
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    if shape != [n] {
        let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
        let shown = if dims.len() == 1 { format!("({},)", dims[0]) } else { format!("({})", dims.join(", ")) };
        return Err(value_error(format!("{name}: shape {shown}, expected ({n},)")));
    }
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = arr.extract()?;
    let v = a.as_array().to_vec();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(value_error(format!("{name}[{i}] = {}: not a finite number", v[i])));
    }
    if let Some(i) = v.iter().position(|x| x.abs() > limit) {
        return Err(value_error(format!("{name}[{i}] = {}: beyond the limit ±{limit:e}", short_number(v[i]))));
    }
    Ok(v)
}

/// Marks the unwinding of a cancelled run (never printed: `resume_unwind` skips the panic hook).
struct Cancelled;

/// The cancellation flag of one call: set on Ctrl-C, checked by the work's progress callback.
#[derive(Default)]
pub(crate) struct Cancel(AtomicBool);

impl Cancel {
    /// The flag itself, for work that polls it (the audit's search between samples).
    pub(crate) fn flag(&self) -> &AtomicBool {
        &self.0
    }

    /// Stops the work here when Ctrl-C was pressed: unwinds to [`run_detached`], dropping (and
    /// so removing) every temporary output file on the way.
    pub(crate) fn check(&self) {
        if self.0.load(Ordering::Relaxed) {
            std::panic::resume_unwind(Box::new(Cancelled));
        }
    }
}

/// A progress bar on stderr over `len` units, or a hidden one unless `show`.
pub(crate) fn bar(show: bool, len: u64, label: &str) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(len);
    pb.set_style(xcheck::time_style());
    pb.set_prefix(label.to_string());
    pb
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| p.downcast_ref::<String>().cloned()).unwrap_or_else(|| "(no message)".into())
}

fn from_unwind<T>(r: std::thread::Result<PyResult<T>>) -> PyResult<T> {
    match r {
        Ok(r) => r,
        Err(p) if p.is::<Cancelled>() => Err(PyKeyboardInterrupt::new_err("interrupted")),
        Err(p) => Err(InternalError::new_err(format!("internal error (a Rust panic, please report it): {}", panic_message(&*p)))),
    }
}

/// Runs `f` on this thread, a panic turned into `InternalError`: for the quick calls.
pub(crate) fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    from_unwind(catch_unwind(AssertUnwindSafe(f)))
}

/// Stack of the worker thread: the main thread's usual 8 MiB, as the command line has.
const WORKER_STACK: usize = 8 << 20;

/// Runs `work` on a Rust thread while this one, without the GIL, waits for it and checks for
/// signals every 50 ms. On Ctrl-C the flag is set, the work unwinds at its next
/// [`Cancel::check`] (temporary files removed by their owners' `Drop`), and
/// `KeyboardInterrupt` is raised once it has stopped. A panic becomes `InternalError`.
pub(crate) fn run_detached<T: Send>(py: Python<'_>, work: impl FnOnce(&Cancel) -> PyResult<T> + Send) -> PyResult<T> {
    let cancel = Cancel::default();
    let (tx, rx) = mpsc::channel();
    let rx = Mutex::new(rx);
    std::thread::scope(|s| {
        let c = &cancel;
        std::thread::Builder::new()
            .name("xcheck-worker".into())
            .stack_size(WORKER_STACK)
            .spawn_scoped(s, move || {
                let _ = tx.send(catch_unwind(AssertUnwindSafe(|| work(c))));
            })
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start a thread: {e}")))?;
        let mut interrupted: Option<PyErr> = None;
        loop {
            let got = py.detach(|| rx.lock().unwrap_or_else(std::sync::PoisonError::into_inner).recv_timeout(Duration::from_millis(50)));
            match got {
                Ok(r) => {
                    return match interrupted {
                        Some(e) => Err(e),
                        None => from_unwind(r),
                    };
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if interrupted.is_none()
                        && let Err(e) = py.check_signals()
                    {
                        cancel.0.store(true, Ordering::Relaxed);
                        interrupted = Some(e);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(InternalError::new_err("the worker thread ended without a result"));
                }
            }
        }
    })
}

/// The budgets of a call: the defaults with each `{key: value}` of `limits` set as
/// `--limit key=value` would set it.
/// A `limits` argument as Python gives it: any values, checked by [`limit_values`].
pub(crate) type LimitsArg<'py> = Option<std::collections::BTreeMap<String, Bound<'py, PyAny>>>;

/// The limits' values as whole numbers; a fraction, a bool, a string or a number outside
/// 0 … 2^64 − 1 is a `ScenarioError` naming the key and the value (not pyo3's OverflowError).
pub(crate) fn limit_values(limits: LimitsArg) -> PyResult<std::collections::BTreeMap<String, u64>> {
    let mut out = std::collections::BTreeMap::new();
    for (k, v) in limits.unwrap_or_default() {
        let n = whole_arg(&format!("limits['{k}']"), &v, (1, u64::MAX), "2^64 - 1", ScenarioError::new_err)?;
        out.insert(k, n);
    }
    Ok(out)
}

/// A whole-number argument `name` within `range` (its top shown as `top`); a fraction, a
/// bool, a string or a number outside it is `err` naming the argument and the value (not
/// pyo3's OverflowError or TypeError).
pub(crate) fn whole_arg(name: &str, v: &Bound<'_, PyAny>, range: (u64, u64), top: &str, err: fn(String) -> PyErr) -> PyResult<u64> {
    let n = if v.is_instance_of::<pyo3::types::PyBool>() { None } else { v.extract::<u64>().ok() };
    match n {
        Some(n) if (range.0..=range.1).contains(&n) => Ok(n),
        _ => {
            let shown = v.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
            Err(err(format!("{name} = {shown}: must be a whole number from {} to {top}", range.0)))
        }
    }
}

/// `substeps` of `simulate` and `compare`: a whole number from 1 (`--substeps`).
pub(crate) fn substeps_arg(v: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    let Some(v) = v else { return Ok(1) };
    let n = whole_arg("substeps", v, (1, u32::MAX as u64), "2^32 - 1", PyValueError::new_err)?;
    Ok(n as usize)
}

pub(crate) fn limits_of(limits: LimitsArg) -> PyResult<space_robot::Limits> {
    let mut l = space_robot::Limits::default();
    for (k, v) in limit_values(limits)? {
        l.set(&format!("{k}={v}")).map_err(|e| ScenarioError::new_err(chain(&e)))?;
    }
    Ok(l)
}

/// This build's provenance for a call named like the command line it matches.
pub(crate) fn provenance(s: &space_robot::Scenario, command: Vec<String>) -> space_robot::provenance::Provenance {
    let mut line = vec!["xcheck".to_string()];
    line.extend(command);
    space_robot::provenance::Provenance::new(&xcheck::build_info(), s, line)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("OutputError", py.get_type::<OutputError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    scenario::register(m)?;
    simulate::register(m)?;
    audit::register(m)?;
    self::compare::register(m)?;
    plan::register(m)?;
    sweep::register(m)?;
    controller::register(m)?;
    cli::register(m)?;
    export::register(m)?;
    Ok(())
}

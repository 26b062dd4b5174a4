//! `main`: the command line (`xcheck::run`) in this process, as the `xcheck` console script
//! and `xcheck.main(argv)` run it.

use pyo3::prelude::*;

/// Runs the command line on `argv` (without the program's name) and returns its exit code.
/// It is the command line: SIGINT / SIGTERM while it runs remove every temporary output file
/// and end the process with 130 / 143, as `xcheck` does.
#[pyfunction]
fn run_cli(py: Python<'_>, argv: Vec<String>) -> PyResult<i32> {
    py.detach(|| {
        crate::guarded(|| {
            use signal_hook::consts::{SIGINT, SIGTERM};
            let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])
                .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("cannot handle SIGINT/SIGTERM: {e}")))?;
            let handle = signals.handle();
            let watcher = std::thread::spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    space_robot::exit_removing_temps(128 + sig);
                }
            });
            let mut args = vec!["xcheck".to_string()];
            args.extend(argv);
            let code = xcheck::run(args);
            handle.close();
            let _ = watcher.join();
            Ok(code)
        })
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_cli, m)?)
}

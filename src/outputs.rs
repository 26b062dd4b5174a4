//! What every command shares about its outputs: the provenance of this build and run, and
//! whether human-readable text may go to standard output (`--quiet`, or a `--json -` that
//! owns it).

use std::sync::atomic::{AtomicBool, Ordering};

use space_robot::Scenario;
use space_robot::provenance::{BuildInfo, DependencyVersions, Provenance};

/// What build.rs found: the commit (in a checkout) and the locked engine versions.
pub fn build_info() -> BuildInfo {
    BuildInfo {
        version: env!("CARGO_PKG_VERSION").into(),
        commit: option_env!("XCHECK_GIT_COMMIT").map(Into::into),
        dirty: option_env!("XCHECK_GIT_DIRTY").map(|d| d == "true"),
        dependencies: DependencyVersions {
            rapier2d_f64: option_env!("XCHECK_RAPIER2D_F64_VERSION").map(Into::into),
            parry2d_f64: option_env!("XCHECK_PARRY2D_F64_VERSION").map(Into::into),
            diffsol: option_env!("XCHECK_DIFFSOL_VERSION").map(Into::into),
        },
    }
}

/// The provenance of this invocation on `scenario`.
pub fn provenance(scenario: &Scenario) -> Provenance {
    Provenance::new(&build_info(), scenario, std::env::args().collect())
}

static QUIET: AtomicBool = AtomicBool::new(false);
static STDOUT_TAKEN: AtomicBool = AtomicBool::new(false);

/// `--quiet`: no progress and no human summary (errors still go to stderr).
pub fn set_quiet(q: bool) {
    QUIET.store(q, Ordering::Relaxed);
}

/// Whether progress bars may be drawn.
pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// A machine-readable output goes to standard output: nothing else of ours may.
pub fn take_stdout() {
    STDOUT_TAKEN.store(true, Ordering::Relaxed);
}

/// Whether human-readable text may go to standard output.
pub fn human() -> bool {
    !quiet() && !STDOUT_TAKEN.load(Ordering::Relaxed)
}

/// `println!` for human-readable text: nothing under `--quiet` or when stdout carries JSON.
macro_rules! say {
    ($($arg:tt)*) => {
        if $crate::outputs::human() {
            println!($($arg)*);
        }
    };
}
pub(crate) use say;

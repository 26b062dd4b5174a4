//! What every command runs within, passed down instead of process-wide state: the budgets
//! and the registered models ([`judge::Setup`]), `--quiet`, whether a machine-readable
//! output owns standard output, and the arguments (for the provenance).

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use judge::{Registry, Setup};
use space_robot::provenance::{BuildInfo, DependencyVersions, Provenance};
use space_robot::{Classify, Limits, Scenario};

use crate::exit::{Failure, bad};

/// One invocation's context.
pub struct Ctx {
    /// The budgets and the models.
    pub setup: Setup,
    /// `--quiet`: no progress and no human-readable text on stdout.
    pub quiet: bool,
    stdout_taken: AtomicBool,
    args: Vec<String>,
}

impl Ctx {
    /// The context of `args` (the program's name first).
    pub fn new(setup: Setup, quiet: bool, args: Vec<String>) -> Self {
        Self { setup, quiet, stdout_taken: AtomicBool::new(false), args }
    }

    /// The budgets (`--limit`).
    pub fn limits(&self) -> &Limits {
        &self.setup.limits
    }

    /// The registered models.
    pub fn registry(&self) -> &Registry {
        &self.setup.registry
    }

    /// A machine-readable output goes to standard output: nothing else of ours may.
    pub fn take_stdout(&self) {
        self.stdout_taken.store(true, Ordering::Relaxed);
    }

    /// Whether human-readable text may go to standard output.
    pub fn human(&self) -> bool {
        !self.quiet && !self.stdout_taken.load(Ordering::Relaxed)
    }

    /// The provenance of this invocation on `scenario`.
    pub fn provenance(&self, scenario: &Scenario) -> Provenance {
        Provenance::new(&build_info(), scenario, self.args.clone())
    }

    /// The application's environment of this invocation, telling `observer` of the work.
    pub fn env<'a>(&'a self, observer: &'a dyn crate::app::Observer) -> crate::app::Env<'a> {
        crate::app::Env {
            limits: *self.limits(),
            registry: self.registry(),
            observer,
            names: &crate::app::Names::FLAGS,
            cancel: &crate::app::NEVER,
        }
    }

    /// Loads a scenario file within the budgets.
    pub fn load(&self, path: &Path) -> Result<Scenario, Failure> {
        Scenario::from_file_with(path, self.limits()).map_err(crate::exit::classed)
    }

    /// A built-in scenario, checked against the budgets like a file (a lowered `--limit`
    /// refuses it as it would refuse the same file).
    pub fn builtin(&self, s: Scenario) -> Result<Scenario, Failure> {
        match s.validate_with(self.limits()) {
            Ok(()) => Ok(s),
            Err(e) if e.is_bad_input() => Err(bad(anyhow::Error::new(e).context("the built-in scenario"))),
            Err(e) => Err(Failure::Runtime(e.into())),
        }
    }
}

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

/// A line of human-readable text on standard output ([`out`]): nothing under `--quiet` or
/// when stdout carries JSON. Returns early with the failure when stdout cannot be written.
macro_rules! say {
    ($ctx:expr, $($arg:tt)*) => {
        if $ctx.human() {
            $crate::context::put!($($arg)*);
        }
    };
}
pub(crate) use say;

/// `println!` that returns early with a runtime failure where `println!` would panic
/// (standard output cannot be written): see [`out`].
macro_rules! put {
    ($($arg:tt)*) => {
        $crate::context::out(format_args!("{}\n", format_args!($($arg)*)))?
    };
}
pub(crate) use put;

/// Writes `text` on standard output. A failure to (`> /dev/full`) is a runtime failure that
/// names it, where `print!` would panic; a closed pipe ends the process (SIGPIPE, main.rs).
pub fn out(text: std::fmt::Arguments<'_>) -> Result<(), crate::exit::Failure> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_fmt(text)
        .and_then(|()| stdout.flush())
        .map_err(|e| crate::exit::Failure::Runtime(anyhow::anyhow!("standard output: writing failed: {e}")))
}

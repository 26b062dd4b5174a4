//! Python's observer of an application flow ([`xcheck::app::Observer`]): progress bars on
//! stderr when asked, and Ctrl-C: every report checks the call's cancellation flag and
//! unwinds to [`crate::run_detached`] once it is set.

use std::sync::{Mutex, OnceLock};

use indicatif::{MultiProgress, ProgressBar};
use xcheck::app::{Env, Names, Observer};

use crate::Cancel;

/// The bars of one call (hidden unless `show`) and its cancellation flag.
pub(crate) struct PyObserver<'a> {
    cancel: &'a Cancel,
    show: bool,
    planning: Mutex<Option<ProgressBar>>,
    multi: MultiProgress,
    runs: OnceLock<Vec<(String, ProgressBar)>>,
}

impl<'a> PyObserver<'a> {
    pub(crate) fn new(cancel: &'a Cancel, show: bool) -> Self {
        Self { cancel, show, planning: Mutex::new(None), multi: MultiProgress::new(), runs: OnceLock::new() }
    }

    /// The application's environment of a call within `limits`, with the built-in models.
    pub(crate) fn env(&'a self, limits: space_robot::Limits, registry: &'a judge::Registry) -> Env<'a> {
        Env { limits, registry, observer: self, names: &Names::ARGUMENTS }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl Observer for PyObserver<'_> {
    fn planning_started(&self, duration: f64) {
        *lock(&self.planning) = Some(crate::bar(self.show, (duration * 100.0).round() as u64, "planning"));
    }
    fn planning(&self, stage: &str, t: f64) {
        self.cancel.check();
        if let Some(pb) = lock(&self.planning).as_ref() {
            pb.set_prefix(format!("planning {stage}"));
            pb.set_position((t * 100.0).round() as u64);
        }
    }
    fn planning_finished(&self) {
        if let Some(pb) = lock(&self.planning).take() {
            pb.finish_and_clear();
        }
    }
    fn runs_started(&self, models: &[String], first: &str, duration: f64) {
        let len = (duration * 100.0).round() as u64;
        let bar = |m: &String| {
            let pb = crate::bar(self.show, len, &format!("stage {first}, {m}"));
            (m.clone(), if self.show && models.len() > 1 { self.multi.add(pb) } else { pb })
        };
        let _ = self.runs.set(models.iter().map(bar).collect());
    }
    fn running(&self, stage: &str, model: &str, t: f64) {
        self.cancel.check();
        if let Some((_, pb)) = self.runs.get().and_then(|r| r.iter().find(|(m, _)| m == model)) {
            pb.set_prefix(format!("stage {stage}, {model}"));
            xcheck::advance(pb, t);
        }
    }
    fn runs_finished(&self) {
        self.runs.get().into_iter().flatten().for_each(|(_, pb)| pb.finish_and_clear());
    }
}

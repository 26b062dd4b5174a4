//! Python's observer of an application flow ([`xcheck::app::Observer`]): progress bars on
//! stderr when asked, and Ctrl-C: every report checks the call's cancellation flag and
//! unwinds to [`crate::run_detached`] once it is set.

use xcheck::FlowBars;
use xcheck::app::{Env, Names, Observer};

use crate::Cancel;

/// The bars of one call (hidden unless `show`) and its cancellation flag.
pub(crate) struct PyObserver<'a> {
    cancel: &'a Cancel,
    show: bool,
    bars: FlowBars,
}

impl<'a> PyObserver<'a> {
    pub(crate) fn new(cancel: &'a Cancel, show: bool) -> Self {
        Self { cancel, show, bars: FlowBars::default() }
    }

    /// The application's environment of a call within `limits`, with the built-in models.
    pub(crate) fn env(&'a self, limits: space_robot::Limits, registry: &'a judge::Registry) -> Env<'a> {
        Env { limits, registry, observer: self, names: &Names::ARGUMENTS, cancel: self.cancel.flag() }
    }
}

impl Observer for PyObserver<'_> {
    fn planning_started(&self, duration: f64) {
        self.bars.planning_started(crate::bar(self.show, (duration * 100.0).round() as u64, "planning"));
    }
    fn planning(&self, stage: &str, t: f64) {
        self.cancel.check();
        self.bars.planning(stage, t);
    }
    fn planning_finished(&self) {
        self.bars.planning_finished();
    }
    fn runs_started(&self, models: &[String], first: &str, duration: f64) {
        let len = (duration * 100.0).round() as u64;
        let bar = |m: &String| {
            let pb = crate::bar(self.show, len, &format!("stage {first}, {m}"));
            (m.clone(), if self.show && models.len() > 1 { self.bars.multi.add(pb) } else { pb })
        };
        self.bars.runs_started(models.iter().map(bar).collect());
    }
    fn running(&self, stage: &str, model: &str, t: f64) {
        self.cancel.check();
        self.bars.running(stage, model, t, false);
    }
    fn runs_finished(&self) {
        self.bars.runs_finished();
    }
}

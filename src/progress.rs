//! Progress on a terminal: bars over simulated time and over a study's runs, drawn on
//! stderr, hidden under `--quiet`; [`Bars`], the command line's observer of a flow.

use std::io::IsTerminal as _;
use std::sync::{Mutex, OnceLock};

use engine::planner::Plan;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::app::Observer;
use crate::context::Ctx;
use crate::exit::{Failure, classed};

/// A bar over simulated time (`duration` s, in 0.01 s), in `multi` if given.
pub fn time_bar(ctx: &Ctx, multi: Option<&MultiProgress>, duration: f64, label: &str) -> ProgressBar {
    let len = (duration * 100.0).round() as u64;
    // Styled while hidden, so nothing is drawn before it has its place.
    let pb = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    if ctx.quiet {
        return pb;
    }
    pb.set_style(time_style());
    pb.set_prefix(label.to_string());
    match multi {
        Some(m) => m.add(pb),
        None => {
            pb.set_draw_target(ProgressDrawTarget::stderr());
            pb
        }
    }
}

/// The style of every bar over simulated time, the command line's and Python's.
pub fn time_style() -> ProgressStyle {
    ProgressStyle::with_template("{prefix:>22} [{bar:40}] {msg} ({elapsed})").expect("valid template").progress_chars("=> ")
}

/// Moves `pb` to time `t`, its message each 0.1 s of simulated time (called at every sample).
pub fn advance(pb: &ProgressBar, t: f64) {
    if pb.is_hidden() {
        return;
    }
    let pos = (t * 100.0).round() as u64;
    if pos / 10 != pb.position() / 10 {
        pb.set_message(format!("t = {t:5.2} s"));
    }
    pb.set_position(pos);
}

/// A bar over `len` runs of a study; its message names the current run.
pub fn count_bar(ctx: &Ctx, len: usize, prefix: &str) -> ProgressBar {
    if ctx.quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len as u64);
    pb.set_style(
        ProgressStyle::with_template("{prefix:>12} [{bar:40}] {pos}/{len} {msg} ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    pb.set_prefix(prefix.to_string());
    // A run can take minutes (Rapier at 48 links): the elapsed time keeps moving meanwhile.
    pb.enable_steady_tick(std::time::Duration::from_secs(1));
    pb
}

/// Runs a study under a [`count_bar`].
pub fn with_count_bar<S>(
    ctx: &Ctx,
    len: usize,
    prefix: &str,
    run: impl FnOnce(&dyn Fn(usize, &str)) -> Result<S, judge::CompareError>,
) -> Result<S, Failure> {
    let pb = count_bar(ctx, len, prefix);
    let study = run(&|i, label| {
        pb.set_position(i as u64);
        pb.set_message(label.to_string());
    });
    pb.finish_and_clear();
    study.map_err(classed)
}

/// A bar of `len` steps on stderr, hidden under `--quiet`.
pub fn plain_bar(ctx: &Ctx, len: u64) -> ProgressBar {
    if ctx.quiet { ProgressBar::hidden() } else { ProgressBar::new(len) }
}

/// The bars of one flow, whoever draws them (the command line's [`Bars`], Python's observer):
/// a bar while planning, then one per model while the runs go.
#[derive(Default)]
pub struct FlowBars {
    planning: Mutex<Option<ProgressBar>>,
    /// Where the runs' bars are drawn together.
    pub multi: MultiProgress,
    runs: OnceLock<Vec<(String, ProgressBar)>>,
}

impl FlowBars {
    /// Planning begins under `pb`.
    pub fn planning_started(&self, pb: ProgressBar) {
        *lock(&self.planning) = Some(pb);
    }
    /// Planning `stage` has reached `t` s.
    pub fn planning(&self, stage: &str, t: f64) {
        if let Some(pb) = lock(&self.planning).as_ref() {
            pb.set_prefix(format!("planning {stage}"));
            pb.set_position((t * 100.0).round() as u64);
        }
    }
    /// Planning is over.
    pub fn planning_finished(&self) {
        if let Some(pb) = lock(&self.planning).take() {
            pb.finish_and_clear();
        }
    }
    /// The runs begin, one bar per model.
    pub fn runs_started(&self, bars: Vec<(String, ProgressBar)>) {
        let _ = self.runs.set(bars);
    }
    /// `model`'s run of `stage` has reached `t` s: its bar named `stage S, model` unless
    /// `single` (one bar, its name kept), with the time as its message.
    pub fn running(&self, stage: &str, model: &str, t: f64, single: bool) {
        let Some((_, pb)) = self.runs.get().and_then(|r| r.iter().find(|(m, _)| m == model)) else { return };
        if !single {
            pb.set_prefix(format!("stage {stage}, {model}"));
        }
        advance(pb, t);
    }
    /// The runs are over.
    pub fn runs_finished(&self) {
        self.runs.get().into_iter().flatten().for_each(|(_, pb)| pb.finish_and_clear());
    }
}

/// The command line's [`Observer`] of a flow: a bar while planning, then one bar per model
/// while the runs go (`simulate`'s one labelled `model stage`, with the time as its
/// message), each plan printed as it is made, notes on stderr; nothing drawn under
/// `--quiet` or off a terminal.
pub struct Bars<'a> {
    ctx: &'a Ctx,
    single: bool,
    bars: FlowBars,
    /// The first failure to print a plan (standard output unwritable).
    failed: Mutex<Option<Failure>>,
}

impl<'a> Bars<'a> {
    /// The bars of `simulate` (`single`) or of `plan` and `compare`.
    pub fn new(ctx: &'a Ctx, single: bool) -> Self {
        Self { ctx, single, bars: FlowBars::default(), failed: Mutex::new(None) }
    }

    /// Clears every bar; the first failure to print a plan, if any.
    pub fn finish(self) -> Result<(), Failure> {
        self.bars.runs_finished();
        self.failed.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner).map_or(Ok(()), Err)
    }
}

impl Observer for Bars<'_> {
    fn shows_progress(&self) -> bool {
        !self.ctx.quiet && std::io::stderr().is_terminal()
    }
    fn note(&self, line: &str) {
        eprintln!("{line}");
    }
    fn planning_started(&self, duration: f64) {
        self.bars.planning_started(time_bar(self.ctx, None, duration, "planning"));
    }
    fn planning(&self, stage: &str, t: f64) {
        self.bars.planning(stage, t);
    }
    fn planning_finished(&self) {
        self.bars.planning_finished();
    }
    fn planned(&self, plan: &Plan, clear: bool) {
        if let Err(e) = crate::commands::plan::print_plan(self.ctx, plan, clear) {
            lock(&self.failed).get_or_insert(e);
        }
    }
    fn runs_started(&self, models: &[String], first: &str, duration: f64) {
        let bar = |m: &String| match self.single {
            true => (m.clone(), time_bar(self.ctx, None, duration, &format!("{m} {first}"))),
            false => (m.clone(), time_bar(self.ctx, Some(&self.bars.multi), duration, &format!("stage {first}, {m}"))),
        };
        self.bars.runs_started(models.iter().map(bar).collect());
    }
    fn running(&self, stage: &str, model: &str, t: f64) {
        self.bars.running(stage, model, t, self.single);
    }
    fn runs_finished(&self) {
        self.bars.runs_finished();
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

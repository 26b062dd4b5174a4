//! Progress on a terminal: bars over simulated time and over a study's runs, drawn on
//! stderr, hidden under `--quiet`.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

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
    pb.set_style(ProgressStyle::with_template("{prefix:>22} [{bar:40}] {msg} ({elapsed})").expect("valid template").progress_chars("=> "));
    pb.set_prefix(label.to_string());
    match multi {
        Some(m) => m.add(pb),
        None => {
            pb.set_draw_target(ProgressDrawTarget::stderr());
            pb
        }
    }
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

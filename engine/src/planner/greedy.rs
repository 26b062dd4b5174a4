//! The greedy look-ahead: at every check keep the pair while its look-ahead is clear,
//! tracking and not nearing an obstacle; otherwise switch to the best admissible pair.

use super::lookahead::{Lookahead, Window, rank};
use super::outcome::{Candidate, Decision};
use crate::integrate::{InitialCondition, OdeModel};
use crate::math::Real;
use crate::run::{Progress, SimulationError};

/// The planner's state at a check: the run so far and the schedule that made it.
#[derive(Debug, Clone)]
pub(super) struct Node {
    /// Index of the check about to be made.
    pub k: usize,
    /// The state at check k.
    pub ic: InitialCondition,
    /// The schedule up to check k.
    pub schedule: Vec<(Real, [usize; 2])>,
    /// The decisions up to check k.
    pub decisions: Vec<Decision>,
    /// The kept pair's look-ahead, slid from check to check.
    pub window: Option<Window>,
}

/// How a greedy run ended.
#[derive(Debug, Clone)]
pub(super) enum Outcome {
    /// At the end of the stage.
    Done,
    /// At check `node.k` no pair is admissible; the best of them.
    Failed(Candidate),
}

/// Check times are whole numbers of samples, so that they print and compare exactly.
pub(super) struct Checks {
    per_check: usize,
    dt: Real,
    /// Number of checks in the stage.
    pub steps: usize,
}

impl Checks {
    pub fn new(sample_interval: Real, check_interval: Real, duration: Real) -> Self {
        Self {
            per_check: (check_interval / sample_interval).round() as usize,
            dt: sample_interval,
            steps: (duration / check_interval).round() as usize,
        }
    }

    /// Time of check k, s.
    pub fn time(&self, k: usize) -> Real {
        (k * self.per_check) as Real * self.dt
    }
}

impl Node {
    /// Switches to `pair` at the node's check; a switch at the time of the previous entry
    /// (t = 0) replaces it.
    pub fn switch<M: OdeModel + Sync + ?Sized>(&mut self, la: &Lookahead<M>, t: Real, decision: Decision, window: Option<Window>) {
        let q = la.m.joint_angles(&self.ic.x);
        self.ic.modes.switch_to(decision.to, &q);
        match self.schedule.last_mut() {
            Some(last) if last.0 == t => last.1 = decision.to,
            _ => self.schedule.push((t, decision.to)),
        }
        self.decisions.push(decision);
        self.window = window;
    }
}

/// What the greedy run does at a check where no pair is admissible.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum AtDeadEnd {
    /// Stop there and report the failure (the plan, and every branch of the search).
    Stop,
    /// Take the best pair anyway and re-judge at most once per horizon: the least-bad
    /// completion of a stage with no clear schedule.
    TakeTheBest,
}

/// Runs the greedy look-ahead from `node` to the end of the stage or, with
/// [`AtDeadEnd::Stop`], to the first check where no pair is admissible. `snapshots`
/// receives the node at every check (for the search to go back to).
pub(super) fn run<M: OdeModel + Sync + ?Sized>(
    la: &Lookahead<M>,
    checks: &Checks,
    mut node: Node,
    at_dead_end: AtDeadEnd,
    mut snapshots: Option<&mut Vec<Node>>,
    progress: &dyn Progress,
) -> Result<(Node, Outcome), SimulationError> {
    let s = la.s;
    let lenient = at_dead_end == AtDeadEnd::TakeTheBest;
    while node.k < checks.steps {
        let t = checks.time(node.k);
        if let Some(snaps) = snapshots.as_deref_mut() {
            snaps.push(Node { window: None, ..node.clone() });
        }
        let current = node.ic.modes.active;
        let keep = la.keep(&node.ic, &mut node.window)?;
        let last_switch = node.schedule.last().map_or(0.0, |e| e.0);
        let dwelling = node.schedule.len() > 1 && t < last_switch + s.min_dwell;
        // The least-bad completion re-judges at most once per horizon: it only has to end
        // the stage, not to be clear.
        let resting = lenient && node.schedule.len() > 1 && t < last_switch + s.min_dwell.max(s.horizon);
        let near = if dwelling { None } else { la.nearing(&node.ic) };
        let settled = keep.admissible && near.is_none();
        if !(settled || resting) {
            let mut all = la.evaluate_all(&node.ic, Some(&keep))?;
            let best = all[0].0.clone();
            if !best.admissible && !lenient {
                return Ok((node, Outcome::Failed(best)));
            }
            // Switch only to a pair that beats keeping the current one.
            let switch = best.pair != current && (!keep.admissible || rank(&best, &keep, s.criterion).is_lt());
            if switch {
                let reason = match (&near, keep.admissible) {
                    (_, false) => format!(
                        "pair {}-{} ahead: least clearance {:.4} m, tracking error {:.2e} m",
                        current[0], current[1], keep.least_clearance, keep.max_tracking_error
                    ),
                    (Some((what, o, d)), true) => format!(
                        "{what} moved by {}-{} is at pseudo-distance {d:.4} m² < δ of '{}'",
                        current[0],
                        current[1],
                        la.m.model().obstacles[*o].name
                    ),
                    (None, true) => unreachable!("a switch needs a reason"),
                };
                let window = all[0].1.take();
                let candidates = all.into_iter().map(|(c, _)| c).collect();
                node.switch(la, t, Decision { t, reason, from: current, to: best.pair, candidates }, window);
            }
        }
        node.ic = la.advance(&node.ic, checks.time(node.k + 1))?;
        node.k += 1;
        progress.advance(node.ic.t);
    }
    Ok((node, Outcome::Done))
}

//! The bounded search that runs when the greedy look-ahead finds no admissible pair:
//! backtracking over earlier switch times and pairs, each branch completed greedily.

use super::greedy::{self, AtDeadEnd, Checks, Node, Outcome};
use super::lookahead::Lookahead;
use super::outcome::{Candidate, Decision};
use crate::integrate::OdeModel;
use crate::math::Real;
use crate::run::{NoProgress, SimulationError};

/// The search's budget and reach. [`Default`] gives the documented defaults.
///
/// ```
/// let p = engine::planner::SearchParams { max_lookaheads: 0, ..Default::default() };
/// assert_eq!(p.max_depth, 2); // with no budget the search never starts a branch
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchParams {
    /// No new branch starts once this many look-aheads (greedy ones included) have run; a
    /// branch started runs to its end or first failure (at most one greedy run more);
    /// default 8000 (the greedy plan of the paper's stage takes about 700; a full look-ahead
    /// of the default 3 s horizon costs about 1.5 ms of CPU on the rigid model).
    pub max_lookaheads: usize,
    /// How far before a failure a different switch is tried, s; default 6 (twice the
    /// strategy's default horizon: the arm moves a few centimetres in one horizon, and
    /// pulling an elbow out of the way can take longer).
    pub backtrack_window: Real,
    /// Spacing of the switch times tried, s (rounded to whole check intervals); default 1.
    pub backtrack_step: Real,
    /// Admissible pairs tried at each switch time, best first; default 5.
    pub pairs_per_time: usize,
    /// Backtracks nested inside a branch that fails again; default 2.
    pub max_depth: usize,
}

impl Default for SearchParams {
    fn default() -> Self {
        Self { max_lookaheads: 8000, backtrack_window: 6.0, backtrack_step: 1.0, pairs_per_time: 5, max_depth: 2 }
    }
}

/// The failed run that got farthest: its node at the failure and the best candidate there.
pub(super) struct LeastBad {
    pub node: Node,
    pub best: Candidate,
}

impl LeastBad {
    /// Keeps `node` if it failed later than the one held, or at the same check with a
    /// larger least clearance.
    pub fn offer(slot: &mut Option<Self>, node: &Node, best: &Candidate) {
        let better =
            slot.as_ref().is_none_or(|lb| node.k > lb.node.k || node.k == lb.node.k && best.least_clearance > lb.best.least_clearance);
        if better {
            *slot = Some(Self { node: node.clone(), best: best.clone() });
        }
    }
}

/// Where a branch of the search starts: it may switch only after check `floor` (exclusive;
/// `None` from the start), at recursion `depth`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Branch {
    /// The last check it may not switch at.
    pub floor: Option<usize>,
    /// How many branches lie above it.
    pub depth: usize,
}

impl Branch {
    /// The search's first branch: anywhere, at depth 0.
    pub const ROOT: Self = Self { floor: None, depth: 0 };
}

/// Searches for a clear, tracking completion of a run that failed at check `failed_k`,
/// trying switches within `branch`, going back from the failure. `snapshots` holds the
/// failed run's node at every check it made.
pub(super) fn backtrack<M: OdeModel + Sync + ?Sized>(
    la: &Lookahead<M>,
    checks: &Checks,
    params: &SearchParams,
    snapshots: &[Node],
    failed_k: usize,
    branch: Branch,
    least_bad: &mut Option<LeastBad>,
) -> Result<Option<Node>, SimulationError> {
    let Branch { floor, depth } = branch;
    let check_interval = la.s.check_interval;
    let step = ((params.backtrack_step / check_interval).round() as usize).max(1);
    let reach = (params.backtrack_window / check_interval).round() as usize;
    let t_fail = checks.time(failed_k);
    let mut back = step;
    while back <= reach && back <= failed_k {
        let kb = failed_k - back;
        back += step;
        if floor.is_some_and(|f| kb <= f) {
            break;
        }
        let Some(snap) = snapshots.iter().find(|n| n.k == kb) else { continue };
        if la.count() >= params.max_lookaheads {
            return Ok(None);
        }
        let current = snap.ic.modes.active;
        let t = checks.time(kb);
        let all = la.evaluate_all(&snap.ic, None)?;
        let candidates: Vec<Candidate> = all.iter().map(|(c, _)| c.clone()).collect();
        let alternatives = all.into_iter().filter(|(c, _)| c.admissible && c.pair != current).take(params.pairs_per_time);
        for (alt, window) in alternatives {
            if la.count() >= params.max_lookaheads {
                return Ok(None);
            }
            let mut node = snap.clone();
            let reason = format!(
                "search: switching here from {}-{} to {}-{} avoids the greedy plan's dead end at t = {t_fail:.2} s",
                current[0], current[1], alt.pair[0], alt.pair[1]
            );
            node.switch(la, t, Decision { t, reason, from: current, to: alt.pair, candidates: candidates.clone() }, window);
            node.ic = la.advance(&node.ic, checks.time(kb + 1))?;
            node.k = kb + 1;
            let mut snaps = Vec::new();
            let (end, outcome) = greedy::run(la, checks, node, AtDeadEnd::Stop, Some(&mut snaps), &NoProgress)?;
            match outcome {
                Outcome::Done => return Ok(Some(end)),
                Outcome::Failed(best) => {
                    LeastBad::offer(least_bad, &end, &best);
                    if depth + 1 < params.max_depth {
                        let found = backtrack(la, checks, params, &snaps, end.k, Branch { floor: Some(kb), depth: depth + 1 }, least_bad)?;
                        if found.is_some() {
                            return Ok(found);
                        }
                    }
                }
            }
        }
    }
    Ok(None)
}

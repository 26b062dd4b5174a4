//! Automatic reconfiguration: the paper's strategy without hand-made schedules.
//!
//! **Greedy first** ([`greedy`]). Every `check_interval` the planner looks `horizon` seconds
//! ahead with any ODE model of the shared driver ([`OdeModel`]: the rigid model or the bond
//! graph). It keeps the active pair while that look-ahead stays clear of every obstacle
//! (exact clearance > 0 at every sample, moving obstacles at their pose at each sample),
//! tracks within `max_tracking_error`, and no monitored point moved by the pair comes within
//! the pseudo-distance threshold δ of an obstacle. Otherwise it simulates every pair ahead
//! from the current state, in parallel (joints that leave the active pair lock where they
//! are, as docs/model.md says) and switches to the best admissible one by the strategy's
//! criterion; a switch must beat keeping the current pair, and for `min_dwell` after a
//! switch only a colliding or losing look-ahead forces another. The kept pair's look-ahead
//! is slid forward by one check interval instead of re-run ([`lookahead`]).
//!
//! **Then a bounded search** ([`search`]), when at some check no pair is admissible: go
//! back up to [`SearchParams::backtrack_window`] before the dead end, try a switch to each
//! of the best admissible pairs there, complete each branch greedily, and backtrack again
//! inside a branch that fails (up to [`SearchParams::max_depth`]), within
//! [`SearchParams::max_lookaheads`]. The first clear, tracking branch is the plan.
//!
//! **Else the least-bad schedule**: the branch that got farthest, completed by taking the
//! best pair even where none is admissible, run over the whole stage; its contacts are
//! reported with [`PlanError::NoAdmissiblePair`].
//!
//! The result is an ordinary schedule, the same whatever the number of threads.
//! Candidates are judged by simulation and exact clearance at the samples. A plan is not
//! yet certified: between samples, and against fast motion that the samples alias, only the
//! exact audit can tell; the judge (`judge::plan`) runs every plan through it and calls it
//! clear only when the audit certifies it ([`PlanError::NotCertified`] otherwise).

mod greedy;
mod lookahead;
mod outcome;
mod planner;
mod search;

use std::time::Instant;

pub use outcome::{Candidate, Decision, FoundBy, Plan, PlanContact, PlanError};
pub use planner::{OdePlanner, Planner};
pub use search::SearchParams;

use crate::control::{JointModes, Schedule, sorted};
use crate::integrate::{InitialCondition, Method, OdeModel, simulate_span};
use crate::intervals::{MERGE_GAP, negative_intervals};
use crate::math::Real;
use crate::run::{NoProgress, Progress, SimulationError};
use crate::scenario::StrategyParams;
use greedy::{AtDeadEnd, Checks, Node, Outcome};
use lookahead::Lookahead;
use search::{Branch, LeastBad};

/// Plans the stage `name` with `strategy` and the default [`SearchParams`], looking ahead
/// with model `m` integrated by `method`.
///
/// ```no_run
/// # fn demo<M: engine::integrate::OdeModel + Sync>(m: &M) {
/// let s = space_robot::Scenario::paper_auto();
/// let strategy = s.stage("auto").unwrap().strategy().unwrap().clone();
/// let p = engine::planner::plan(m, "auto", &strategy, Default::default(), &space_robot::run::NoProgress).unwrap();
/// println!("{} (found by {:?})", p.toml_line(), p.found_by);
/// # }
/// ```
pub fn plan<M: OdeModel + Sync + ?Sized>(
    m: &M,
    name: &str,
    strategy: &StrategyParams,
    method: Method,
    progress: &dyn Progress,
) -> Result<Plan, PlanError> {
    plan_with(m, name, strategy, &SearchParams::default(), method, progress)
}

/// [`plan`] with a given search budget.
pub fn plan_with<M: OdeModel + Sync + ?Sized>(
    m: &M,
    name: &str,
    strategy: &StrategyParams,
    search: &SearchParams,
    method: Method,
    progress: &dyn Progress,
) -> Result<Plan, PlanError> {
    let start = Instant::now();
    let model = m.model();
    let la = Lookahead::new(m, strategy, method);
    let checks = Checks::new(model.scenario.sample_interval, strategy.check_interval, model.scenario.duration);
    let initial = sorted(strategy.initial);
    let root = Node {
        k: 0,
        ic: InitialCondition { t: 0.0, x: m.initial_state(), modes: JointModes::initial(initial, &model.robot.initial_q) },
        schedule: vec![(0.0, initial)],
        decisions: Vec::new(),
        window: None,
    };
    let finish = |node: Node, found_by: FoundBy| Plan {
        stage: name.into(),
        schedule: node.schedule,
        decisions: node.decisions,
        simulations: la.count(),
        wall_time: start.elapsed().as_secs_f64(),
        found_by,
        contacts: Vec::new(),
    };
    let mut snapshots = Vec::new();
    let (end, outcome) = greedy::run(&la, &checks, root, AtDeadEnd::Stop, Some(&mut snapshots), progress)?;
    let first = match outcome {
        Outcome::Done => return Ok(finish(end, FoundBy::Greedy)),
        Outcome::Failed(best) => best,
    };
    let t_fail = checks.time(end.k);
    let mut least_bad = None;
    LeastBad::offer(&mut least_bad, &end, &first);
    if let Some(node) = search::backtrack(&la, &checks, search, &snapshots, end.k, Branch::ROOT, &mut least_bad)? {
        progress.advance(model.scenario.duration);
        return Ok(finish(node, FoundBy::Search));
    }
    let lb = least_bad.expect("the greedy failure is offered");
    let (node, _) = greedy::run(&la, &checks, lb.node, AtDeadEnd::TakeTheBest, None, &NoProgress)?;
    let mut plan = finish(node, FoundBy::LeastBad);
    plan.contacts = contacts_of(m, &plan, method)?;
    Err(PlanError::NoAdmissiblePair {
        t: t_fail,
        obstacle: model.obstacles.get(first.obstacle).map_or(String::new(), |o| o.name.clone()),
        best_pair: first.pair,
        best_clearance: first.least_clearance,
        best_tracking: first.max_tracking_error,
        least_bad: Box::new(plan),
    })
}

/// One look-ahead: `pair` switched to at `ic` and simulated over the strategy's horizon,
/// judged as the planner judges it.
///
/// ```no_run
/// # fn demo<M: engine::integrate::OdeModel + Sync>(m: &M) {
/// use engine::integrate::InitialCondition;
/// use space_robot::control::JointModes;
/// let s = space_robot::Scenario::paper_auto();
/// let strategy = s.stage("auto").unwrap().strategy().unwrap().clone();
/// let ic = InitialCondition { t: 0.0, x: m.initial_state(), modes: JointModes::initial([1, 4], &m.model().robot.initial_q) };
/// let c = engine::planner::look_ahead(m, &strategy, Default::default(), &ic, [4, 5]).unwrap();
/// println!("least clearance {} m", c.least_clearance);
/// # }
/// ```
pub fn look_ahead<M: OdeModel + Sync + ?Sized>(
    m: &M,
    strategy: &StrategyParams,
    method: Method,
    ic: &InitialCondition,
    pair: [usize; 2],
) -> Result<Candidate, SimulationError> {
    Ok(Lookahead::new(m, strategy, method).evaluate(ic, sorted(pair))?.0)
}

/// `plan`'s schedule run over the whole stage by `m`, from the stage's start.
pub fn run_plan<M: OdeModel + ?Sized>(m: &M, plan: &Plan, method: Method) -> Result<crate::trajectory::Trajectory, SimulationError> {
    let schedule = Schedule { switches: plan.schedule.clone() };
    let ic = InitialCondition::start(m, &schedule);
    Ok(simulate_span(m, &ic, &schedule, m.model().scenario.duration, method, &NoProgress)?.0.trajectory)
}

/// The intervals of negative exact clearance at the samples of `plan`'s schedule run over
/// the whole stage.
fn contacts_of<M: OdeModel + ?Sized>(m: &M, plan: &Plan, method: Method) -> Result<Vec<PlanContact>, SimulationError> {
    let rows = run_plan(m, plan, method)?.rows;
    let times: Vec<Real> = rows.iter().map(|r| r.t).collect();
    let mut contacts = Vec::new();
    for (i, o) in m.model().obstacles.iter().enumerate() {
        let c: Vec<Real> = rows.iter().map(|r| r.obstacles[i].clearance).collect();
        for iv in negative_intervals(&times, &c, MERGE_GAP) {
            let least = rows
                .iter()
                .zip(&c)
                .filter(|(r, _)| r.t >= iv.start - 1e-9 && r.t <= iv.end + 1e-9)
                .map(|(_, &v)| v)
                .fold(Real::INFINITY, Real::min);
            contacts.push(PlanContact { obstacle: o.name.clone(), start: iv.start, end: iv.end, least_clearance: least });
        }
    }
    contacts.sort_by(|a, b| a.start.total_cmp(&b.start));
    Ok(contacts)
}

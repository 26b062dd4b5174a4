//! Automatic reconfiguration: the paper's strategy without hand-made schedules.
//!
//! Every `check_interval` the planner looks `horizon` seconds ahead with any ODE model of
//! the shared driver ([`OdeModel`]: the rigid model or the bond graph). It keeps the active pair while that look-ahead stays clear of every obstacle (exact
//! clearance > 0 at every sample), tracks within `max_tracking_error`, and no monitored
//! point moved by the pair comes within the pseudo-distance threshold δ of an obstacle.
//! Otherwise it simulates every pair ahead from the current state (joints that leave the
//! active pair lock where they are, as docs/model.md says) and switches to the best admissible
//! one by the strategy's criterion; a switch must beat keeping the current pair, and for
//! `min_dwell` after a switch only a colliding or losing look-ahead forces another. The
//! result is an ordinary schedule.
//!
//! Candidates are judged by simulation and exact clearance at the samples, never by guessing;
//! between-sample contacts are the audit's job (the compare crate), which the tests run on
//! every plan.

use std::time::Instant;

use serde::Serialize;

use crate::integrate::{InitialCondition, Method, OdeModel, simulate_span};
use crate::kinematics::Kinematics;
use crate::math::Real;
use crate::pseudo_distance::{at_point, closest_on_segment};
use crate::run::{NoProgress, Progress, SimulationError};
use crate::scenario::{Criterion, Monitor, StageParams, StageSchedule, StrategyParams, SwitchParams};
use crate::schedule::{JointModes, Schedule, sorted};

/// A pair judged over the look-ahead horizon.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Candidate {
    /// The pair (a < b).
    pub pair: [usize; 2],
    /// Least exact clearance over every body and obstacle over the horizon, m.
    pub least_clearance: Real,
    /// Index of the obstacle of that least clearance.
    pub obstacle: usize,
    /// Largest tracking error over the horizon, m.
    pub max_tracking_error: Real,
    /// |det J_ab| at the start, m².
    pub manipulability: Real,
    /// Clear (> 0) and tracking within the strategy's limit.
    pub admissible: bool,
}

/// One reconfiguration the planner made.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Decision {
    /// s.
    pub t: Real,
    /// Why the current pair was reconsidered.
    pub reason: String,
    /// The pair before.
    pub from: [usize; 2],
    /// The pair chosen.
    pub to: [usize; 2],
    /// Every candidate, best first.
    pub candidates: Vec<Candidate>,
}

/// A planned schedule and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Plan {
    /// The stage's name.
    pub stage: String,
    /// The schedule, as a scenario file would give it.
    pub schedule: Vec<(Real, [usize; 2])>,
    /// The switches and their reasons.
    pub decisions: Vec<Decision>,
    /// Look-ahead simulations run.
    pub simulations: usize,
    /// Wall time of the planning, s.
    pub wall_time: f64,
}

impl Plan {
    /// The planned stage as ordinary scenario data.
    pub fn stage(&self) -> StageParams {
        StageParams {
            name: self.stage.clone(),
            schedule: StageSchedule::Given(self.schedule.iter().map(|&(time, active)| SwitchParams { time, active }).collect()),
        }
    }

    /// The schedule as a line to paste into a scenario file.
    pub fn toml_line(&self) -> String {
        let entries: Vec<String> =
            self.schedule.iter().map(|(t, p)| format!("{{ time = {t:?}, active = [{}, {}] }}", p[0], p[1])).collect();
        format!("schedule = [{}]", entries.join(", "))
    }
}

/// Why planning stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Every pair collides or loses tracking within the horizon.
    #[error(
        "at t = {t:.2} s no pair keeps the arm clear and tracking: best is {best_pair:?} with least clearance {best_clearance:.4} m to obstacle '{obstacle}' and tracking error {best_tracking:.2e} m"
    )]
    NoAdmissiblePair {
        /// s.
        t: Real,
        /// The obstacle nearest under the best candidate.
        obstacle: String,
        /// The best candidate.
        best_pair: [usize; 2],
        /// Its least clearance, m.
        best_clearance: Real,
        /// Its largest tracking error, m.
        best_tracking: Real,
    },
    /// A look-ahead simulation failed.
    #[error("look-ahead simulation: {0}")]
    Simulation(#[from] SimulationError),
}

/// Plans the stage `name` with `strategy`, looking ahead with model `m` integrated by `method`.
///
/// ```no_run
/// # fn demo<M: space_robot::integrate::OdeModel>(m: &M) {
/// let s = space_robot::Scenario::paper_auto();
/// let strategy = s.stage("auto").unwrap().strategy().unwrap().clone();
/// let p = space_robot::planner::plan(m, "auto", &strategy, Default::default(), &space_robot::run::NoProgress).unwrap();
/// println!("{}", p.toml_line());
/// # }
/// ```
pub fn plan<M: OdeModel + ?Sized>(
    m: &M,
    name: &str,
    strategy: &StrategyParams,
    method: Method,
    progress: &dyn Progress,
) -> Result<Plan, PlanError> {
    let start = Instant::now();
    let model = m.model();
    let n = model.robot.n;
    let duration = model.scenario.duration;
    let initial = sorted(strategy.initial);
    let mut ic = InitialCondition { t: 0.0, x: m.initial_state(), modes: JointModes::initial(initial, &model.robot.initial_q) };
    let mut plan = Plan { stage: name.into(), schedule: vec![(0.0, initial)], decisions: Vec::new(), simulations: 0, wall_time: 0.0 };
    let pairs: Vec<[usize; 2]> = (1..=n).flat_map(|a| (a + 1..=n).map(move |b| [a, b])).collect();
    let mut kin = Kinematics::new(n);
    // Check times are whole numbers of samples, so they print and compare exactly.
    let dt = model.scenario.sample_interval;
    let per_check = (strategy.check_interval / dt).round() as usize;
    let steps = (duration / strategy.check_interval).round() as usize;
    let check_time = |k: usize| (k * per_check) as Real * dt;
    for k in 0..steps {
        let t = check_time(k);
        let current = ic.modes.active;
        let keep = evaluate(m, &ic, current, strategy, method, &mut kin)?;
        plan.simulations += 1;
        let last_switch = plan.schedule.last().map_or(0.0, |e| e.0);
        let dwelling = plan.schedule.len() > 1 && t < last_switch + strategy.min_dwell;
        let near = if dwelling { None } else { nearing(m, &ic, strategy, &mut kin) };
        if keep.admissible && near.is_none() {
            ic = advance(m, &ic, check_time(k + 1), method)?;
            progress.advance(ic.t);
            continue;
        }
        let mut candidates = Vec::with_capacity(pairs.len());
        for &p in &pairs {
            candidates.push(if p == current { keep.clone() } else { evaluate(m, &ic, p, strategy, method, &mut kin)? });
        }
        plan.simulations += pairs.len() - 1;
        candidates.sort_by(|a, b| rank(a, b, strategy.criterion));
        let best = candidates[0].clone();
        if !best.admissible {
            return Err(PlanError::NoAdmissiblePair {
                t,
                obstacle: model.obstacles.get(best.obstacle).map_or(String::new(), |o| o.name.clone()),
                best_pair: best.pair,
                best_clearance: best.least_clearance,
                best_tracking: best.max_tracking_error,
            });
        }
        // Switch only to a pair that beats keeping the current one.
        let switch = best.pair != current && (!keep.admissible || rank(&best, &keep, strategy.criterion).is_lt());
        if switch {
            let reason = match (&near, keep.admissible) {
                (_, false) => format!(
                    "pair {}-{} ahead: least clearance {:.4} m, tracking error {:.2e} m",
                    current[0], current[1], keep.least_clearance, keep.max_tracking_error
                ),
                (Some((what, o, d)), true) => format!(
                    "{what} moved by {}-{} is at pseudo-distance {d:.4} m² < δ of '{}'",
                    current[0], current[1], model.obstacles[*o].name
                ),
                (None, true) => unreachable!("a switch needs a reason"),
            };
            let q = m.joint_angles(&ic.x);
            ic.modes.switch_to(best.pair, &q);
            // A switch at the time of the previous entry (t = 0) replaces it.
            match plan.schedule.last_mut() {
                Some(last) if last.0 == t => last.1 = best.pair,
                _ => plan.schedule.push((t, best.pair)),
            }
            plan.decisions.push(Decision { t, reason, from: current, to: best.pair, candidates });
        }
        ic = advance(m, &ic, check_time(k + 1), method)?;
        progress.advance(ic.t);
    }
    plan.wall_time = start.elapsed().as_secs_f64();
    Ok(plan)
}

/// Orders candidates best first: admissible before not, then by the criterion.
fn rank(a: &Candidate, b: &Candidate, c: Criterion) -> std::cmp::Ordering {
    // Clearances within 1 mm, tracking errors within 1e-5 m and manipulabilities within
    // 1e-3 m² count as equal, so the tie-breakers decide.
    let clear = |x: &Candidate| (x.least_clearance * 1e3).floor();
    let track = |x: &Candidate| (x.max_tracking_error * 1e5).floor();
    let manip = |x: &Candidate| (x.manipulability * 1e3).floor();
    let by_clear = clear(b).total_cmp(&clear(a));
    let by_track = track(a).total_cmp(&track(b));
    let by_manip = manip(b).total_cmp(&manip(a));
    b.admissible.cmp(&a.admissible).then(match c {
        Criterion::Clearance => by_clear.then(by_track).then(by_manip),
        Criterion::Tracking => by_track.then(by_clear).then(by_manip),
        Criterion::Manipulability => by_manip.then(by_clear).then(by_track),
    })
}

/// The rigid forward kinematics of a state's base pose and joint angles. Writes `kin`.
fn rigid_kinematics<M: OdeModel + ?Sized>(m: &M, x: &[Real], kin: &mut Kinematics) {
    let (base, phi) = m.base_pose(x);
    kin.update(&m.model().robot, base, phi, &m.joint_angles(x));
}

/// The actual run from `ic` to `t_end` with the pair in force.
fn advance<M: OdeModel + ?Sized>(m: &M, ic: &InitialCondition, t_end: Real, method: Method) -> Result<InitialCondition, SimulationError> {
    let schedule = Schedule { switches: vec![(ic.t, ic.modes.active)] };
    Ok(simulate_span(m, ic, &schedule, t_end, method, &NoProgress)?.1)
}

/// Simulates `pair` ahead of `ic` over the horizon.
fn evaluate<M: OdeModel + ?Sized>(
    m: &M,
    ic: &InitialCondition,
    pair: [usize; 2],
    s: &StrategyParams,
    method: Method,
    kin: &mut Kinematics,
) -> Result<Candidate, SimulationError> {
    let mut start = ic.clone();
    start.modes.switch_to(pair, &m.joint_angles(&ic.x));
    let t_end = (ic.t + s.horizon).min(m.model().scenario.duration);
    let schedule = Schedule { switches: vec![(ic.t, pair)] };
    let (out, _) = simulate_span(m, &start, &schedule, t_end, method, &NoProgress)?;
    let (mut least, mut obstacle, mut err) = (Real::INFINITY, 0, 0.0 as Real);
    for r in &out.trajectory.rows {
        for (i, o) in r.obstacles.iter().enumerate() {
            if o.clearance < least {
                least = o.clearance;
                obstacle = i;
            }
        }
        err = err.max((r.tip - r.reference).norm());
    }
    rigid_kinematics(m, &ic.x, kin);
    let manipulability = kin.two_joint_arm(pair).manipulability();
    Ok(Candidate {
        pair,
        least_clearance: least,
        obstacle,
        max_tracking_error: err,
        manipulability,
        admissible: least > 0.0 && err < s.max_tracking_error,
    })
}

/// A monitored point moved by the active pair within δ of an obstacle: (what, obstacle,
/// pseudo-distance).
fn nearing<M: OdeModel + ?Sized>(m: &M, ic: &InitialCondition, s: &StrategyParams, kin: &mut Kinematics) -> Option<(String, usize, Real)> {
    rigid_kinematics(m, &ic.x, kin);
    let n = m.model().robot.n;
    // Points distal of the proximal active joint a move; links a..n and joints a+1..tip.
    let a = ic.modes.active[0];
    let mut worst: Option<(String, usize, Real)> = None;
    for (i, o) in m.model().obstacles.iter().enumerate() {
        let points: Vec<(String, Real)> = match s.monitor {
            Monitor::Arm => (a..=n)
                .map(|link| {
                    let p = closest_on_segment(kin.points[link - 1], kin.points[link], o.center);
                    (format!("link {link}"), at_point(p, o.center, o.barrier_radius))
                })
                .collect(),
            Monitor::Joints => (a + 1..=n + 1)
                .map(|j| {
                    (
                        if j == n + 1 { "the tip".into() } else { format!("joint {j}") },
                        at_point(kin.points[j - 1], o.center, o.barrier_radius),
                    )
                })
                .collect(),
        };
        for (what, d) in points {
            if d < s.threshold && worst.as_ref().is_none_or(|w| d < w.2) {
                worst = Some((what, i, d));
            }
        }
    }
    worst
}

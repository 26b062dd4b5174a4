//! Look-aheads: one pair simulated `horizon` seconds ahead and judged, the kept pair's
//! look-ahead slid forward instead of re-run, every pair at once in parallel.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use super::outcome::Candidate;
use crate::control::Schedule;
use crate::integrate::{InitialCondition, Method, OdeModel, simulate_span};
use crate::math::Real;
use crate::obstacles::pseudo_distance::{at_point, closest_on_segment};
use crate::robot::Kinematics;
use crate::run::{NoProgress, SimulationError};
use crate::scenario::{Criterion, Monitor, StrategyParams};

/// Times within this of each other are one sample time, s.
const SAME_TIME: Real = 1e-9;

/// One look-ahead sample: (t, least clearance, its obstacle, tracking error).
type Judged = (Real, Real, usize, Real);

/// The samples of the kept pair's look-ahead, from the current check to its horizon, and
/// the state at its end, so that the next check only simulates one check interval more.
///
/// The slid look-ahead continues the integration from the previous check rather than
/// restarting it from the actual state at this check: the two differ by the integrator's
/// tolerance (1e-8 relative by default), far below the 1 mm resolution of [`rank`].
#[derive(Debug, Clone)]
pub(super) struct Window {
    pair: [usize; 2],
    end: InitialCondition,
    samples: VecDeque<Judged>,
}

/// Everything a look-ahead needs, shared by the greedy run and the search.
pub(super) struct Lookahead<'a, M: ?Sized> {
    pub m: &'a M,
    pub s: &'a StrategyParams,
    pub method: Method,
    /// Every pair of joints, (1, 2), (1, 3), …
    pub pairs: Vec<[usize; 2]>,
    /// Look-aheads run so far.
    pub count: AtomicUsize,
}

impl<'a, M: OdeModel + Sync + ?Sized> Lookahead<'a, M> {
    pub fn new(m: &'a M, s: &'a StrategyParams, method: Method) -> Self {
        let n = m.model().robot.n;
        let pairs = (1..=n).flat_map(|a| (a + 1..=n).map(move |b| [a, b])).collect();
        Self { m, s, method, pairs, count: AtomicUsize::new(0) }
    }

    pub fn count(&self) -> usize {
        self.count.load(Ordering::Relaxed)
    }

    fn horizon_end(&self, t: Real) -> Real {
        (t + self.s.horizon).min(self.m.model().scenario.duration)
    }

    /// Simulates `pair` (in force from `ic`) to `t_end`; the samples after `after` judged.
    fn run(
        &self,
        ic: &InitialCondition,
        pair: [usize; 2],
        t_end: Real,
        after: Real,
    ) -> Result<(Vec<Judged>, InitialCondition), SimulationError> {
        let schedule = Schedule { switches: vec![(ic.t, pair)] };
        let (out, end) = simulate_span(self.m, ic, &schedule, t_end, self.method, &NoProgress)?;
        let judged = out
            .trajectory
            .rows
            .iter()
            .filter(|r| r.t > after + SAME_TIME)
            .map(|r| {
                let (mut least, mut obstacle) = (Real::INFINITY, 0);
                for (i, o) in r.obstacles.iter().enumerate() {
                    if o.clearance < least {
                        (least, obstacle) = (o.clearance, i);
                    }
                }
                (r.t, least, obstacle, (r.tip - r.reference).norm())
            })
            .collect();
        Ok((judged, end))
    }

    fn judge(&self, ic: &InitialCondition, pair: [usize; 2], samples: impl Iterator<Item = Judged>) -> Candidate {
        let (mut least, mut obstacle, mut err) = (Real::INFINITY, 0, 0.0 as Real);
        for (_, c, i, e) in samples {
            if c < least {
                (least, obstacle) = (c, i);
            }
            err = err.max(e);
        }
        let mut kin = Kinematics::new(self.m.model().robot.n);
        rigid_kinematics(self.m, &ic.x, &mut kin);
        let manipulability = kin.two_joint_arm(pair).manipulability();
        Candidate {
            pair,
            least_clearance: least,
            obstacle,
            max_tracking_error: err,
            manipulability,
            admissible: least > 0.0 && err < self.s.max_tracking_error,
        }
    }

    /// Switches to `pair` at `ic` (joints leaving the pair lock where they are) and
    /// simulates it over the horizon.
    pub fn evaluate(&self, ic: &InitialCondition, pair: [usize; 2]) -> Result<(Candidate, Window), SimulationError> {
        self.count.fetch_add(1, Ordering::Relaxed);
        let mut start = ic.clone();
        start.modes.switch_to(pair, &self.m.joint_angles(&ic.x));
        let (samples, end) = self.run(&start, pair, self.horizon_end(ic.t), ic.t - 1.0)?;
        let c = self.judge(ic, pair, samples.iter().copied());
        Ok((c, Window { pair, end, samples: samples.into() }))
    }

    /// The current pair's look-ahead from `ic`: `window` slid forward when it holds this
    /// pair's look-ahead from an earlier check, else a fresh one (stored in `window`).
    pub fn keep(&self, ic: &InitialCondition, window: &mut Option<Window>) -> Result<Candidate, SimulationError> {
        let pair = ic.modes.active;
        let usable = window
            .as_ref()
            .is_some_and(|w| w.pair == pair && w.samples.front().is_some_and(|f| f.0 <= ic.t + SAME_TIME) && w.end.t + SAME_TIME >= ic.t);
        if !usable {
            let (c, w) = self.evaluate(ic, pair)?;
            *window = Some(w);
            return Ok(c);
        }
        self.count.fetch_add(1, Ordering::Relaxed);
        let w = window.as_mut().expect("usable");
        while w.samples.front().is_some_and(|f| f.0 < ic.t - SAME_TIME) {
            w.samples.pop_front();
        }
        let t_end = self.horizon_end(ic.t);
        if w.end.t < t_end - SAME_TIME {
            let (more, end) = self.run(&w.end, pair, t_end, w.end.t)?;
            w.samples.extend(more);
            w.end = end;
        }
        Ok(self.judge(ic, pair, w.samples.iter().copied()))
    }

    /// Every pair's look-ahead from `ic`, in parallel, best first by the strategy's
    /// criterion; `known` (the current pair's) is not run again. The order does not depend
    /// on the number of threads: results are collected in pair order, then stably sorted.
    pub fn evaluate_all(
        &self,
        ic: &InitialCondition,
        known: Option<&Candidate>,
    ) -> Result<Vec<(Candidate, Option<Window>)>, SimulationError> {
        let mut all: Vec<(Candidate, Option<Window>)> = self
            .pairs
            .par_iter()
            .map(|&p| match known {
                Some(k) if k.pair == p => Ok((k.clone(), None)),
                _ => self.evaluate(ic, p).map(|(c, w)| (c, Some(w))),
            })
            .collect::<Result<_, _>>()?;
        all.sort_by(|a, b| rank(&a.0, &b.0, self.s.criterion));
        Ok(all)
    }

    /// The actual run from `ic` to `t_end` with the pair in force.
    pub fn advance(&self, ic: &InitialCondition, t_end: Real) -> Result<InitialCondition, SimulationError> {
        let schedule = Schedule { switches: vec![(ic.t, ic.modes.active)] };
        Ok(simulate_span(self.m, ic, &schedule, t_end, self.method, &NoProgress)?.1)
    }

    /// A monitored point moved by the active pair within δ of an obstacle (at its pose
    /// now): (what, obstacle, pseudo-distance).
    pub fn nearing(&self, ic: &InitialCondition) -> Option<(String, usize, Real)> {
        let mut kin = Kinematics::new(self.m.model().robot.n);
        rigid_kinematics(self.m, &ic.x, &mut kin);
        let n = self.m.model().robot.n;
        // Points distal of the proximal active joint a move; links a..n and joints a+1..tip.
        let a = ic.modes.active[0];
        let mut worst: Option<(String, usize, Real)> = None;
        for (i, o) in self.m.model().obstacles.iter().enumerate() {
            let c = o.center_at(ic.t);
            let points: Vec<(String, Real)> = match self.s.monitor {
                Monitor::Arm => (a..=n)
                    .map(|link| {
                        let p = closest_on_segment(kin.points[link - 1], kin.points[link], c);
                        (format!("link {link}"), at_point(p, c, o.barrier_radius))
                    })
                    .collect(),
                Monitor::Joints => (a + 1..=n + 1)
                    .map(|j| {
                        (if j == n + 1 { "the tip".into() } else { format!("joint {j}") }, at_point(kin.points[j - 1], c, o.barrier_radius))
                    })
                    .collect(),
            };
            for (what, d) in points {
                if d < self.s.threshold && worst.as_ref().is_none_or(|w| d < w.2) {
                    worst = Some((what, i, d));
                }
            }
        }
        worst
    }
}

/// Orders candidates best first: admissible before not, then by the criterion.
pub(super) fn rank(a: &Candidate, b: &Candidate, c: Criterion) -> std::cmp::Ordering {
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

//! Integrators behind one interface, and the run driver that lands every schedule switch on
//! a step boundary and writes a row every `sample_interval`.
//!
//! * [`Method::Rk4`]: classical fixed-step Runge–Kutta (ours); steps are shortened to land on
//!   sample and switch times exactly.
//! * [`Method::Tsit45`]: diffsol's adaptive explicit Tsitouras 5(4) pair.
//! * [`Method::Bdf`] (default) and [`Method::Esdirk34`]: diffsol's adaptive stiff methods with
//!   a dense LU; the Jacobian is built by diffsol from our Jacobian–vector products, which
//!   are forward differences of the right-hand side.
//!
//! Samples between steps of the adaptive methods come from each method's own interpolant.
//! At a switch the controller's locks change discontinuously: the solver stops exactly there
//! and restarts from the same state (BDF at order 1).

use std::cell::{Cell, RefCell};
use std::time::Instant;

use diffsol::{
    NalgebraLU, NalgebraMat, NalgebraVec, NonLinearOp, OdeBuilder, OdeEquations, OdeSolverMethod, OdeSolverProblem, OdeSolverStopReason,
    VectorCommon,
};
use space_robot::math::Real;
use space_robot::model::SampleState;
use space_robot::run::{MAX_EXTENT, MAX_RATE, Progress, RunOutput, RunStats, SimulationError, check_value};
use space_robot::scenario::StageParams;
use space_robot::schedule::{JointModes, Schedule};
use space_robot::trajectory::{Row, Trajectory};

use crate::equations::{BondGraphModel, Workspace};

type M = NalgebraMat<f64>;
type V = NalgebraVec<f64>;
type LS = NalgebraLU<f64>;

/// Integration method and its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Fixed-step RK4; `dt` in s. The paper robot's stiffest eigenvalue is about −3.8e5 1/s,
    /// so RK4 is stable only below about 7e-6 s.
    Rk4 {
        /// Step, s.
        dt: Real,
    },
    /// Adaptive explicit Tsit5(4).
    Tsit45(Tolerances),
    /// Adaptive variable-order BDF (stiff).
    Bdf(Tolerances),
    /// Adaptive ESDIRK3(4) (stiff).
    Esdirk34(Tolerances),
}

/// Error tolerances of an adaptive method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance; default 1e-8.
    pub rtol: Real,
    /// Absolute tolerance (state units: m, rad, kg m/s …); default 1e-10.
    pub atol: Real,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self { rtol: 1e-8, atol: 1e-10 }
    }
}

impl Default for Method {
    /// BDF at the default tolerances.
    fn default() -> Self {
        Method::Bdf(Tolerances::default())
    }
}

impl Method {
    /// Short label, e.g. `bdf rtol=1e-8 atol=1e-10`.
    pub fn label(&self) -> String {
        match self {
            Method::Rk4 { dt } => format!("rk4 dt={}", sci(*dt)),
            Method::Tsit45(t) => format!("tsit45 rtol={} atol={}", sci(t.rtol), sci(t.atol)),
            Method::Bdf(t) => format!("bdf rtol={} atol={}", sci(t.rtol), sci(t.atol)),
            Method::Esdirk34(t) => format!("esdirk34 rtol={} atol={}", sci(t.rtol), sci(t.atol)),
        }
    }

    fn check(&self, sample_interval: Real) -> Result<(), SimulationError> {
        let bad =
            |key: &str, v: Real, reason: &str| SimulationError::BadSetting { key: key.into(), value: v.to_string(), reason: reason.into() };
        match *self {
            Method::Rk4 { dt } if !(dt > 0.0 && dt.is_finite()) => Err(bad("--dt", dt, "must be > 0")),
            Method::Rk4 { dt } if dt > sample_interval => Err(bad("--dt", dt, "must not exceed sample_interval")),
            Method::Tsit45(t) | Method::Bdf(t) | Method::Esdirk34(t) => {
                if !(t.rtol > 0.0 && t.rtol < 1.0) {
                    Err(bad("--rtol", t.rtol, "must lie in (0, 1)"))
                } else if !(t.atol > 0.0 && t.atol.is_finite()) {
                    Err(bad("--atol", t.atol, "must be > 0"))
                } else {
                    Ok(())
                }
            }
            Method::Rk4 { .. } => Ok(()),
        }
    }
}

/// Extra CSV column of the bond graph: the largest pad deflection |δ_j| at the sample, m.
pub const PAD_COLUMN: &str = "pad_deflection_max";

/// `v` in scientific notation to 10 significant digits, trailing zeros dropped: 1e-13
/// rather than 9.999999999999999e-14.
pub fn sci(v: Real) -> String {
    let s = format!("{v:.9e}");
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
        None => s,
    }
}

/// Two times this close (s) are the same instant of the schedule or sample grid.
const TIME_EPS: Real = 1e-9;

/// Collects the sampled rows and reports progress.
struct Recorder<'a> {
    m: &'a BondGraphModel,
    ws: Workspace,
    times: Vec<Real>,
    rows: Vec<Row>,
    progress: &'a dyn Progress,
    /// Time spent in [`Recorder::record`], s.
    busy: f64,
}

impl Recorder<'_> {
    /// The next sample time not yet written.
    fn next_time(&self) -> Option<Real> {
        self.times.get(self.rows.len()).copied()
    }

    /// Whether the next sample falls at or before `t` (strictly before when `!inclusive`).
    fn due(&self, t: Real, inclusive: bool) -> Option<Real> {
        self.next_time().filter(|&s| if inclusive { s <= t + TIME_EPS } else { s < t - TIME_EPS })
    }

    fn record(&mut self, t: Real, x: &[Real], modes: &JointModes) -> Result<(), SimulationError> {
        let start = Instant::now();
        check_finite(self.m, t, x)?;
        let l = &self.m.layout;
        let tip = self.m.tip(x, &mut self.ws);
        let momentum = self.m.momentum(x, &mut self.ws);
        let q: Vec<Real> = self.ws.q.clone();
        let s = SampleState { t, base: crate::state::Layout::vec2(x, l.base_position()), phi: x[l.angle(0)], q: &q, tip, momentum };
        let mut row = self.m.model.sample(&s, modes, &mut self.ws.kin);
        let pad_max = (1..=l.n).map(|j| crate::state::Layout::vec2(x, l.pad(j)).norm()).fold(0.0, Real::max);
        row.extra.push(pad_max);
        self.rows.push(row);
        self.progress.advance(t);
        self.busy += start.elapsed().as_secs_f64();
        Ok(())
    }
}

/// Pad deflection (m) past which the soft pads no longer stand for joints: a blow-up.
pub const MAX_PAD_DEFLECTION: Real = 0.01;

/// Fails with the name of the first state entry that is non-finite or past its bound:
/// body speeds and rates [`MAX_RATE`], angles and positions [`MAX_EXTENT`], pads
/// [`MAX_PAD_DEFLECTION`].
fn check_finite(m: &BondGraphModel, t: Real, x: &[Real]) -> Result<(), SimulationError> {
    let (l, robot) = (&m.layout, &m.model.robot);
    for k in 0..=l.n {
        let i = l.momentum(k);
        check_value(t, || l.name(i), x[i] / robot.body_mass(k), MAX_RATE)?;
        check_value(t, || l.name(i + 1), x[i + 1] / robot.body_mass(k), MAX_RATE)?;
        check_value(t, || l.name(i + 2), x[i + 2] / robot.body_inertia(k), MAX_RATE)?;
        check_value(t, || l.name(l.angle(k)), x[l.angle(k)], MAX_EXTENT)?;
    }
    for j in 1..=l.n {
        let i = l.pad(j);
        check_value(t, || l.name(i), x[i], MAX_PAD_DEFLECTION)?;
        check_value(t, || l.name(i + 1), x[i + 1], MAX_PAD_DEFLECTION)?;
    }
    for i in l.base_position()..l.len() {
        check_value(t, || l.name(i), x[i], MAX_EXTENT)?;
    }
    Ok(())
}

/// Where a run starts: time, state and joint modes.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialCondition {
    /// s.
    pub t: Real,
    /// State vector (see [`crate::state::Layout`]).
    pub x: Vec<Real>,
    /// Active pair and locks in force at `t`.
    pub modes: JointModes,
}

impl InitialCondition {
    /// The scenario's start: at rest, pads relaxed, the stage's first pair active.
    pub fn start(m: &BondGraphModel, schedule: &Schedule) -> Self {
        Self { t: 0.0, x: m.initial_state(), modes: JointModes::initial(schedule.switches[0].1, &m.model.robot.initial_q) }
    }
}

/// Runs `stage` of the model with `method`, from the initial state to the scenario's
/// duration.
pub fn simulate(m: &BondGraphModel, stage: &StageParams, method: Method, progress: &dyn Progress) -> Result<RunOutput, SimulationError> {
    let schedule = Schedule::from_stage(stage).ok_or_else(|| SimulationError::unplanned(&stage.name))?;
    let ic = InitialCondition::start(m, &schedule);
    Ok(simulate_span(m, &ic, &schedule, m.model.scenario.duration, method, progress)?.0)
}

/// Runs from `ic` to `t_end` (s), switching at the schedule's times inside (ic.t, t_end];
/// rows on the scenario's sample grid within [ic.t, t_end]. Returns the run and the
/// condition at `t_end`, from which another span can continue.
pub fn simulate_span(
    m: &BondGraphModel,
    ic: &InitialCondition,
    schedule: &Schedule,
    t_end: Real,
    method: Method,
    progress: &dyn Progress,
) -> Result<(RunOutput, InitialCondition), SimulationError> {
    let dt = m.model.scenario.sample_interval;
    method.check(dt)?;
    let k0 = (ic.t / dt - TIME_EPS).ceil().max(0.0) as u64;
    let times: Vec<Real> = (k0..).map(|k| k as Real * dt).take_while(|&s| s <= t_end + TIME_EPS).collect();
    let mut rec = Recorder { m, ws: m.workspace(), times, rows: Vec::new(), progress, busy: 0.0 };
    let segs = segments(schedule, ic.t, t_end);
    let start = Instant::now();
    let (mut stats, end) = match method {
        Method::Rk4 { dt } => run_rk4(m, ic, &segs, dt, &mut rec)?,
        Method::Tsit45(tol) | Method::Bdf(tol) | Method::Esdirk34(tol) => run_diffsol(m, ic, &segs, method, tol, &mut rec)?,
    };
    stats.wall_time = start.elapsed().as_secs_f64();
    stats.output_time = rec.busy;
    let trajectory = Trajectory { rows: rec.rows, extra_columns: vec![PAD_COLUMN.to_string()] };
    Ok((RunOutput { trajectory, stats, method: method.label() }, end))
}

/// A stretch of constant modes: (end time, pair to switch to at its start (None for the
/// first), is_last).
type Segment = (Real, Option<[usize; 2]>, bool);

/// The segments of `schedule` between `t0` and `t_end`.
fn segments(schedule: &Schedule, t0: Real, t_end: Real) -> Vec<Segment> {
    let inner: Vec<(Real, [usize; 2])> =
        schedule.switches.iter().copied().filter(|&(ts, _)| ts > t0 + TIME_EPS && ts < t_end - TIME_EPS).collect();
    let mut out = Vec::with_capacity(inner.len() + 1);
    let mut pending = None;
    for &(ts, pair) in &inner {
        out.push((ts, pending, false));
        pending = Some(pair);
    }
    out.push((t_end, pending, true));
    out
}

fn run_rk4(
    m: &BondGraphModel,
    ic: &InitialCondition,
    segs: &[Segment],
    dt: Real,
    rec: &mut Recorder,
) -> Result<(RunStats, InitialCondition), SimulationError> {
    let n = m.layout.len();
    let mut x = ic.x.clone();
    let mut modes = ic.modes.clone();
    let mut ws = m.workspace();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut stats = RunStats::default();
    let mut t = ic.t;
    for &(t_end, switch, last) in segs {
        if let Some(pair) = switch {
            modes.switch_to(pair, &m.layout.joint_angles(&x));
        }
        loop {
            while rec.due(t, true).is_some() && rec.due(t_end, last).is_some() {
                let s = rec.next_time().unwrap();
                rec.record(s, &x, &modes)?;
            }
            if t >= t_end - TIME_EPS {
                break;
            }
            // Land on the next sample or the segment's end, whichever comes first.
            let target = rec.next_time().map_or(t_end, |s| s.min(t_end));
            let h = dt.min(target - t);
            let target_hit = (target - t - h).abs() < TIME_EPS;
            m.rhs(t, &x, &modes, &mut ws, &mut k1);
            axpy(&mut tmp, &x, 0.5 * h, &k1);
            m.rhs(t + 0.5 * h, &tmp, &modes, &mut ws, &mut k2);
            axpy(&mut tmp, &x, 0.5 * h, &k2);
            m.rhs(t + 0.5 * h, &tmp, &modes, &mut ws, &mut k3);
            axpy(&mut tmp, &x, h, &k3);
            m.rhs(t + h, &tmp, &modes, &mut ws, &mut k4);
            for i in 0..n {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t = if target_hit { target } else { t + h };
            stats.steps += 1;
            stats.rhs_evals += 4;
            check_finite(m, t, &x)?;
        }
        t = t_end;
    }
    Ok((stats, InitialCondition { t, x, modes }))
}

/// out = x + a y.
fn axpy(out: &mut [Real], x: &[Real], a: Real, y: &[Real]) {
    for i in 0..out.len() {
        out[i] = x[i] + a * y[i];
    }
}

fn run_diffsol(
    m: &BondGraphModel,
    ic: &InitialCondition,
    segs: &[Segment],
    method: Method,
    tol: Tolerances,
    rec: &mut Recorder,
) -> Result<(RunStats, InitialCondition), SimulationError> {
    let n = m.layout.len();
    let x0 = ic.x.clone();
    let modes = RefCell::new(ic.modes.clone());
    let ws = RefCell::new(m.workspace());
    let rhs_count = Cell::new(0u64);
    let jvp_count = Cell::new(0u64);
    // Forward-difference Jacobian–vector products reuse f(x) while x is unchanged.
    let fd = RefCell::new((vec![Real::NAN; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]));
    let rhs = |x: &[Real], _p: &[Real], t: Real, y: &mut [Real]| {
        rhs_count.set(rhs_count.get() + 1);
        m.rhs(t, x, &modes.borrow(), &mut ws.borrow_mut(), y);
    };
    let jac_mul = |x: &[Real], _p: &[Real], t: Real, v: &[Real], y: &mut [Real]| {
        jvp_count.set(jvp_count.get() + 1);
        let mut fd = fd.borrow_mut();
        let (x_cached, f0, xp, f1) = &mut *fd;
        let mut ws = ws.borrow_mut();
        let modes = modes.borrow();
        if x_cached.as_slice() != x {
            x_cached.copy_from_slice(x);
            m.rhs(t, x, &modes, &mut ws, f0);
            rhs_count.set(rhs_count.get() + 1);
        }
        let vnorm = v.iter().fold(0.0, |a: Real, b| a.max(b.abs()));
        if vnorm == 0.0 {
            y.fill(0.0);
            return;
        }
        let xnorm = x.iter().zip(v).fold(0.0, |a: Real, (xi, vi)| a.max((xi * vi).abs() / vnorm));
        let eps = Real::EPSILON.sqrt() * xnorm.max(1e-6) / vnorm;
        for i in 0..n {
            xp[i] = x[i] + eps * v[i];
        }
        m.rhs(t, xp, &modes, &mut ws, f1);
        rhs_count.set(rhs_count.get() + 1);
        for i in 0..n {
            y[i] = (f1[i] - f0[i]) / eps;
        }
    };
    let init = |_p: &[Real], _t: Real, y: &mut [Real]| y.copy_from_slice(&x0);
    let solver_error = |t: Real, e: diffsol::error::DiffsolError| SimulationError::Diverged {
        t,
        variable: "the integrator".into(),
        reason: e.to_string(),
    };
    let mut problem = OdeBuilder::<M>::new()
        .t0(ic.t)
        .h0(1e-6)
        .rtol(tol.rtol)
        .atol([tol.atol])
        .rhs_implicit(rhs, jac_mul)
        .init(init, n)
        .build()
        .map_err(|e| solver_error(0.0, e))?;
    problem.ode_options.max_number_timesteps = 100_000_000;
    let stats = match method {
        Method::Bdf(_) => drive(&problem, problem.bdf::<LS>().map_err(|e| solver_error(ic.t, e))?, m, segs, &modes, rec)?,
        Method::Esdirk34(_) => drive(&problem, problem.esdirk34::<LS>().map_err(|e| solver_error(ic.t, e))?, m, segs, &modes, rec)?,
        Method::Tsit45(_) => drive(&problem, problem.tsit45().map_err(|e| solver_error(ic.t, e))?, m, segs, &modes, rec)?,
        Method::Rk4 { .. } => unreachable!("RK4 is not a diffsol method"),
    };
    let (mut stats, t_end, x_end) = stats;
    stats.rhs_evals = rhs_count.get();
    stats.jacobian_evals = jvp_count.get() / n as u64;
    Ok((stats, InitialCondition { t: t_end, x: x_end, modes: modes.into_inner() }))
}

fn drive<'a, Eqn, S>(
    problem: &'a OdeSolverProblem<Eqn>,
    mut solver: S,
    m: &BondGraphModel,
    segs: &[Segment],
    modes: &RefCell<JointModes>,
    rec: &mut Recorder,
) -> Result<(RunStats, Real, Vec<Real>), SimulationError>
where
    Eqn: OdeEquations<T = Real, V = V> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let mut buf = solver.state().y.clone();
    for &(t_end, switch, last) in segs {
        if let Some(pair) = switch {
            let q = m.layout.joint_angles(slice(solver.state().y));
            modes.borrow_mut().switch_to(pair, &q);
            let st = solver.state_mut();
            problem.eqn.rhs().call_inplace(st.y, *st.t, st.dy);
        }
        // Samples at the segment's start (a switch already shows the new pair).
        while let Some(s) = rec.due(solver.state().t, true) {
            rec.record(s, slice(solver.state().y), &modes.borrow())?;
        }
        solver.set_stop_time(t_end).map_err(|e| diverged(m, &solver, e))?;
        loop {
            let reason = solver.step().map_err(|e| diverged(m, &solver, e))?;
            let t = solver.state().t;
            check_finite(m, t, slice(solver.state().y))?;
            while let Some(s) = rec.due(t, last || t < t_end - TIME_EPS).filter(|&s| s < t_end - TIME_EPS || last) {
                solver.interpolate_inplace(s.min(t), &mut buf).map_err(|e| diverged(m, &solver, e))?;
                rec.record(s, slice(&buf), &modes.borrow())?;
            }
            if reason == OdeSolverStopReason::TstopReached {
                break;
            }
        }
    }
    let s = solver.get_statistics();
    let stats = RunStats { steps: s.number_of_steps as u64, rejected_steps: s.number_of_error_test_failures as u64, ..RunStats::default() };
    Ok((stats, solver.state().t, slice(solver.state().y).to_vec()))
}

/// A solver failure as a divergence at the solver's last good time.
fn diverged<'a, Eqn, S>(m: &BondGraphModel, solver: &S, e: diffsol::error::DiffsolError) -> SimulationError
where
    Eqn: OdeEquations<T = Real, V = V> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let st = solver.state();
    let (y, dy) = (slice(st.y), slice(st.dy));
    // The entry whose rate is largest relative to its size is the likeliest culprit.
    let worst = (0..y.len())
        .max_by(|&a, &b| {
            let r = |i: usize| if dy[i].is_finite() { dy[i].abs() / (1.0 + y[i].abs()) } else { Real::INFINITY };
            r(a).total_cmp(&r(b))
        })
        .unwrap_or(0);
    SimulationError::Diverged { t: st.t, variable: m.layout.name(worst), reason: e.to_string() }
}

/// A diffsol vector's entries.
fn slice(v: &V) -> &[Real] {
    v.inner().as_slice()
}

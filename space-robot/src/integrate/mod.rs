//! The run driver shared by every ODE model ([`OdeModel`]): integrators behind one
//! interface, every schedule switch landed on a step boundary, a row every
//! `sample_interval`.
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
//! and restarts from the same state (BDF at order 1). After every step the model checks its
//! state ([`OdeModel::check_state`]) and a blow-up names the entry.

mod diffsol_run;
mod method;
mod ode_model;
mod rk4;

use std::time::Instant;

pub use diffsol_run::SPARSE_FROM;
pub use method::{Method, Tolerances, sci};
pub use ode_model::{InitialCondition, OdeModel};

use crate::math::Real;
use crate::run::{Progress, RunOutput, SimulationError};
use crate::scenario::StageParams;
use crate::schedule::{JointModes, Schedule};
use crate::trajectory::{Row, Trajectory};

/// Two times this close (s) are the same instant of the schedule or sample grid.
const TIME_EPS: Real = 1e-9;

/// Collects the sampled rows and reports progress.
struct Recorder<'a, M: OdeModel + ?Sized> {
    m: &'a M,
    ws: M::Workspace,
    times: Vec<Real>,
    rows: Vec<Row>,
    progress: &'a dyn Progress,
    /// Time spent in [`Recorder::record`], s.
    busy: f64,
}

impl<M: OdeModel + ?Sized> Recorder<'_, M> {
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
        self.m.check_state(t, x)?;
        let row = self.m.sample(t, x, modes, &mut self.ws);
        self.rows.push(row);
        self.progress.advance(t);
        self.busy += start.elapsed().as_secs_f64();
        Ok(())
    }
}

/// Runs `stage` of the model with `method`, from the initial state to the scenario's
/// duration.
pub fn simulate<M: OdeModel + ?Sized>(
    m: &M,
    stage: &StageParams,
    method: Method,
    progress: &dyn Progress,
) -> Result<RunOutput, SimulationError> {
    let schedule = Schedule::from_stage(stage).ok_or_else(|| SimulationError::unplanned(&stage.name))?;
    let ic = InitialCondition::start(m, &schedule);
    Ok(simulate_span(m, &ic, &schedule, m.model().scenario.duration, method, progress)?.0)
}

/// Runs from `ic` to `t_end` (s), switching at the schedule's times inside (ic.t, t_end];
/// rows on the scenario's sample grid within [ic.t, t_end]. Returns the run and the
/// condition at `t_end`, from which another span can continue.
pub fn simulate_span<M: OdeModel + ?Sized>(
    m: &M,
    ic: &InitialCondition,
    schedule: &Schedule,
    t_end: Real,
    method: Method,
    progress: &dyn Progress,
) -> Result<(RunOutput, InitialCondition), SimulationError> {
    let dt = m.model().scenario.sample_interval;
    method.check(dt)?;
    let k0 = (ic.t / dt - TIME_EPS).ceil().max(0.0) as u64;
    let times: Vec<Real> = (k0..).map(|k| k as Real * dt).take_while(|&s| s <= t_end + TIME_EPS).collect();
    let mut rec = Recorder { m, ws: m.workspace(), times, rows: Vec::new(), progress, busy: 0.0 };
    let segs = segments(schedule, ic.t, t_end);
    let start = Instant::now();
    let (mut stats, end) = match method {
        Method::Rk4 { dt } => rk4::run(m, ic, &segs, dt, &mut rec)?,
        Method::Tsit45(tol) | Method::Bdf(tol) | Method::Esdirk34(tol) => diffsol_run::run(m, ic, &segs, method, tol, &mut rec)?,
    };
    stats.wall_time = start.elapsed().as_secs_f64();
    stats.output_time = rec.busy;
    let trajectory = Trajectory { rows: rec.rows, extra_columns: m.extra_columns() };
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

/// Runs `m` with every joint locked at its initial angle for `t_end` s and returns each
/// joint's deflection θ − θ_lock, rad: the body of every model's locked-joint reference
/// problem (the model carries the disturbance torque).
pub fn locked_joint_deflection<M: OdeModel + ?Sized>(m: &M, t_end: Real, method: Method) -> Result<Vec<Real>, SimulationError> {
    let q0 = &m.model().robot.initial_q;
    let ic = InitialCondition { t: 0.0, x: m.initial_state(), modes: JointModes::all_locked(q0) };
    let schedule = Schedule { switches: vec![(0.0, [0, 0])] };
    let (_, end) = simulate_span(m, &ic, &schedule, t_end, method, &crate::run::NoProgress)?;
    Ok(m.joint_angles(&end.x).iter().zip(q0).map(|(a, b)| a - b).collect())
}

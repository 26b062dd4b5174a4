//! The run driver: one stage, or a span of one, with any [`Method`], sampled on the
//! scenario's grid.

use std::time::Instant;

use super::method::Method;
use super::ode_model::{InitialCondition, OdeModel};
use super::recorder::{Recorder, TIME_EPS, rows_alongside, segments};
use super::stiffness::fastest;
use super::{diffsol_run, rk4};
use crate::control::{JointModes, Schedule};
use crate::math::Real;
use crate::run::{Progress, RunOutput, SimulationError};
use crate::scenario::StageParams;
use crate::trajectory::Trajectory;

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
    // Every buffer sized by the samples is reserved whole first: one the system cannot give
    // is an error here, not an abort later.
    let most = (((t_end + TIME_EPS) / dt).floor().max(0.0) as u64 + 2).saturating_sub(k0);
    let mut times: Vec<Real> = crate::run::samples_buffer(usize::try_from(most).unwrap_or(usize::MAX))?;
    times.extend((k0..).map(|k| k as Real * dt).take_while(|&s| s <= t_end + TIME_EPS));
    let rows = crate::run::samples_buffer(times.len())?;
    let segs = segments(schedule, ic.t, t_end);
    let start = Instant::now();
    let (run, rows) = rows_alongside(m, rows, times.len(), |sink| {
        let mut rec = Recorder::new(m, times, progress, sink);
        let run = match method {
            Method::Rk4 { dt } => rk4::run(m, ic, &segs, dt, &mut rec),
            Method::Tsit45(tol) | Method::Bdf(tol) | Method::Esdirk34(tol) => diffsol_run::run(m, ic, &segs, method, tol, &mut rec),
        };
        rec.hand_over();
        run.map(|r| (r, rec.busy, start.elapsed().as_secs_f64()))
    });
    let ((mut stats, end), recording, integrated) = run.map_err(|e| blame(m, method, e))?;
    stats.wall_time = start.elapsed().as_secs_f64();
    // Recording, and waiting for the rows once the integration is over.
    stats.output_time = recording + (stats.wall_time - integrated);
    let trajectory = Trajectory { rows, extra_columns: m.extra_columns() };
    Ok((RunOutput { trajectory, stats, method: method.label() }, end))
}

/// A run that diverged or went over budget, blamed on the model's fastest time scale: the
/// key and value to change, and what else to try.
fn blame<M: OdeModel + ?Sized>(m: &M, method: Method, e: SimulationError) -> SimulationError {
    let Some(ts) = fastest(m.time_scales()).filter(|_| crate::Classify::class(&e) == crate::ExitClass::Runtime) else { return e };
    let explicit = matches!(method, Method::Tsit45(_) | Method::Rk4 { .. });
    let stiff = if explicit { ", or a stiff integrator (--integrator bdf)" } else { "" };
    let budget = if matches!(e, SimulationError::OverBudget { .. }) { ", or raise the budget with --limit rhs=N" } else { "" };
    e.with_cause(format!("the scenario's fastest time scale is {ts}: try a smaller {}{stiff}{budget}", ts.key))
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

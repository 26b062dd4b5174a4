//! The Rapier run: each step reads the multibody state, calls the shared controller, sets
//! the locks as implicit joint springs and applies the active pair's torques, then steps.
//!
//! The PID integral z is advanced with the same explicit step as Rapier (z += dt e_p).
//! A switch time that is not a whole number of steps is landed on by one shortened step.

use std::time::Instant;

use rayon::prelude::*;

use space_robot::control::Measured;
use space_robot::control::{JointModes, Schedule};
use space_robot::math::{Real, Vec2};
use space_robot::model::SampleState;
use space_robot::robot::Kinematics;
use space_robot::robot::SystemMomentum;
use space_robot::run::{MAX_EXTENT, MAX_RATE, Progress, RunOutput, RunStats, SimulationError, check_value};
use space_robot::scenario::StageParams;
use space_robot::trajectory::Trajectory;
use space_robot::{Model, Scenario};

use crate::world::{MultibodyState, RobotWorld};

/// Rapier's time stepping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSettings {
    /// Time step, s; default [`StepSettings::for_stage`]: 1 ms where that is stable.
    /// `sample_interval` must be a whole number of steps.
    pub dt: Real,
    /// Solver substeps per step (`num_solver_iterations`); default 1.
    pub substeps: usize,
    /// Most steps × substeps of one run; default [`space_robot::Limits`]' `max_steps` (5e7).
    pub max_steps: u64,
}

impl Default for StepSettings {
    fn default() -> Self {
        Self { dt: 1e-3, substeps: 1, max_steps: space_robot::Limits::default().max_steps }
    }
}

/// Fraction of the explicit stability limit the default step stays under: the limit is
/// evaluated at the initial configuration and the effective mass changes along the path
/// (on the paper's stages by less than 20 %).
pub const STABILITY_MARGIN: Real = 0.65;

/// The explicit tip controller's stability limit for the pairs a stage drives, s:
/// 2 m_eff / K_D with m_eff the smallest effective tip mass of those pairs at the initial
/// configuration (Rapier integrates the controller's velocity feedback explicitly). Infinite
/// when K_D = 0. The paper's stage III: 1.63 ms (pair 4-6).
pub fn stability_limit(m: &Model, pairs: &[[usize; 2]]) -> Real {
    let kd = m.controller.pid.kd;
    if kd <= 0.0 {
        return Real::INFINITY;
    }
    let mut kin = Kinematics::new(m.robot.n);
    kin.update(&m.robot, m.robot.initial_base, m.robot.initial_phi, &m.robot.initial_q);
    let m_eff = pairs.iter().map(|&p| space_robot::robot::tip_effective_mass(&m.robot, &kin, p)).fold(Real::INFINITY, Real::min);
    2.0 * m_eff / kd
}

impl StepSettings {
    /// The default for a stage driving `pairs`: the largest whole fraction of the sample
    /// interval at most 1 ms and at most [`STABILITY_MARGIN`] × [`stability_limit`]. The
    /// paper gives 1 ms; two links of 1.5 m give 0.53 ms.
    pub fn for_stage(m: &Model, pairs: &[[usize; 2]]) -> Self {
        let cap = (STABILITY_MARGIN * stability_limit(m, pairs)).min(1e-3);
        let si = m.scenario.sample_interval;
        let k = (si / cap - 1e-9).ceil().max(1.0);
        Self { dt: si / k, ..Self::default() }
    }
}

/// The read-only Rapier model: the shared model of one scenario.
#[derive(Debug, Clone)]
pub struct RapierModel {
    /// Robot, controller, obstacles.
    pub model: Model,
}

impl RapierModel {
    /// The model of a validated scenario.
    pub fn new(scenario: &Scenario) -> Self {
        Self { model: Model::new(scenario) }
    }
}

fn bad(key: &str, v: impl ToString, reason: &str) -> SimulationError {
    SimulationError::BadSetting { key: key.into(), value: v.to_string(), reason: reason.into() }
}

/// Applies `modes` to the world: locked joints get the implicit spring to θ_lock.
fn apply_modes(world: &mut RobotWorld, m: &Model, modes: &JointModes) {
    let b = m.robot.joint_damping;
    for j in 1..=m.robot.n {
        let lock = modes.is_locked(j).then(|| (m.controller.lock.kp, m.controller.lock.kd, modes.theta_lock[j - 1]));
        world.set_lock(j, lock, b);
    }
}

/// Names the first entry of the state that is non-finite or past the blow-up bounds.
fn check_finite(t: Real, s: &MultibodyState) -> Result<(), SimulationError> {
    let extents = [("base x", s.base.x), ("base y", s.base.y), ("base angle", s.phi)];
    let rates = [("base vx", s.v_base.x), ("base vy", s.v_base.y), ("base rate", s.omega)];
    for (name, v) in extents {
        check_value(t, || name.into(), v, MAX_EXTENT)?;
    }
    for (name, v) in rates {
        check_value(t, || name.into(), v, MAX_RATE)?;
    }
    for (j, (&q, &qd)) in s.q.iter().zip(&s.qdot).enumerate() {
        check_value(t, || format!("q{}", j + 1), q, MAX_EXTENT)?;
        check_value(t, || format!("q{} rate", j + 1), qd, MAX_RATE)?;
    }
    Ok(())
}

/// Runs `stage` with Rapier from the initial state to the scenario's duration.
pub fn simulate(
    rm: &RapierModel,
    stage: &StageParams,
    settings: StepSettings,
    progress: &dyn Progress,
) -> Result<RunOutput, SimulationError> {
    let m = &rm.model;
    let sc = &m.scenario;
    if !(settings.dt > 0.0 && settings.dt.is_finite()) {
        return Err(bad("--dt", settings.dt, "must be > 0"));
    }
    let per_sample = sc.sample_interval / settings.dt;
    if (per_sample - per_sample.round()).abs() > 1e-6 || per_sample.round() < 1.0 {
        return Err(bad("--dt", settings.dt, &format!("must divide sample_interval = {} s into whole steps", sc.sample_interval)));
    }
    if settings.substeps == 0 {
        return Err(bad("--substeps", 0, "must be at least 1"));
    }
    let work = (sc.n_samples() as Real - 1.0) * per_sample.round() * settings.substeps as Real;
    if work > settings.max_steps as Real {
        return Err(bad(
            "--dt",
            settings.dt,
            &format!(
                "with --substeps {} needs {work:.3e} solver steps, over the limit of {:.0e} (raise it with --limit steps=N)",
                settings.substeps, settings.max_steps as Real
            ),
        ));
    }
    let per_sample = per_sample.round() as u64;
    let schedule = Schedule::from_stage(stage).ok_or_else(|| SimulationError::unplanned(&stage.name))?;
    let mut world = RobotWorld::new(m, settings.dt, settings.substeps);
    let mut modes = JointModes::initial(schedule.switches[0].1, &m.robot.initial_q);
    apply_modes(&mut world, m, &modes);
    let mut kin = Kinematics::new(m.robot.n);
    let mut z = Vec2::zeros();
    let mut samples: Vec<(Real, MultibodyState, JointModes)> = space_robot::run::samples_buffer(sc.n_samples())?;
    let mut rows = space_robot::run::samples_buffer(sc.n_samples())?;
    let mut stats = RunStats::default();
    let start = Instant::now();

    // The states are kept during the run; their rows are built in parallel after it.
    let mut record = |t: Real, s: &MultibodyState, modes: &JointModes| {
        samples.push((t, s.clone(), modes.clone()));
        progress.advance(t);
    };

    let switches: Vec<(Real, [usize; 2])> = schedule.switches[1..].to_vec();
    let mut next_switch = 0;
    let n_samples = sc.n_samples() as u64;
    let mut t = 0.0;
    let mut state = world.state();
    record(0.0, &state, &modes);
    // Time is counted in whole steps (k dt) plus the offset of a shortened step at a switch.
    let mut k: u64 = 0;
    let total = (n_samples - 1) * per_sample;
    while k < total {
        let t_next = (k + 1) as Real * settings.dt;
        // A switch inside (t, t_next]: step to it exactly first.
        if let Some(&(ts, pair)) = switches.get(next_switch) {
            if ts <= t + 1e-12 {
                modes.switch_to(pair, &state.q);
                apply_modes(&mut world, m, &modes);
                next_switch += 1;
                continue;
            }
            if ts < t_next - 1e-12 {
                step(&mut world, m, &mut kin, &mut z, &state, &modes, t, ts - t);
                t = ts;
                world.read_state(&mut state);
                stats.steps += 1;
                check_finite(t, &state)?;
                continue;
            }
        }
        step(&mut world, m, &mut kin, &mut z, &state, &modes, t, t_next - t);
        k += 1;
        t = t_next;
        world.read_state(&mut state);
        stats.steps += 1;
        check_finite(t, &state)?;
        if let Some(&(ts, pair)) = switches.get(next_switch)
            && (ts - t).abs() <= 1e-12
        {
            modes.switch_to(pair, &state.q);
            apply_modes(&mut world, m, &modes);
            next_switch += 1;
        }
        if k.is_multiple_of(per_sample) {
            record((k / per_sample) as Real * sc.sample_interval, &state, &modes);
        }
    }
    let t0 = Instant::now();
    rows.par_extend(samples.par_chunks(256).flat_map_iter(|chunk| {
        let mut kin = Kinematics::new(m.robot.n);
        chunk.iter().map(move |(t, s, modes)| sample_row(m, *t, s, modes, &mut kin)).collect::<Vec<_>>()
    }));
    let output_time = t0.elapsed().as_secs_f64();
    stats.wall_time = start.elapsed().as_secs_f64();
    stats.output_time = output_time;
    let method = format!("rapier dt={:e} substeps={}", settings.dt, settings.substeps);
    Ok(RunOutput { trajectory: Trajectory { rows, extra_columns: Vec::new() }, stats, method })
}

/// The CSV row of a multibody state at time t. Writes `kin`.
fn sample_row(m: &Model, t: Real, s: &MultibodyState, modes: &JointModes, kin: &mut Kinematics) -> space_robot::trajectory::Row {
    kin.update(&m.robot, s.base, s.phi, &s.q);
    let momentum = SystemMomentum::of_rigid_robot(&m.robot, kin, s.v_base, s.omega, &s.qdot);
    let sample = SampleState { t, base: s.base, phi: s.phi, q: &s.q, tip: kin.tip(), momentum };
    m.sample(&sample, modes, kin)
}

/// One Rapier step of length `h` from `state` at time `t`.
#[allow(clippy::too_many_arguments)]
fn step(world: &mut RobotWorld, m: &Model, kin: &mut Kinematics, z: &mut Vec2, s: &MultibodyState, modes: &JointModes, t: Real, h: Real) {
    kin.update(&m.robot, s.base, s.phi, &s.q);
    let measured = Measured { base: s.base, phi: s.phi, v_base: s.v_base, omega: s.omega, q: &s.q, qdot: &s.qdot };
    world.reset_torques();
    if modes.has_active() {
        let out = m.controller.active_torques(t, &measured, *z, modes.active, kin);
        world.add_joint_torque(modes.active[0], out.active_torque[0]);
        world.add_joint_torque(modes.active[1], out.active_torque[1]);
        *z += h * out.z_dot;
    }
    world.move_obstacles(m, t + h);
    world.world.integration_parameters.dt = h;
    world.world.step();
}

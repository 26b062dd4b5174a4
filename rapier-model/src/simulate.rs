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

/// The longest default step, s.
pub const MAX_DEFAULT_STEP: Real = 1e-3;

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
        let cap = (STABILITY_MARGIN * stability_limit(m, pairs)).min(MAX_DEFAULT_STEP);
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

fn bad(key: &str, v: Real, reason: &str) -> SimulationError {
    SimulationError::BadSetting { key: key.into(), value: space_robot::error::short_number(v), reason: reason.into() }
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

/// Checks `settings` against the scenario and returns the whole steps per sample.
fn steps_per_sample(sc: &Scenario, settings: StepSettings) -> Result<u64, SimulationError> {
    if !(settings.dt > 0.0 && settings.dt.is_finite()) {
        return Err(bad("--dt", settings.dt, "must be > 0"));
    }
    let per_sample = sc.sample_interval / settings.dt;
    if (per_sample - per_sample.round()).abs() > 1e-6 || per_sample.round() < 1.0 {
        return Err(bad("--dt", settings.dt, &format!("must divide sample_interval = {} s into whole steps", sc.sample_interval)));
    }
    if settings.substeps == 0 {
        return Err(bad("--substeps", 0.0, "must be at least 1"));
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
    Ok(per_sample.round() as u64)
}

/// One Rapier run in progress: the world, the controller's state and the recorded samples.
struct Stepper<'a> {
    m: &'a Model,
    world: RobotWorld,
    kin: Kinematics,
    /// The PID integral.
    z: Vec2,
    state: MultibodyState,
    modes: JointModes,
    /// The switches after the first, and the index of the next one.
    switches: Vec<(Real, [usize; 2])>,
    next_switch: usize,
    t: Real,
    steps: u64,
    /// The states kept during the run; their rows are built in parallel after it.
    samples: Vec<(Real, MultibodyState, JointModes)>,
    progress: &'a dyn Progress,
}

impl Stepper<'_> {
    /// Records the current state as the sample at time `t`.
    fn record(&mut self, t: Real) {
        self.samples.push((t, self.state.clone(), self.modes.clone()));
        self.progress.advance(t);
    }

    /// The time of the next switch, if any is left.
    fn next_switch_time(&self) -> Option<Real> {
        self.switches.get(self.next_switch).map(|&(ts, _)| ts)
    }

    /// Takes the next switch if `due` holds for its time; true if it did.
    fn switch_if(&mut self, due: impl Fn(Real) -> bool) -> bool {
        let Some(&(ts, pair)) = self.switches.get(self.next_switch) else { return false };
        if !due(ts) {
            return false;
        }
        self.modes.switch_to(pair, &self.state.q);
        apply_modes(&mut self.world, self.m, &self.modes);
        self.next_switch += 1;
        true
    }

    /// Steps from the current time to `to`, reads the new state and checks it.
    fn advance_to(&mut self, to: Real) -> Result<(), SimulationError> {
        step(&mut self.world, self.m, &mut self.kin, &mut self.z, &self.state, &self.modes, self.t, to - self.t);
        self.t = to;
        self.world.read_state(&mut self.state);
        self.steps += 1;
        check_finite(self.t, &self.state)
    }

    /// Steps `total` whole steps of `dt`, landing on each switch, recording every `per_sample`-th.
    fn run(&mut self, dt: Real, total: u64, per_sample: u64, sample_interval: Real) -> Result<(), SimulationError> {
        // Time is counted in whole steps (k dt) plus the offset of a shortened step at a switch.
        let mut k: u64 = 0;
        while k < total {
            let t_next = (k + 1) as Real * dt;
            let t = self.t;
            // A switch inside (t, t_next]: step to it exactly first.
            if self.switch_if(|ts| ts <= t + 1e-12) {
                continue;
            }
            if let Some(ts) = self.next_switch_time()
                && ts < t_next - 1e-12
            {
                self.advance_to(ts)?;
                continue;
            }
            self.advance_to(t_next)?;
            k += 1;
            self.switch_if(|ts| (ts - t_next).abs() <= 1e-12);
            if k.is_multiple_of(per_sample) {
                self.record((k / per_sample) as Real * sample_interval);
            }
        }
        Ok(())
    }
}

/// The CSV rows of the recorded samples, built in parallel.
fn rows_of(m: &Model, samples: &[(Real, MultibodyState, JointModes)], rows: &mut Vec<space_robot::trajectory::Row>) {
    rows.par_extend(samples.par_chunks(256).flat_map_iter(|chunk| {
        let mut kin = Kinematics::new(m.robot.n);
        chunk.iter().map(move |(t, s, modes)| sample_row(m, *t, s, modes, &mut kin)).collect::<Vec<_>>()
    }));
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
    let per_sample = steps_per_sample(sc, settings)?;
    let schedule = Schedule::from_stage(stage).ok_or_else(|| SimulationError::unplanned(&stage.name))?;
    let mut world = RobotWorld::new(m, settings.dt, settings.substeps);
    let modes = JointModes::initial(schedule.switches[0].1, &m.robot.initial_q);
    apply_modes(&mut world, m, &modes);
    let samples = space_robot::run::samples_buffer(sc.n_samples())?;
    let mut rows = space_robot::run::samples_buffer(sc.n_samples())?;
    let start = Instant::now();
    let state = world.state();
    let switches = schedule.switches[1..].to_vec();
    let kin = Kinematics::new(m.robot.n);
    let mut run = Stepper { m, world, kin, z: Vec2::zeros(), state, modes, switches, next_switch: 0, t: 0.0, steps: 0, samples, progress };
    run.record(0.0);
    run.run(settings.dt, (sc.n_samples() as u64 - 1) * per_sample, per_sample, sc.sample_interval)?;
    let t0 = Instant::now();
    rows_of(m, &run.samples, &mut rows);
    let stats = RunStats {
        steps: run.steps,
        output_time: t0.elapsed().as_secs_f64(),
        wall_time: start.elapsed().as_secs_f64(),
        ..RunStats::default()
    };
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

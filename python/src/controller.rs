//! `Controller`: the shared controller of model.md §2 (space_robot::control) as an object an
//! external engine calls at every step, keeping the PID integral and the joint modes.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use space_robot::control::{Controller as Law, JointModes, Measured, Schedule};
use space_robot::math::Vec2;
use space_robot::robot::{Kinematics, Robot};

use crate::scenario::Scenario as PyScenario;
use crate::{STATE_LIMIT, ScenarioError, chain, guarded, value_error, vector};
use space_robot::trajectory::TIME_LIMIT;

/// `out=` of [`Controller::torques`]: a writable, contiguous float64 array of shape (n,), or
/// a one-line `ValueError` saying which of these it is not.
fn out_array<'py>(o: &Bound<'py, PyAny>, n: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let want = format!("out: must be a writable contiguous float64 array of shape ({n},)");
    let Ok(a) = o.cast::<PyArray1<f64>>() else {
        let dtype = o.getattr("dtype").and_then(|d| d.str().map(|s| s.to_string())).unwrap_or_else(|_| o.get_type().to_string());
        let shape = o.getattr("shape").map(|s| s.to_string()).unwrap_or_default();
        return Err(value_error(format!("{want}, got {dtype} {shape}")));
    };
    if a.len() != n {
        return Err(value_error(format!("{want}, got shape ({},)", a.len())));
    }
    if !a.is_contiguous() {
        return Err(value_error(format!("{want}, got a non-contiguous view")));
    }
    if !o.getattr("flags")?.getattr("writeable")?.extract::<bool>()? {
        return Err(value_error(format!("{want}, got a read-only one")));
    }
    Ok(a.clone())
}

/// Two switch times closer than this are one instant, s (as the models switch).
const SAME_TIME: f64 = 1e-12;

/// The controller of one stage of a scenario, with its state: the tip PID's integral z, the
/// active pair and every locked joint's hold angle.
#[pyclass(module = "xcheck._native", name = "Controller")]
pub struct Controller {
    robot: Robot,
    law: Law,
    schedule: Vec<(f64, [usize; 2])>,
    next_switch: usize,
    modes: JointModes,
    kin: Kinematics,
    z: Vec2,
    /// The time and tip error e_p of the last call.
    last: Option<(f64, Vec2)>,
    tracking_error: f64,
    stage: String,
}

impl Controller {
    fn initial_modes(&self) -> JointModes {
        JointModes::initial(self.schedule[0].1, &self.robot.initial_q)
    }
}

#[pymethods]
impl Controller {
    /// The controller of `stage` (default: the first) of `scenario`, at t = 0.
    #[new]
    #[pyo3(signature = (scenario, stage=None))]
    fn new(scenario: &PyScenario, stage: Option<String>) -> PyResult<Self> {
        guarded(|| {
            let s = &scenario.inner;
            let stage = stage.unwrap_or_else(|| s.stages[0].name.clone());
            let params = s.stage(&stage).map_err(|e| ScenarioError::new_err(chain(&e)))?;
            let schedule = Schedule::from_stage(params)
                .ok_or_else(|| {
                    value_error(format!(
                        "stage = {stage}: has schedule = \"auto\": plan it first (xcheck.plan) and use its planned_scenario()"
                    ))
                })?
                .switches;
            let robot = Robot::from_scenario(s);
            let n = robot.n;
            let modes = JointModes::initial(schedule[0].1, &robot.initial_q);
            Ok(Self {
                law: Law::from_scenario(s),
                next_switch: 1,
                modes,
                kin: Kinematics::new(n),
                z: Vec2::zeros(),
                last: None,
                tracking_error: f64::NAN,
                schedule,
                robot,
                stage,
            })
        })
    }

    /// The joint torques τ_1 … τ_n (N m), shape (n,), at time `t` (s) for the measured state:
    /// `base` = (x, y, φ) of the base's centre of mass (m, m, rad, world frame), `base_velocity`
    /// = (ẋ, ẏ, φ̇), `q` = relative joint angles θ_1 … θ_n (rad; θ_j is link j's angle to link
    /// j − 1, the base for j = 1), `qdot` = θ̇. Writes into `out` (shape (n,), float64) when
    /// given. Joint damping is not included (each model applies it as a physical element).
    #[pyo3(signature = (t, base, base_velocity, q, qdot, out=None))]
    fn torques<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        base: Bound<'py, PyAny>,
        base_velocity: Bound<'py, PyAny>,
        q: Bound<'py, PyAny>,
        qdot: Bound<'py, PyAny>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.robot.n;
        if !t.is_finite() || t.abs() > TIME_LIMIT {
            let t = space_robot::error::short_number(t);
            return Err(value_error(format!("t = {t}: not a finite number within ±{TIME_LIMIT:e} s")));
        }
        if let Some((t0, _)) = self.last
            && t < t0
        {
            return Err(value_error(format!("t = {t}: before the last call's t = {t0} (reset() starts again)")));
        }
        let (b, v) = (vector("base", &base, 3, STATE_LIMIT)?, vector("base_velocity", &base_velocity, 3, STATE_LIMIT)?);
        let (q, qdot) = (vector("q", &q, n, STATE_LIMIT)?, vector("qdot", &qdot, n, STATE_LIMIT)?);
        let (q, qdot) = (q.as_slice(), qdot.as_slice());
        let out = match out {
            Some(o) => out_array(&o, n)?,
            None => PyArray1::zeros(py, n, false),
        };
        let mut w = out.try_readwrite().map_err(|_| value_error("out: is borrowed elsewhere"))?;
        let tau = w.as_slice_mut().map_err(|_| value_error("out: must be a contiguous float64 array"))?;
        guarded(|| {
            // The integral: ż = e_p held over the step since the last call (explicit Euler, as
            // the Rapier model integrates it).
            if let Some((t0, e_p)) = self.last
                && self.modes.has_active()
            {
                self.z += (t - t0) * e_p;
            }
            while let Some(&(ts, pair)) = self.schedule.get(self.next_switch) {
                if ts > t + SAME_TIME {
                    break;
                }
                self.modes.switch_to(pair, q);
                self.next_switch += 1;
            }
            let m = Measured { base: Vec2::new(b[0], b[1]), phi: b[2], v_base: Vec2::new(v[0], v[1]), omega: v[2], q, qdot };
            let o = self.law.joint_torques(&self.robot, t, &m, self.z, &self.modes, &mut self.kin, tau);
            if let Some(j) = tau.iter().position(|x| !x.is_finite()) {
                tau.fill(0.0);
                return Err(value_error(format!("the torque of joint {} is not finite at this state (t = {t})", j + 1)));
            }
            self.last = Some((t, o.z_dot));
            self.tracking_error = o.tracking_error;
            Ok(())
        })?;
        drop(w);
        Ok(out)
    }

    /// Back to t = 0: integral zero, the stage's first pair active, every other joint locked
    /// at its initial angle.
    fn reset(&mut self) {
        self.modes = self.initial_modes();
        self.next_switch = 1;
        self.z = Vec2::zeros();
        self.last = None;
        self.tracking_error = f64::NAN;
    }

    /// The tip PID's integral z = ∫ e_p dt, m s: (z_x, z_y).
    #[getter]
    fn z(&self) -> (f64, f64) {
        (self.z.x, self.z.y)
    }

    /// The active pair (a, b), 1-based, a < b.
    #[getter]
    fn active(&self) -> (usize, usize) {
        (self.modes.active[0], self.modes.active[1])
    }

    /// Whether each joint 1 … n is locked (held by the PD servo at its hold angle).
    #[getter]
    fn locked(&self) -> Vec<bool> {
        (1..=self.robot.n).map(|j| self.modes.is_locked(j)).collect()
    }

    /// Every joint's hold angle, rad (meaningful for the locked ones).
    #[getter]
    fn theta_lock(&self) -> Vec<f64> {
        self.modes.theta_lock.clone()
    }

    /// |e_p| of the last call, m (NaN before the first).
    #[getter]
    fn tracking_error(&self) -> f64 {
        self.tracking_error
    }

    /// The stage's schedule: (switch time s, (a, b)) pairs.
    #[getter]
    fn schedule(&self) -> Vec<(f64, (usize, usize))> {
        self.schedule.iter().map(|&(t, p)| (t, (p[0], p[1]))).collect()
    }

    /// The stage's name.
    #[getter]
    fn stage(&self) -> String {
        self.stage.clone()
    }

    /// Number of joints n.
    #[getter]
    fn n_joints(&self) -> usize {
        self.robot.n
    }

    /// The initial state of the stage: (base (x, y, φ), q), as every model starts.
    fn initial_state(&self) -> ((f64, f64, f64), Vec<f64>) {
        let b = self.robot.initial_base;
        ((b.x, b.y, self.robot.initial_phi), self.robot.initial_q.clone())
    }

    /// The reference tip position at time t, m.
    fn reference(&self, t: f64) -> (f64, f64) {
        let p = self.law.reference.position(t);
        (p.x, p.y)
    }

    fn __repr__(&self) -> String {
        format!("Controller(stage={:?}, active={}, z=({:e}, {:e}))", self.stage, self.modes.label(), self.z.x, self.z.y)
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Controller>()
}

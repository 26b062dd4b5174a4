//! What the run driver needs of a model: [`OdeModel`], and where a run starts.

use crate::control::{JointModes, Schedule};
use crate::math::{Real, Vec2};
use crate::model::Model;
use crate::run::SimulationError;
use crate::trajectory::Row;

use super::stiffness::{TimeScale, controller_time_scales};
use super::structured_newton::NewtonSystem;

/// A model written as dx/dt = f(t, x; modes), integrable by [`crate::integrate::simulate`].
///
/// The model itself is read-only; every buffer an evaluation needs lives in its
/// [`OdeModel::Workspace`], allocated once per run (and once per thread that builds rows).
pub trait OdeModel: Sync {
    /// Mutable buffers of one right-hand-side evaluation.
    type Workspace: Send;

    /// The shared read-only model (robot, controller, obstacles, scenario).
    fn model(&self) -> &Model;
    /// Length of the state vector.
    fn state_len(&self) -> usize;
    /// The state at rest in the scenario's initial configuration.
    fn initial_state(&self) -> Vec<Real>;
    /// A fresh workspace.
    fn workspace(&self) -> Self::Workspace;
    /// dx/dt at (t, x) with joint modes `modes`. Writes `ws` and `dx`; must not allocate.
    fn rhs(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Self::Workspace, dx: &mut [Real]);
    /// Relative joint angles θ of a state, rad.
    fn joint_angles(&self, x: &[Real]) -> Vec<Real>;
    /// Base CM (m) and base angle φ (rad) of a state.
    fn base_pose(&self, x: &[Real]) -> (Vec2, Real);
    /// Fails with the name of the first state entry that is non-finite or past its blow-up
    /// bound.
    fn check_state(&self, t: Real, x: &[Real]) -> Result<(), SimulationError>;
    /// Human-readable name of state entry `i`, for error messages.
    fn state_name(&self, i: usize) -> String;
    /// The CSV row of a state (through [`Model::sample`]), extra columns appended; a
    /// function of `t`, `x` and `modes` alone (rows are built on other cores during the run).
    fn sample(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Self::Workspace) -> Row;
    /// Names of the model's extra CSV columns, in the order [`OdeModel::sample`] appends them.
    fn extra_columns(&self) -> Vec<String>;
    /// The model's own solver of the stiff methods' Newton systems, O(n) where a Jacobian
    /// matrix costs O(n²) or more (`structured_newton.rs`); default none. BDF and ESDIRK34
    /// use it instead of an LU whenever there is one; the built-in models supply one from
    /// [`super::NEWTON_SYSTEM_FROM_LINKS`] links on.
    fn newton_system(&self) -> Option<Box<dyn NewtonSystem>> {
        None
    }
    /// The model's physical time scales by scenario key, for the message of a run that
    /// diverges or goes over budget; default the controller's (locks, joint damping, tip
    /// PID).
    fn time_scales(&self) -> Vec<TimeScale> {
        controller_time_scales(self.model())
    }
}

/// Where a run starts: time, state and joint modes.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialCondition {
    /// s.
    pub t: Real,
    /// State vector (the model's layout).
    pub x: Vec<Real>,
    /// Active pair and locks in force at `t`.
    pub modes: JointModes,
}

impl InitialCondition {
    /// The scenario's start: the model's initial state, the stage's first pair active.
    pub fn start<M: OdeModel + ?Sized>(m: &M, schedule: &Schedule) -> Self {
        Self { t: 0.0, x: m.initial_state(), modes: JointModes::initial(schedule.switches[0].1, &m.model().robot.initial_q) }
    }
}

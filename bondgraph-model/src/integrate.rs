//! The bond graph as an [`OdeModel`] of the shared run driver ([`engine::integrate`]):
//! its rows carry the pad tip and momenta and one extra column, the largest pad deflection;
//! its blow-up check bounds the pads too.

pub use engine::integrate::{InitialCondition, Method, Tolerances, sci, simulate, simulate_span};
use engine::integrate::{
    LowRankNewton, NEWTON_SYSTEM_FROM_LINKS, NewtonSystem, OdeModel, TimeScale, controller_time_scales, pad_time_scales,
};
use space_robot::control::JointModes;
use space_robot::math::{Real, Vec2};
use space_robot::model::{Model, SampleState};
use space_robot::run::{MAX_EXTENT, MAX_RATE, SimulationError, check_value};
use space_robot::trajectory::Row;

use crate::equations::{BondGraphModel, Workspace, positions};
use crate::state::Layout;

/// Extra CSV column of the bond graph: the largest pad deflection |δ_j| at the sample, m.
pub const PAD_COLUMN: &str = "pad_deflection_max";

/// Pad deflection (m) past which the soft pads no longer stand for joints: a blow-up.
pub const MAX_PAD_DEFLECTION: Real = 0.01;

impl OdeModel for BondGraphModel {
    type Workspace = Workspace;

    fn model(&self) -> &Model {
        &self.model
    }

    fn state_len(&self) -> usize {
        self.layout.len()
    }

    fn initial_state(&self) -> Vec<Real> {
        BondGraphModel::initial_state(self)
    }

    fn workspace(&self) -> Workspace {
        BondGraphModel::workspace(self)
    }

    fn rhs(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace, dx: &mut [Real]) {
        BondGraphModel::rhs(self, t, x, modes, ws, dx);
    }

    fn joint_angles(&self, x: &[Real]) -> Vec<Real> {
        self.layout.joint_angles(x)
    }

    fn base_pose(&self, x: &[Real]) -> (Vec2, Real) {
        (Layout::vec2(x, self.layout.base_position()), x[self.layout.angle(0)])
    }

    /// Body speeds and rates [`MAX_RATE`], angles and positions [`MAX_EXTENT`], pads
    /// [`MAX_PAD_DEFLECTION`].
    fn check_state(&self, t: Real, x: &[Real]) -> Result<(), SimulationError> {
        let (l, robot) = (&self.layout, &self.model.robot);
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
        for (i, &v) in x.iter().enumerate().skip(l.base_position()) {
            check_value(t, || l.name(i), v, MAX_EXTENT)?;
        }
        Ok(())
    }

    fn state_name(&self, i: usize) -> String {
        self.layout.name(i)
    }

    /// The pad tip ([`BondGraphModel::tip`]) and momenta; the rigid kinematics of the base
    /// pose and joint angles for the obstacle columns; the largest pad deflection appended.
    fn sample(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace) -> Row {
        let l = &self.layout;
        // One pass of the flows and positions for both.
        positions(self, x, ws);
        let tip = self.tip_at_positions(x, ws);
        let momentum = self.momentum_at_positions(x, ws);
        let q: Vec<Real> = ws.q.clone();
        let s = SampleState { t, base: Layout::vec2(x, l.base_position()), phi: x[l.angle(0)], q: &q, tip, momentum };
        let mut row = self.model.sample(&s, modes, &mut ws.kin);
        let pad_max = (1..=l.n).map(|j| Layout::vec2(x, l.pad(j)).norm()).fold(0.0, Real::max);
        row.extra.push(pad_max);
        row
    }

    fn extra_columns(&self) -> Vec<String> {
        vec![PAD_COLUMN.to_string()]
    }

    /// From [`NEWTON_SYSTEM_FROM_LINKS`] links: the sparse part by coloured differences, the
    /// controller as a rank-4 update (`newton.rs`).
    fn newton_system(&self) -> Option<Box<dyn NewtonSystem>> {
        (self.layout.n >= NEWTON_SYSTEM_FROM_LINKS).then(|| Box::new(LowRankNewton::new(self.clone())) as Box<dyn NewtonSystem>)
    }

    /// The controller's and the pads'.
    fn time_scales(&self) -> Vec<TimeScale> {
        let mut v = controller_time_scales(&self.model);
        v.extend(pad_time_scales(&self.model));
        v
    }
}

//! The rigid model as an [`OdeModel`] of the shared run driver: the tip in its rows is the
//! rigid forward kinematics, the momenta come from the body velocities; no extra columns.

use engine::integrate::{NEWTON_SYSTEM_FROM_LINKS, NewtonSystem, OdeModel};
use space_robot::control::JointModes;
use space_robot::math::{Real, Vec2};
use space_robot::model::{Model, SampleState};
use space_robot::run::{MAX_EXTENT, MAX_RATE, SimulationError, check_value};
use space_robot::trajectory::Row;

use crate::dynamics::{RigidModel, Workspace};
use crate::newton::RigidNewton;

impl OdeModel for RigidModel {
    type Workspace = Workspace;

    fn model(&self) -> &Model {
        &self.model
    }

    fn state_len(&self) -> usize {
        self.layout.len()
    }

    fn initial_state(&self) -> Vec<Real> {
        RigidModel::initial_state(self)
    }

    fn workspace(&self) -> Workspace {
        RigidModel::workspace(self)
    }

    fn rhs(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace, dx: &mut [Real]) {
        RigidModel::rhs(self, t, x, modes, ws, dx);
    }

    fn joint_angles(&self, x: &[Real]) -> Vec<Real> {
        x[3..3 + self.layout.n].to_vec()
    }

    fn base_pose(&self, x: &[Real]) -> (Vec2, Real) {
        (Vec2::new(x[0], x[1]), x[2])
    }

    /// Coordinates and the PID integral [`MAX_EXTENT`]; joint rates [`MAX_RATE`]; momenta
    /// per unit total mass [`MAX_RATE`] (m/s, and m²/s for L_O).
    fn check_state(&self, t: Real, x: &[Real]) -> Result<(), SimulationError> {
        let l = &self.layout;
        let mass = self.model.robot.total_mass();
        for (i, &v) in x.iter().enumerate() {
            let (value, bound) = if (l.joint_rate(1)..l.momentum()).contains(&i) {
                (v, MAX_RATE)
            } else if (l.momentum()..l.integral()).contains(&i) {
                (v / mass, MAX_RATE)
            } else {
                (v, MAX_EXTENT)
            };
            check_value(t, || l.name(i), value, bound)?;
        }
        Ok(())
    }

    fn state_name(&self, i: usize) -> String {
        self.layout.name(i)
    }

    fn sample(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Workspace) -> Row {
        let momentum = self.momentum(x, ws);
        let tip = ws.kin.tip();
        let n = self.layout.n;
        let s = SampleState { t, base: Vec2::new(x[0], x[1]), phi: x[2], q: &x[3..3 + n], tip, momentum };
        // `momentum` put the kinematics at this pose (`inertias`).
        self.model.sample_posed(&s, modes, &ws.kin)
    }

    fn extra_columns(&self) -> Vec<String> {
        Vec::new()
    }

    /// From [`NEWTON_SYSTEM_FROM_LINKS`] links: the articulated-body solve (`newton.rs`).
    fn newton_system(&self) -> Option<Box<dyn NewtonSystem>> {
        (self.layout.n >= NEWTON_SYSTEM_FROM_LINKS).then(|| Box::new(RigidNewton::new(self.clone())) as Box<dyn NewtonSystem>)
    }
}

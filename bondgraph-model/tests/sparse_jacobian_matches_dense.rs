//! The bond graph's large runs use diffsol's sparse matrices, a sparsity pattern found by a
//! NaN probe and a coloured Jacobian: this guards that they integrate the same trajectory
//! as the dense LU with one Jacobian column per state.

use bondgraph_model::{BondGraphModel, Method, Tolerances};
use space_robot::control::JointModes;
use space_robot::integrate::{self, OdeModel, SPARSE_FROM};
use space_robot::math::{Real, Vec2};
use space_robot::run::{NoProgress, SimulationError};
use space_robot::trajectory::Row;
use space_robot::{Model, Scenario};

/// The bond graph with its Jacobian declared dense: the reference path of the driver.
struct Dense(BondGraphModel);

impl OdeModel for Dense {
    type Workspace = <BondGraphModel as OdeModel>::Workspace;
    fn model(&self) -> &Model {
        self.0.model()
    }
    fn state_len(&self) -> usize {
        OdeModel::state_len(&self.0)
    }
    fn initial_state(&self) -> Vec<Real> {
        OdeModel::initial_state(&self.0)
    }
    fn workspace(&self) -> Self::Workspace {
        OdeModel::workspace(&self.0)
    }
    fn rhs(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Self::Workspace, dx: &mut [Real]) {
        OdeModel::rhs(&self.0, t, x, modes, ws, dx)
    }
    fn joint_angles(&self, x: &[Real]) -> Vec<Real> {
        self.0.joint_angles(x)
    }
    fn base_pose(&self, x: &[Real]) -> (Vec2, Real) {
        self.0.base_pose(x)
    }
    fn check_state(&self, t: Real, x: &[Real]) -> Result<(), SimulationError> {
        self.0.check_state(t, x)
    }
    fn state_name(&self, i: usize) -> String {
        self.0.state_name(i)
    }
    fn sample(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Self::Workspace) -> Row {
        OdeModel::sample(&self.0, t, x, modes, ws)
    }
    fn extra_columns(&self) -> Vec<String> {
        self.0.extra_columns()
    }
}

#[test]
fn sparse_and_dense_lu_give_the_same_run_at_24_links() {
    let mut s = Scenario::paper_links(24).unwrap();
    // 12 s of stage III cross its first switch (9 s): the pattern must hold after it too.
    s.duration = 12.0;
    let stage = s.stage("III").unwrap().clone();
    let bg = BondGraphModel::new(&s);
    assert!(OdeModel::state_len(&bg) >= SPARSE_FROM, "24 links must take the sparse path");
    let method = Method::Bdf(Tolerances::default());
    let sparse = integrate::simulate(&bg, &stage, method, &NoProgress).unwrap();
    let dense = integrate::simulate(&Dense(BondGraphModel::new(&s)), &stage, method, &NoProgress).unwrap();
    let (a, b) = (&sparse.trajectory.rows, &dense.trajectory.rows);
    assert_eq!(a.len(), b.len());
    let worst = a.iter().zip(b).map(|(r, d)| (r.tip - d.tip).norm()).fold(0.0, Real::max);
    // Both runs hold rtol 1e-8, atol 1e-10 on the same equations; they differ only in the
    // Newton matrix's rounding, so their tips agree to about the tolerance times the ~3 m
    // reach (measured: 6e-11 m at 60 s).
    assert!(worst < 1e-8, "sparse and dense runs differ by {worst:e} m");
    // The coloured Jacobian needs fewer right-hand-side calls than one per state.
    assert!(sparse.stats.rhs_evals < dense.stats.rhs_evals, "{} vs {}", sparse.stats.rhs_evals, dense.stats.rhs_evals);
}

//! Both ODE models solve their stiff Newton systems in their own structure (the bond graph
//! a sparse part plus the controller's rank 4, the rigid model an articulated-body pass with
//! an approximate Jacobian): this guards that they integrate the same trajectory as the
//! driver's reference, a dense LU of a Jacobian with one column per state, and with fewer
//! right-hand sides.

use bondgraph_model::{BondGraphModel, Method, Tolerances};
use engine::integrate::{self, OdeModel};
use rigid_model::RigidModel;
use space_robot::control::JointModes;
use space_robot::math::{Real, Vec2};
use space_robot::run::{NoProgress, SimulationError};
use space_robot::trajectory::Row;
use space_robot::{Model, Scenario};

/// A model without its own Newton system: the reference path of the driver.
struct Dense<M>(M);

impl<M: OdeModel> OdeModel for Dense<M> {
    type Workspace = M::Workspace;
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

/// The largest tip distance between the structured and the dense-LU run of `m` over 12 s of
/// stage III at 36 links (crossing its first switch, at 9 s), and their right-hand sides.
fn structured_and_dense<M: OdeModel>(m: impl Fn(&Scenario) -> M) -> (Real, u64, u64) {
    let mut s = Scenario::paper_links(36).unwrap();
    s.duration = 12.0;
    let stage = s.stage("III").unwrap().clone();
    let method = Method::Bdf(Tolerances::default());
    let model = m(&s);
    assert!(model.newton_system().is_some(), "36 links must take the structured path");
    let own = integrate::simulate(&model, &stage, method, &NoProgress).unwrap();
    let dense = integrate::simulate(&Dense(m(&s)), &stage, method, &NoProgress).unwrap();
    let (a, b) = (&own.trajectory.rows, &dense.trajectory.rows);
    assert_eq!(a.len(), b.len());
    let worst = a.iter().zip(b).map(|(r, d)| (r.tip - d.tip).norm()).fold(0.0, Real::max);
    (worst, own.stats.rhs_evals, dense.stats.rhs_evals)
}

#[test]
fn the_bond_graphs_split_newton_gives_the_dense_lus_run() {
    let (worst, own, dense) = structured_and_dense(BondGraphModel::new);
    // The same equations at rtol 1e-8, atol 1e-10, and the same Jacobian up to its forward
    // differences: they differ by the Newton iteration's residuals (measured: 1.9e-10 m).
    assert!(worst < 1e-9, "split and dense runs differ by {worst:e} m");
    assert!(own < dense, "{own} vs {dense} right-hand sides");
}

#[test]
fn the_rigid_models_articulated_newton_gives_the_dense_lus_run() {
    let (worst, own, dense) = structured_and_dense(RigidModel::new);
    // An approximate Jacobian changes the Newton iterates, not what they converge to: the
    // runs differ by the error control's tolerance at the tip (measured: 6.1e-9 m).
    assert!(worst < 1e-7, "articulated and dense runs differ by {worst:e} m");
    assert!(own < dense, "{own} vs {dense} right-hand sides");
}

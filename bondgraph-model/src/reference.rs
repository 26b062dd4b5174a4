//! Reference problems with known answers, shared by tests and benches.

use space_robot::Scenario;
use space_robot::math::Real;
use space_robot::run::SimulationError;

use crate::equations::BondGraphModel;
use crate::integrate::Method;

/// Every joint of the scenario's robot locked at its initial angle, a constant torque `tau`
/// (N m) on joint `joint`, integrated for `t_end` s with `method`. Returns each joint's
/// deflection θ − θ_lock, rad.
///
/// Known answer: the loaded joint settles at τ/K_p, the others at 0. The slow mode's time
/// constant is K_d/K_p (1 s on the paper robot), so after t the loaded joint is within
/// e^(−t K_p/K_d) of its final value.
///
/// ```
/// let s = space_robot::Scenario::paper();
/// let d = bondgraph_model::reference::locked_joint_deflection(&s, 3, 100.0, 8.0, Default::default()).unwrap();
/// assert!((d[2] - 100.0 / 5e4).abs() < 1e-3 * 100.0 / 5e4);
/// ```
pub fn locked_joint_deflection(
    scenario: &Scenario,
    joint: usize,
    tau: Real,
    t_end: Real,
    method: Method,
) -> Result<Vec<Real>, SimulationError> {
    let mut m = BondGraphModel::new(scenario);
    m.disturbance_torque[joint - 1] = tau;
    engine::integrate::locked_joint_deflection(&m, t_end, method)
}

//! Reference problems with known answers, shared by tests.

use engine::integrate::Method;
use space_robot::Scenario;
use space_robot::math::Real;
use space_robot::run::SimulationError;

use crate::dynamics::RigidModel;

/// Every joint of the scenario's robot locked at its initial angle, a constant torque `tau`
/// (N m) on joint `joint`, integrated for `t_end` s with `method`. Returns each joint's
/// deflection θ − θ_lock, rad.
///
/// Known answer: the loaded joint settles at τ/K_p, the others at 0 (the torque is internal,
/// so the free robot only turns until the lock balances it). The slow mode's time constant
/// is K_d/K_p (1 s on the paper robot), so after t the loaded joint is within
/// e^(−t K_p/K_d) of its final value.
///
/// ```
/// let s = space_robot::Scenario::paper();
/// let d = rigid_model::reference::locked_joint_deflection(&s, 3, 100.0, 8.0, Default::default()).unwrap();
/// assert!((d[2] - 100.0 / 5e4).abs() < 1e-3 * 100.0 / 5e4);
/// ```
pub fn locked_joint_deflection(
    scenario: &Scenario,
    joint: usize,
    tau: Real,
    t_end: Real,
    method: Method,
) -> Result<Vec<Real>, SimulationError> {
    let mut m = RigidModel::new(scenario);
    m.disturbance_torque[joint - 1] = tau;
    engine::integrate::locked_joint_deflection(&m, t_end, method)
}

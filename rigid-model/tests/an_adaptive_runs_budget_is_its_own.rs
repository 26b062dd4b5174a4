//! The work budget of an adaptive run (`--limit rhs`) is a setting of that run
//! ([`Tolerances::max_rhs_per_second`]), not of the process: two runs side by side, on two
//! threads, each keep their own.

use engine::integrate::{self, Method, Tolerances};
use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::run::{NoProgress, SimulationError};

#[test]
fn a_starved_run_stops_over_budget_while_a_run_beside_it_finishes() {
    let s = Scenario::paper();
    let stage = s.stage("I").unwrap().clone();
    // Stage I needs about 1e3 evaluations per simulated second with BDF (model.md §9):
    // 10 a second stops it within its first second; the default 2e6 lets it finish.
    let starved = Method::Bdf(Tolerances { max_rhs_per_second: 10, ..Tolerances::default() });
    let (a, b) = std::thread::scope(|sc| {
        let a = sc.spawn(|| integrate::simulate(&RigidModel::new(&s), &stage, starved, &NoProgress));
        let b = sc.spawn(|| integrate::simulate(&RigidModel::new(&s), &stage, Method::default(), &NoProgress));
        (a.join().unwrap(), b.join().unwrap())
    });
    match a {
        Err(SimulationError::OverBudget { per_second, t, .. }) => assert!(per_second == 10 && t < 1.0, "stopped at {t} s"),
        other => panic!("expected over budget, got {:?}", other.map(|o| o.stats)),
    }
    let b = b.expect("the default budget suffices");
    assert_eq!(b.trajectory.rows.len(), 6001);
}

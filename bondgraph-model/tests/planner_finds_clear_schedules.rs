//! Guards the automatic reconfiguration: its schedules are ordinary, collision-free and
//! tracking, also with the obstacles moved; where no pair keeps the arm clear it says when
//! and which obstacle.

use bondgraph_model::planner::{PlanError, plan};
use bondgraph_model::{BondGraphModel, Method, simulate};
use space_robot::Scenario;
use space_robot::run::NoProgress;
use space_robot::summary::RunSummary;

/// The paper-auto scenario with the hexagon's centre moved.
fn with_hexagon_at(center: [f64; 2]) -> Scenario {
    let mut s = Scenario::paper_auto();
    s.obstacles[0].center = center;
    s.validate().unwrap();
    s
}

/// Plans the `auto` stage and runs its schedule; returns the run's summary.
fn plan_and_run(s: &Scenario) -> RunSummary {
    let m = BondGraphModel::new(s);
    let st = s.stage("auto").unwrap();
    let p = plan(&m, "auto", st.strategy().unwrap(), Method::default(), &NoProgress).unwrap();
    // The plan is an ordinary schedule: it validates when pasted back into the scenario.
    let mut pasted = s.clone();
    *pasted.stages.iter_mut().find(|x| x.name == "auto").unwrap() = p.stage();
    pasted.validate().unwrap();
    let out = simulate(&m, &p.stage(), Method::default(), &NoProgress).unwrap();
    let names: Vec<String> = s.obstacles.iter().map(|o| o.name.clone()).collect();
    RunSummary::of(&out.trajectory, &names)
}

fn clearance_of_stage_one(s: &Scenario) -> f64 {
    let m = BondGraphModel::new(s);
    let out = simulate(&m, s.stage("I").unwrap(), Method::default(), &NoProgress).unwrap();
    let names: Vec<String> = s.obstacles.iter().map(|o| o.name.clone()).collect();
    RunSummary::of(&out.trajectory, &names).obstacles[0].min_clearance
}

#[test]
fn the_paper_scenario_gets_a_clear_tracking_schedule() {
    let sum = plan_and_run(&Scenario::paper_auto());
    assert!(sum.tracking_max < 1e-3, "{}", sum.tracking_max);
    for o in &sum.obstacles {
        assert!(o.min_clearance > 0.0, "{}: {}", o.name, o.min_clearance);
    }
}

#[test]
fn moved_obstacles_that_stage_one_hits_are_avoided() {
    for center in [[0.95, 0.72], [1.0, 0.66]] {
        let s = with_hexagon_at(center);
        assert!(clearance_of_stage_one(&s) < 0.0, "{center:?}: stage I must collide for this test to mean anything");
        let sum = plan_and_run(&s);
        assert!(sum.tracking_max < 1e-3, "{center:?}: {}", sum.tracking_max);
        assert!(sum.obstacles.iter().all(|o| o.min_clearance > 0.0), "{center:?}: {:?}", sum.obstacles);
    }
}

#[test]
fn an_obstacle_on_the_arm_is_reported_with_time_and_name() {
    let s = with_hexagon_at([1.4, 0.72]);
    let m = BondGraphModel::new(&s);
    let st = s.stage("auto").unwrap();
    match plan(&m, "auto", st.strategy().unwrap(), Method::default(), &NoProgress) {
        Err(PlanError::NoAdmissiblePair { t, obstacle, best_clearance, .. }) => {
            assert_eq!(t, 0.0);
            assert_eq!(obstacle, "hexagon");
            assert!(best_clearance < 0.0);
        }
        other => panic!("expected no admissible pair, got {other:?}"),
    }
}

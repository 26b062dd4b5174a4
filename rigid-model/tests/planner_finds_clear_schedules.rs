//! Guards the automatic reconfiguration: its schedules are ordinary, collision-free and
//! tracking, also with the obstacles moved; where no pair keeps the arm clear it says when
//! and which obstacle. The look-aheads run on the rigid model (the default of `xcheck plan`)
//! and on the bond graph; every plan is then run on the bond graph.

use bondgraph_model::BondGraphModel;
use engine::integrate::{Method, OdeModel, simulate};
use engine::planner::{FoundBy, PlanError, plan};
use rigid_model::RigidModel;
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

/// Plans the `auto` stage with look-aheads on `planner` and runs its schedule on the bond
/// graph; returns the run's summary.
fn plan_and_run<M: OdeModel + Sync>(s: &Scenario, planner: &M) -> RunSummary {
    let st = s.stage("auto").unwrap();
    let p = plan(planner, "auto", st.strategy().unwrap(), Method::default(), &NoProgress).unwrap();
    // The plan is an ordinary schedule: it validates when pasted back into the scenario.
    let mut pasted = s.clone();
    *pasted.stages.iter_mut().find(|x| x.name == "auto").unwrap() = p.stage();
    pasted.validate().unwrap();
    let out = simulate(&BondGraphModel::new(s), &p.stage(), Method::default(), &NoProgress).unwrap();
    let names: Vec<String> = s.obstacles.iter().map(|o| o.name.clone()).collect();
    RunSummary::of(&out.trajectory, &names)
}

fn clearance_of_stage_one(s: &Scenario) -> f64 {
    let m = BondGraphModel::new(s);
    let out = simulate(&m, s.stage("I").unwrap(), Method::default(), &NoProgress).unwrap();
    let names: Vec<String> = s.obstacles.iter().map(|o| o.name.clone()).collect();
    RunSummary::of(&out.trajectory, &names).obstacles[0].min_clearance
}

fn assert_clear_and_tracking(sum: &RunSummary, what: &str) {
    assert!(sum.tracking_max < 1e-3, "{what}: tracking {}", sum.tracking_max);
    for o in &sum.obstacles {
        assert!(o.min_clearance > 0.0, "{what}: {}: {}", o.name, o.min_clearance);
    }
}

#[test]
fn the_paper_scenario_gets_a_clear_tracking_schedule() {
    let s = Scenario::paper_auto();
    assert_clear_and_tracking(&plan_and_run(&s, &RigidModel::new(&s)), "rigid planner");
    assert_clear_and_tracking(&plan_and_run(&s, &BondGraphModel::new(&s)), "bond-graph planner");
}

#[test]
fn moved_obstacles_that_stage_one_hits_are_avoided() {
    for center in [[0.95, 0.72], [1.0, 0.66]] {
        let s = with_hexagon_at(center);
        assert!(clearance_of_stage_one(&s) < 0.0, "{center:?}: stage I must collide for this test to mean anything");
        assert_clear_and_tracking(&plan_and_run(&s, &RigidModel::new(&s)), &format!("{center:?}, rigid planner"));
        assert_clear_and_tracking(&plan_and_run(&s, &BondGraphModel::new(&s)), &format!("{center:?}, bond-graph planner"));
    }
}

fn expect_no_admissible_pair<M: OdeModel + Sync>(s: &Scenario, m: &M) {
    let st = s.stage("auto").unwrap();
    match plan(m, "auto", st.strategy().unwrap(), Method::default(), &NoProgress) {
        Err(PlanError::NoAdmissiblePair { t, obstacle, best_clearance, least_bad, .. }) => {
            let contacts = &least_bad.contacts;
            assert_eq!(t, 0.0);
            assert_eq!(obstacle, "hexagon");
            assert!(best_clearance < 0.0);
            // The least-bad schedule is still a whole stage, and its contact starts at once.
            assert_eq!(least_bad.found_by, FoundBy::LeastBad);
            assert!(contacts.first().is_some_and(|c| c.obstacle == "hexagon" && c.start == 0.0), "{contacts:?}");
        }
        other => panic!("expected no admissible pair, got {other:?}"),
    }
}

#[test]
fn an_obstacle_on_the_arm_is_reported_with_time_and_name() {
    let s = with_hexagon_at([1.4, 0.72]);
    expect_no_admissible_pair(&s, &RigidModel::new(&s));
    expect_no_admissible_pair(&s, &BondGraphModel::new(&s));
}

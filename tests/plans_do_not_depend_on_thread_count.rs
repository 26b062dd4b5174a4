//! Guards issue 14's planner bullet: the look-aheads of one check run in parallel, yet the
//! plan (schedule, decisions, every candidate's numbers) is the same on 1 thread and on 4,
//! for a greedy plan and for one the search finds.

use engine::integrate::Method;
use engine::planner::{Plan, plan};
use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::run::NoProgress;

fn plan_on(threads: usize, s: &Scenario) -> Plan {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let m = RigidModel::new(s);
    let strategy = s.stage("auto").unwrap().strategy().unwrap();
    let mut p = pool.install(|| plan(&m, "auto", strategy, Method::default(), &NoProgress).unwrap());
    p.wall_time = 0.0;
    p
}

#[test]
fn the_same_plan_on_one_thread_and_on_four() {
    for s in [Scenario::paper_auto(), Scenario::paper_moving()] {
        let one = plan_on(1, &s);
        assert!(one.decisions.iter().all(|d| d.candidates.len() == 15), "every pair judged at every switch");
        assert_eq!(one, plan_on(4, &s), "{}", s.name);
    }
}

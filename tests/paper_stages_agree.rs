//! Guards the product's main claim on the paper scenario (model.md §7–§8): stages I and III
//! agree by every criterion and are audited collision-free with the exact shapes; the
//! automatic schedule is collision-free, tracks, and every model agrees on it.

use bondgraph_model::planner::plan;
use bondgraph_model::{BondGraphModel, Method};
use judge::StageResult;
use judge::{CompareOptions, compare_all};
use space_robot::Scenario;
use space_robot::run::NoProgress;

fn assert_clear(r: &StageResult) {
    for a in r.runs.iter().map(|m| &m.audit) {
        assert!(!a.any_contact, "stage {}: {:?}", r.stage, a.obstacles.iter().map(|o| (&o.name, o.min_clearance)).collect::<Vec<_>>());
        assert!(a.obstacles.iter().all(|o| o.min_clearance > 0.0));
        assert!(a.self_contacts.is_empty());
    }
}

#[test]
fn stages_one_and_three_agree_and_are_clear() {
    let s = Scenario::paper();
    let results = compare_all(&s, Some(&["I".into(), "III".into()]), &CompareOptions::default(), &|_, _, _| {}).unwrap();
    for r in &results {
        assert!(r.agree(), "stage {}: failing {:?}", r.stage, r.failing());
        assert!(r.runs.iter().all(|m| m.summary.tracking_max < 1e-3));
        assert_eq!(r.runs.len(), 3, "rigid, bond graph and Rapier");
        assert_clear(r);
    }
    // Stage I's barrier alarm (12.6–17.1 s at joint 3) is false: the exact shapes stay apart.
    let hex = &results[0].run("rigid").unwrap().audit.obstacles[0];
    assert!(!hex.barrier.false_alarms.is_empty() && hex.barrier.misses.is_empty());
}

#[test]
fn the_automatic_schedule_is_clear_tracks_and_both_models_agree() {
    let s = Scenario::paper_auto();
    let m = BondGraphModel::new(&s);
    let st = s.stage("auto").unwrap();
    let p = plan(&m, "auto", st.strategy().unwrap(), Method::default(), &NoProgress).unwrap();
    assert!(p.schedule.len() >= 2, "the planner reconfigures: {:?}", p.schedule);
    let mut planned = s.clone();
    *planned.stages.iter_mut().find(|x| x.name == "auto").unwrap() = p.stage();
    let r = &compare_all(&planned, Some(&["auto".into()]), &CompareOptions::default(), &|_, _, _| {}).unwrap()[0];
    assert!(r.agree(), "failing {:?}", r.failing());
    assert!(r.runs.iter().all(|m| m.summary.tracking_max < 1e-3));
    assert_clear(r);
}

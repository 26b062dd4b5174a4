//! Criterion benchmarks of the planner (issue 14): one look-ahead of the paper-auto
//! strategy (3 s of the rigid model, judged), and the whole automatic stage planned.

use criterion::{Criterion, criterion_group, criterion_main};
use engine::integrate::{InitialCondition, Method, OdeModel};
use engine::planner::{look_ahead, plan};
use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::control::JointModes;
use space_robot::run::NoProgress;
use std::hint::black_box;

fn one_look_ahead(c: &mut Criterion) {
    let s = Scenario::paper_auto();
    let m = RigidModel::new(&s);
    let strategy = s.stage("auto").unwrap().strategy().unwrap().clone();
    let ic = InitialCondition { t: 0.0, x: m.initial_state(), modes: JointModes::initial([1, 4], &m.model().robot.initial_q) };
    c.bench_function("planner look-ahead (rigid, 3 s)", |b| {
        b.iter(|| look_ahead(&m, &strategy, Method::default(), black_box(&ic), [4, 5]).unwrap())
    });
}

fn whole_plan(c: &mut Criterion) {
    let s = Scenario::paper_auto();
    let m = RigidModel::new(&s);
    let strategy = s.stage("auto").unwrap().strategy().unwrap().clone();
    let mut g = c.benchmark_group("planner");
    g.sample_size(10);
    g.bench_function("paper-auto stage planned (rigid)", |b| {
        b.iter(|| plan(&m, "auto", black_box(&strategy), Method::default(), &NoProgress).unwrap())
    });
    g.finish();
}

criterion_group!(benches, one_look_ahead, whole_plan);
criterion_main!(benches);

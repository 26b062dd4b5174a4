//! Criterion benchmarks: the bond graph's right-hand side, one Rapier step, one exact
//! clearance query, one output row, one finite-difference Jacobian (6 and 48 links), one
//! Newton-system setup and solve of each ODE model (6, 48, 96 links), and a whole 60 s
//! stage-III run per method.

use bondgraph_model::{BondGraphModel, Method, Tolerances, simulate};
use criterion::{Criterion, criterion_group, criterion_main};
use engine::integrate::{LowRankNewton, NewtonSystem, OdeModel};
use rapier_model::{RapierModel, RobotWorld, StepSettings};
use rigid_model::{RigidModel, RigidNewton};
use space_robot::control::JointModes;
use space_robot::math::Real;
use space_robot::robot::Kinematics;
use space_robot::run::NoProgress;
use space_robot::{Model, Scenario};
use std::hint::black_box;

fn rhs(c: &mut Criterion) {
    let m = BondGraphModel::new(&Scenario::paper());
    let x = m.initial_state();
    let modes = JointModes::initial([1, 4], &m.model.robot.initial_q);
    let mut ws = m.workspace();
    let mut dx = vec![0.0; x.len()];
    c.bench_function("bondgraph rhs", |b| b.iter(|| m.rhs(black_box(1.0), black_box(&x), &modes, &mut ws, &mut dx)));
}

fn rapier_step(c: &mut Criterion) {
    let m = Model::new(&Scenario::paper());
    let mut w = RobotWorld::new(&m, 1e-3, 1);
    c.bench_function("rapier step", |b| {
        b.iter(|| {
            w.reset_torques();
            w.add_joint_torque(1, 0.1);
            w.world.step();
        })
    });
}

fn clearance(c: &mut Criterion) {
    let m = Model::new(&Scenario::paper());
    let mut kin = Kinematics::new(m.robot.n);
    kin.update(&m.robot, m.robot.initial_base, m.robot.initial_phi, &m.robot.initial_q);
    c.bench_function("exact clearance, robot vs hexagon", |b| b.iter(|| m.shapes.robot_clearance(black_box(&kin), 0, 0.0)));
}

fn whole_runs(c: &mut Criterion) {
    let s = Scenario::paper();
    let stage = s.stage("III").unwrap().clone();
    let bg = BondGraphModel::new(&s);
    let mut g = c.benchmark_group("60 s stage III");
    g.sample_size(10);
    let tol = Tolerances::default();
    for method in [Method::Bdf(tol), Method::Esdirk34(tol), Method::Tsit45(Tolerances::new(1e-6, 1e-9)), Method::Rk4 { dt: 5e-6 }] {
        g.bench_function(method.label(), |b| b.iter(|| simulate(&bg, &stage, method, &NoProgress).unwrap()));
    }
    let rm = RapierModel::new(&s);
    g.bench_function("rapier dt=1e-3", |b| b.iter(|| rapier_model::simulate(&rm, &stage, StepSettings::default(), &NoProgress).unwrap()));
    g.finish();
}

fn output_row(c: &mut Criterion) {
    let m = BondGraphModel::new(&Scenario::paper());
    let x = m.initial_state();
    let modes = JointModes::initial([1, 4], &m.model.robot.initial_q);
    let mut ws = m.workspace();
    c.bench_function("bondgraph output row (kinematics, pseudo-distances, 2 clearances)", |b| {
        b.iter(|| OdeModel::sample(&m, black_box(1.0), black_box(&x), &modes, &mut ws))
    });
}

/// Every column of ∂f/∂x by forward differences, as the dense path of the BDF driver builds it.
fn jacobian(c: &mut Criterion) {
    for n in [6, 48] {
        let m = BondGraphModel::new(&Scenario::paper_links(n).unwrap());
        let x = m.initial_state();
        let modes = JointModes::initial([1, 3 * n / 6 + 1], &m.model.robot.initial_q);
        let mut ws = m.workspace();
        let len = x.len();
        let (mut f0, mut f1, mut xp, mut jac) = (vec![0.0; len], vec![0.0; len], x.clone(), vec![0.0; len * len]);
        c.bench_function(&format!("bondgraph finite-difference Jacobian, {n} links ({len} columns)"), |b| {
            b.iter(|| {
                m.rhs(1.0, &x, &modes, &mut ws, &mut f0);
                for j in 0..len {
                    let eps = 1.5e-8 * x[j].abs().max(1e-6);
                    xp[j] = x[j] + eps;
                    m.rhs(1.0, &xp, &modes, &mut ws, &mut f1);
                    xp[j] = x[j];
                    for i in 0..len {
                        jac[j * len + i] = (f1[i] - f0[i]) / eps;
                    }
                }
                black_box(&jac);
            })
        });
    }
}

/// What BDF does when it recomputes its Jacobian, with each model's own Newton system:
/// linearise at a state, factorise I − c J̃ (c = 0.05 s, a typical BDF step), solve once.
fn newton_system(c: &mut Criterion) {
    fn bench<S: NewtonSystem>(c: &mut Criterion, name: &str, mut sys: S, x: &[Real], modes: &JointModes) {
        let mut b = vec![1.0; x.len()];
        c.bench_function(name, |bch| {
            bch.iter(|| {
                sys.linearise(1.0, black_box(x), modes);
                assert!(sys.factor(0.05));
                b.fill(1.0);
                assert!(sys.solve(&mut b));
                black_box(&b);
            })
        });
    }
    for n in [6, 48, 96] {
        let s = Scenario::paper_links(n).unwrap();
        let pair = [1, 3 * n / 6 + 1];
        let bg = BondGraphModel::new(&s);
        let (x, modes) = (bg.initial_state(), JointModes::initial(pair, &bg.model.robot.initial_q));
        let name = format!("bondgraph Newton system (split, rank 4), {n} links: linearise, factor, solve");
        bench(c, &name, LowRankNewton::new(bg), &x, &modes);
        let rigid = RigidModel::new(&s);
        let x = rigid.initial_state();
        let name = format!("rigid Newton system (articulated body, rank 2), {n} links: linearise, factor, solve");
        bench(c, &name, RigidNewton::new(rigid), &x, &modes);
    }
}

criterion_group!(benches, rhs, rapier_step, clearance, output_row, jacobian, newton_system, whole_runs);
criterion_main!(benches);

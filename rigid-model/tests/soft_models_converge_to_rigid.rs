//! Guards the cross-check's premise: the soft bond graph approaches the rigid model as the
//! pads stiffen, and Rapier approaches it as its step falls, each at a measured order.

use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::integrate::{Method, simulate};
use space_robot::math::Real;
use space_robot::run::{NoProgress, RunOutput};

/// Stage III's first `duration` s: the start transient and steady tracking.
fn scenario(duration: Real) -> Scenario {
    let mut s = Scenario::paper();
    s.duration = duration;
    s
}

/// Largest tip distance between two runs on the same sample grid, m.
fn tip_difference(a: &RunOutput, b: &RunOutput) -> Real {
    assert_eq!(a.trajectory.rows.len(), b.trajectory.rows.len());
    a.trajectory.rows.iter().zip(&b.trajectory.rows).map(|(x, y)| (x.tip - y.tip).norm()).fold(0.0, Real::max)
}

fn rigid(s: &Scenario) -> RunOutput {
    simulate(&RigidModel::new(s), s.stage("III").unwrap(), Method::default(), &NoProgress).unwrap()
}

#[test]
fn the_bond_graph_approaches_the_rigid_model_as_the_pads_stiffen() {
    let s = scenario(2.0);
    let reference = rigid(&s);
    let errors: Vec<Real> = [5e4, 5e5, 5e6]
        .iter()
        .map(|&k| {
            let mut sk = s.clone();
            // Damping scaled with K: the pads' relaxation time R/K stays the paper's 0.2 s.
            // (With R fixed or ∝ √K the steady part still falls as 1/K, but the start
            // transient falls only as K^-0.6.)
            sk.pads.stiffness = k;
            sk.pads.damping = s.pads.damping * k / s.pads.stiffness;
            let m = bondgraph_model::BondGraphModel::new(&sk);
            tip_difference(&simulate(&m, sk.stage("III").unwrap(), Method::default(), &NoProgress).unwrap(), &reference)
        })
        .collect();
    let orders: Vec<Real> = errors.windows(2).map(|w| (w[0] / w[1]).log10()).collect();
    // Measured tip differences 1.30e-4, 1.30e-5, 1.30e-6 m: order 1.000 in K (the pads
    // deflect by F/K).
    for p in &orders {
        assert!(*p > 0.9 && *p < 1.1, "order in pad stiffness {p} (errors {errors:?})");
    }
}

#[test]
fn rapier_approaches_the_rigid_model_at_first_order_in_its_step() {
    let s = scenario(2.0);
    let reference = rigid(&s);
    let errors: Vec<Real> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&dt| {
            let step = rapier_model::StepSettings { dt, ..Default::default() };
            let out = rapier_model::simulate(&rapier_model::RapierModel::new(&s), s.stage("III").unwrap(), step, &NoProgress).unwrap();
            tip_difference(&out, &reference)
        })
        .collect();
    let orders: Vec<Real> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    // Measured 6.38e-5, 3.19e-5, 1.59e-5 m: order 1.000 (semi-implicit Euler).
    for p in &orders {
        assert!(*p > 0.9 && *p < 1.1, "order in dt {p} (errors {errors:?})");
    }
}

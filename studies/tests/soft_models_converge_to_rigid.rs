//! Guards the cross-check's premise: the soft bond graph approaches the rigid model as the
//! pads stiffen, and Rapier approaches it as its step falls, each at a measured order.

use space_robot::Scenario;

#[test]
fn the_bond_graph_and_rapier_converge_to_the_rigid_model_at_first_order() {
    // Stage III's first 2 s: the start transient and steady tracking.
    let study = studies::convergence::run(&Scenario::paper(), "III", 2.0, &Default::default()).unwrap();
    let e: Vec<f64> = study.pads.iter().map(|p| p.tip_difference).collect();
    // Measured 1.30e-4, 1.30e-5, 1.30e-6 m for K = 5e4, 5e5, 5e6 N/m: order 1.00 in K (the
    // pads deflect by F/K). With the pad damping fixed or ∝ √K instead of ∝ K the steady part
    // still falls as 1/K but the start transient only as K^-0.6.
    assert!((study.pad_order - 1.0).abs() < 0.1, "order in pad stiffness {} (errors {e:?})", study.pad_order);
    assert!(e.windows(2).all(|w| w[1] < w[0] / 5.0), "{e:?}");
    // Measured 6.38e-5, 3.19e-5, 1.59e-5 m for dt = 1, 0.5, 0.25 ms: order 1.00
    // (semi-implicit Euler).
    let r: Vec<f64> = study.rapier.iter().map(|p| p.tip_difference).collect();
    assert!((study.rapier_order - 1.0).abs() < 0.1, "order in dt {} (errors {r:?})", study.rapier_order);
    // The paper's settings sit well inside the 1 mm tolerance, the rigid model below both.
    assert!(e[0] < 1e-3 && r[0] < 1e-3);
}

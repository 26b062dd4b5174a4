//! Guards the seam: a model the harness has never heard of joins a comparison by
//! implementing `Simulator` alone, is judged against the reference with its own
//! tolerances, and a model that departs from the reference is named as the one that does.

use std::sync::Arc;

use engine::integrate::{Method, Tolerances};
use engine::simulator::{AgreementTolerances, Simulator};
use judge::{CompareOptions, compare_stage};
use judge::{ModelSettings, Registry};
use rigid_model::RigidSimulator;
use space_robot::Scenario;
use space_robot::run::{Progress, RunOutput, SimulationError};
use space_robot::scenario::StageParams;

fn short() -> Scenario {
    let mut s = Scenario::paper();
    s.duration = 3.0;
    s.stages.retain(|st| st.name == "I");
    s
}

/// A fourth model: the rigid model whose tip is pushed off by a fixed offset, as a model
/// with a bug would be.
struct Offset {
    by: f64,
}

impl Simulator for Offset {
    fn id(&self) -> String {
        "offset".into()
    }
    fn method(&self) -> String {
        format!("rigid with the tip moved {} m", self.by)
    }
    fn tolerances(&self) -> AgreementTolerances {
        AgreementTolerances { tip: 1e-5, joint_angle_deg: 1e-3, momentum: 1e-9, angular_momentum: 1e-9 }
    }
    fn run(&self, scenario: &Scenario, stage: &StageParams, progress: &dyn Progress) -> Result<RunOutput, SimulationError> {
        let mut out = RigidSimulator::default().run(scenario, stage, progress)?;
        out.trajectory.rows.iter_mut().for_each(|r| r.tip.x += self.by);
        Ok(out)
    }
}

#[test]
fn a_rigid_model_at_another_tolerance_agrees_with_the_reference_at_rigid_tolerances() {
    let s = short();
    let loose = RigidSimulator { method: Method::Bdf(Tolerances::new(1e-6, 1e-8)), id: "rigid-1e-6".into() };
    let models: Vec<Arc<dyn Simulator>> = vec![
        Registry::builtin().build("rigid", &ModelSettings::default()).unwrap(),
        Arc::new(loose),
        Registry::builtin().build("rapier", &ModelSettings::default()).unwrap(),
    ];
    let r = compare_stage(&s, "I", &CompareOptions::with_models(models), &|_, _| {}).unwrap();
    assert!(r.agree(), "{:?}", r.failing());
    let pair = r.pairs.iter().find(|p| p.models == ["rigid".to_string(), "rigid-1e-6".to_string()]).unwrap();
    // Two rigid solutions are held to 10 µm, not the 1 mm that Rapier gets.
    assert_eq!(pair.tip_tolerance, 1e-5);
    let tip = pair.criterion("tip position").unwrap().value.unwrap();
    assert!(tip < 1e-5, "rigid at rtol 1e-6 vs 1e-8: {tip} m");
    let rapier = r.pairs.iter().find(|p| p.models[1] == "rapier" && p.models[0] == "rigid").unwrap();
    assert_eq!(rapier.tip_tolerance, 1e-3);
}

#[test]
fn a_model_that_departs_is_named() {
    let s = short();
    let models: Vec<Arc<dyn Simulator>> =
        vec![Registry::builtin().build("rigid", &ModelSettings::default()).unwrap(), Arc::new(Offset { by: 5e-5 })];
    let r = compare_stage(&s, "I", &CompareOptions::with_models(models), &|_, _| {}).unwrap();
    assert!(!r.agree());
    assert_eq!(r.failing(), vec!["rigid vs offset: tip position".to_string()]);
    let c = &r.pairs[0];
    assert!((c.criterion("tip position").unwrap().value.unwrap() - 5e-5).abs() < 1e-9);
}

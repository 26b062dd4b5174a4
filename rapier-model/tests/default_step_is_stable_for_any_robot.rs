//! Guards the derived default step: Rapier integrates the tip controller's velocity gain
//! explicitly, so a fixed 1 ms step diverges on short arms; the default must not.

use rapier_model::{RapierModel, StepSettings, simulate, stability_limit};
use space_robot::robot::Kinematics;
use space_robot::robot::Robot;
use space_robot::run::{NoProgress, SimulationError};
use space_robot::scenario::{StageSchedule, SwitchParams};
use space_robot::{Model, Scenario};

/// The paper's robot cut into two links of 1.5 m and 3 kg, following a short path from its
/// initial tip, for `duration` s.
fn two_links(duration: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.duration = duration;
    s.links.length = vec![1.5, 1.5];
    s.links.mass = vec![3.0, 3.0];
    s.links.inertia = vec![0.5, 0.5];
    s.links.initial_angles = vec![30.0, -60.0];
    let robot = Robot::from_scenario(&s);
    let mut kin = Kinematics::new(2);
    kin.update(&robot, robot.initial_base, robot.initial_phi, &robot.initial_q);
    let tip = kin.tip();
    s.trajectory.control_points = [(0.0, 0.0), (-0.1, 0.05), (-0.2, -0.05), (-0.25, 0.0)].map(|(dx, dy)| [tip.x + dx, tip.y + dy]).to_vec();
    s.trajectory.travel_time = duration;
    s.stages.truncate(1);
    s.stages[0].schedule = StageSchedule::Given(vec![SwitchParams { time: 0.0, active: [1, 2] }]);
    s.validate().expect("a valid two-link scenario");
    s
}

#[test]
fn the_derived_step_is_below_the_stability_limit_and_1_ms_is_not() {
    let s = two_links(3.0);
    let m = Model::new(&s);
    let limit = stability_limit(&m, &[[1, 2]]);
    // 2 m_eff / K_D with m_eff = 0.84 kg at the initial pose: 0.84 ms, under the old fixed 1 ms.
    assert!(limit < 1e-3 && limit > 5e-4, "{limit}");
    let step = StepSettings::for_stage(&m, &[[1, 2]]);
    assert!(step.dt <= rapier_model::STABILITY_MARGIN * limit, "{} vs {limit}", step.dt);
    let ratio = s.sample_interval / step.dt;
    assert!((ratio - ratio.round()).abs() < 1e-9, "whole steps per sample: {ratio}");
}

#[test]
fn the_derived_step_runs_where_1_ms_diverges() {
    let s = two_links(3.0);
    let rm = RapierModel::new(&s);
    let stage = &s.stages[0];
    let step = StepSettings::for_stage(&rm.model, &[[1, 2]]);
    let out = simulate(&rm, stage, step, &NoProgress).expect("stable at the derived step");
    let last = out.trajectory.rows.last().unwrap();
    // The controller tracks: the tip stays within 5 mm of the reference.
    let worst = out.trajectory.rows.iter().map(|r| (r.tip - r.reference).norm()).fold(0.0, f64::max);
    assert!(worst < 5e-3, "tracking error {worst} m at the derived step");
    assert!((last.t - 3.0).abs() < 1e-9);
    match simulate(&rm, stage, StepSettings { dt: 1e-3, ..StepSettings::default() }, &NoProgress) {
        Err(SimulationError::Diverged { .. }) => {}
        other => panic!("1 ms was expected to diverge on two links: {:?}", other.map(|o| o.trajectory.rows.len())),
    }
}

#[test]
fn a_step_budget_refuses_tiny_steps_up_front() {
    let s = Scenario::paper();
    let rm = RapierModel::new(&s);
    for settings in
        [StepSettings { dt: 1e-9, ..StepSettings::default() }, StepSettings { substeps: 99_999_999_999, ..StepSettings::default() }]
    {
        let t0 = std::time::Instant::now();
        let e = simulate(&rm, &s.stages[0], settings, &NoProgress).unwrap_err().to_string();
        assert!(e.contains("--limit steps="), "{e}");
        assert!(t0.elapsed().as_secs_f64() < 1.0, "refused before any work");
    }
}

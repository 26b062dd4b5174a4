//! Guards the Rapier model: initial poses, locked-joint stiffness, momentum, and the paper's
//! stages (model.md §7, §8).

use rapier_model::{RapierModel, RobotWorld, StepSettings, simulate};
use space_robot::control::JointModes;
use space_robot::intervals::{MERGE_GAP, negative_intervals};
use space_robot::math::Real;
use space_robot::obstacles::pseudo_distance::at_joint;
use space_robot::robot::Kinematics;
use space_robot::run::{NoProgress, RunOutput};
use space_robot::summary::RunSummary;
use space_robot::{Model, Scenario};

#[test]
fn initial_link_poses_equal_the_shared_kinematics() {
    let mut s = Scenario::paper();
    s.base.angle = 17.0; // exercise the root's angle too
    s.base.position = [0.1, -0.2];
    s.trajectory.control_points = vec![[2.0, 1.9], [1.5, 1.0], [2.0, 0.5], [2.2, 0.4]]; // unused here
    let m = Model::new(&s);
    let w = RobotWorld::new(&m, 1e-3, 1);
    let mut kin = Kinematics::new(m.robot.n);
    kin.update(&m.robot, m.robot.initial_base, m.robot.initial_phi, &m.robot.initial_q);
    for k in 0..=m.robot.n {
        let (c, a) = w.body_pose(k);
        let (c0, a0) = kin.body_pose(k);
        assert!((c - c0).norm() < 1e-12, "body {k}: {c:?} vs {c0:?}");
        assert!((a - a0).abs() < 1e-12, "body {k}: angle {a} vs {a0}");
    }
    let st = w.state();
    assert!(st.q.iter().zip(&m.robot.initial_q).all(|(a, b)| (a - b).abs() < 1e-12));
    assert!((st.phi - m.robot.initial_phi).abs() < 1e-12);
}

/// All joints locked by Rapier's implicit springs, a constant 100 N m on joint 3: after 8 s
/// (e^-8 of the 1 s slow mode left) joint 3 deflects τ/K_p within 1 %, the others stay put.
#[test]
fn locked_joint_deflects_tau_over_kp() {
    let m = Model::new(&Scenario::paper());
    let mut w = RobotWorld::new(&m, 1e-3, 1);
    let modes = JointModes::all_locked(&m.robot.initial_q);
    for j in 1..=m.robot.n {
        w.set_lock(j, Some((m.controller.lock.kp, m.controller.lock.kd, modes.theta_lock[j - 1])), 0.0);
    }
    let tau = 100.0;
    for _ in 0..8000 {
        w.reset_torques();
        w.add_joint_torque(3, tau);
        w.world.step();
    }
    let st = w.state();
    let expected = tau / m.controller.lock.kp;
    for j in 1..=6 {
        let d = st.q[j - 1] - m.robot.initial_q[j - 1];
        if j == 3 {
            assert!((d - expected).abs() < 0.01 * expected, "joint 3: {d:e} vs {expected:e}");
        } else {
            assert!(d.abs() < 0.01 * expected, "joint {j} moved {d:e}");
        }
    }
}

fn run(stage: &str) -> (Model, RunOutput) {
    let rm = RapierModel::new(&Scenario::paper());
    let st = rm.model.scenario.stage(stage).unwrap().clone();
    let out = simulate(&rm, &st, StepSettings::default(), &NoProgress).unwrap();
    (rm.model, out)
}

fn summary(m: &Model, out: &RunOutput) -> RunSummary {
    let names: Vec<String> = m.obstacles.iter().map(|o| o.name.clone()).collect();
    RunSummary::of(&out.trajectory, &names)
}

#[test]
fn stage_one_tracks_conserves_momentum_and_enters_the_barrier() {
    let (m, out) = run("I");
    let s = summary(&m, &out);
    assert!(s.tracking_max < 1e-3, "{}", s.tracking_max);
    let (p, l) = (s.max_linear_momentum.unwrap(), s.max_angular_momentum.unwrap());
    eprintln!("rapier stage I: max |P| {p:e}, max |L| {l:e}");
    assert!(p < 1e-3 && l < 1e-3, "|P| {p:e}, |L| {l:e}");
    let mut kin = Kinematics::new(m.robot.n);
    let (t, d): (Vec<Real>, Vec<Real>) = out
        .trajectory
        .rows
        .iter()
        .map(|r| {
            kin.update(&m.robot, r.base, r.phi, &r.q);
            (r.t, at_joint(&kin, 3, &m.obstacles[0], r.t))
        })
        .unzip();
    let iv = negative_intervals(&t, &d, MERGE_GAP);
    assert_eq!(iv.len(), 1, "{iv:?}");
    assert!((iv[0].start - 12.6).abs() < 0.2 && (iv[0].end - 17.1).abs() < 0.2, "{iv:?}");
}

#[test]
fn stage_three_tracks_and_stays_clear_and_stage_two_runs_to_the_end() {
    let (m, out) = run("III");
    let s = summary(&m, &out);
    assert!(s.tracking_max < 1e-3, "{}", s.tracking_max);
    assert!(s.obstacles.iter().all(|o| o.pseudo.is_empty() && o.clearance.is_empty()), "{:?}", s.obstacles);
    let (m, out) = run("II");
    assert_eq!(out.trajectory.rows.len(), 6001);
    assert!(out.trajectory.to_csv().is_ok());
    assert!(summary(&m, &out).tracking_lost_at.is_some());
}

#[test]
fn a_step_that_does_not_divide_the_sample_interval_is_refused() {
    let rm = RapierModel::new(&Scenario::paper());
    let st = rm.model.scenario.stages[0].clone();
    let e = simulate(&rm, &st, StepSettings { dt: 3e-3, ..StepSettings::default() }, &NoProgress).unwrap_err().to_string();
    assert!(e.contains("--dt") && e.contains("0.003"), "{e}");
}

/// The explicit tip controller needs dt < 2 m_eff / K_D ≈ 1.6 ms: at 2 ms the run blows up,
/// and says when and in which variable instead of writing garbage.
#[test]
fn a_step_past_the_stability_limit_is_reported_as_a_blow_up() {
    let rm = RapierModel::new(&Scenario::paper());
    let st = rm.model.scenario.stages[0].clone();
    match simulate(&rm, &st, StepSettings { dt: 2e-3, ..StepSettings::default() }, &NoProgress) {
        Err(space_robot::run::SimulationError::Diverged { t, variable, .. }) => {
            assert!(t > 0.0 && t < 5.0, "t = {t}");
            assert!(variable.starts_with('q') || variable.starts_with("base"), "{variable}");
        }
        other => panic!("expected a blow-up, got {other:?}"),
    }
}

/// Colliders have density 0: the bodies' mass properties are exactly the scenario's.
#[test]
fn mass_properties_are_the_scenarios() {
    let m = Model::new(&Scenario::paper());
    let w = RobotWorld::new(&m, 1e-3, 1);
    for k in 0..=m.robot.n {
        let rb = &w.world.bodies[w.bodies[k]];
        assert_eq!(rb.mass(), m.robot.body_mass(k), "body {k}");
        let inertia = rb.mass_properties().effective_angular_inertia();
        assert!((inertia - m.robot.body_inertia(k)).abs() < 1e-12, "body {k}: {inertia}");
        let (c, _) = w.body_pose(k);
        let com = space_robot::glam_adapter::from_glam(rb.center_of_mass());
        assert!((com - c).norm() < 1e-12, "body {k}: CM at the body origin");
    }
}

#[test]
fn a_moving_obstacle_is_a_kinematic_body_at_its_pose_at_every_step() {
    // The debris of the built-in moving scenario, stepped through Rapier for 29 s at 10 ms (its angle stays below 180°):
    // its collider's body must sit where `Obstacle::pose_at` puts it after every step.
    let s = space_robot::Scenario::paper_moving();
    let m = space_robot::Model::new(&s);
    let i = m.obstacles.iter().position(|o| o.name == "debris").unwrap();
    let mut w = rapier_model::RobotWorld::new(&m, 1e-2, 1);
    assert!(w.obstacle_pose(0).is_none(), "the hexagon is static");
    for k in 0..2900 {
        let t = (k + 1) as f64 * 1e-2;
        w.move_obstacles(&m, t);
        w.world.step();
        let (c, a) = w.obstacle_pose(i).unwrap();
        let want = m.obstacles[i].center_at(t);
        // Rapier stores the pose in f64; 1e-12 m is round-off of the kinematic update.
        assert!((c - want).norm() < 1e-12 && (a - m.obstacles[i].motion.angle_at(t)).abs() < 1e-12, "t = {t}: {c:?} vs {want:?}");
    }
}

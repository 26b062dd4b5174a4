//! Guards the bond-graph model against the paper's results (model.md §8) and its integrators
//! against each other.

use bondgraph_model::{BondGraphModel, Method, Tolerances, simulate};
use space_robot::Scenario;
use space_robot::intervals::Interval;
use space_robot::math::Real;
use space_robot::run::{NoProgress, RunOutput};
use space_robot::summary::{RunSummary, joint_barrier_intervals};

fn run(stage: &str, method: Method) -> (BondGraphModel, RunOutput) {
    let m = BondGraphModel::new(&Scenario::paper());
    let st = m.model.scenario.stage(stage).unwrap().clone();
    let out = simulate(&m, &st, method, &NoProgress).unwrap();
    (m, out)
}

fn summary(m: &BondGraphModel, out: &RunOutput) -> RunSummary {
    RunSummary::for_model(&m.model, &out.trajectory)
}

/// Pseudo-distance d₁ of joint 3 (the tip of link 2) to the hexagon, as the paper monitors it.
fn joint3_intervals(m: &BondGraphModel, out: &RunOutput) -> Vec<Interval> {
    joint_barrier_intervals(&m.model, &out.trajectory, 3, 0)
}

#[test]
fn stage_one_tracks_and_enters_the_hexagon_barrier_from_12_6_to_17_1_s() {
    let (m, out) = run("I", Method::default());
    let s = summary(&m, &out);
    assert_eq!(out.trajectory.rows.len(), 6001);
    assert!(s.tracking_max < 1e-3, "max tracking error {}", s.tracking_max);
    let iv = joint3_intervals(&m, &out);
    assert_eq!(iv.len(), 1, "{iv:?}");
    assert!((iv[0].start - 12.6).abs() < 0.2 && (iv[0].end - 17.1).abs() < 0.2, "{iv:?}");
    assert!(s.obstacles[1].pseudo.is_empty(), "obstacle 2 is never reached in stage I (model.md §8)");
}

#[test]
fn stage_three_tracks_and_stays_clear() {
    let (m, out) = run("III", Method::default());
    let s = summary(&m, &out);
    assert!(s.tracking_max < 1e-3, "max tracking error {}", s.tracking_max);
    for o in &s.obstacles {
        assert!(o.pseudo.is_empty() && o.pseudo_arm.is_empty() && o.clearance.is_empty(), "{o:?}");
        assert!(o.min_clearance > 0.0);
    }
}

#[test]
fn stage_two_runs_to_the_end_and_loses_tracking() {
    let (m, out) = run("II", Method::default());
    let s = summary(&m, &out);
    assert_eq!(out.trajectory.rows.len(), 6001);
    assert!(out.trajectory.to_csv().is_ok(), "no NaN");
    let lost = s.tracking_lost_at.expect("stage II loses tracking");
    assert!(lost > 9.0, "lost at {lost}");
    assert!(s.tracking_max > 0.05, "errors of tens of cm: {}", s.tracking_max);
}

/// Stiff BDF at a tight tolerance and RK4 at a small step solve the same ODE: their tips
/// agree to 1e-5 m over the first 15 s of stage III (one active pair throughout: the start
/// transient, where the locks take hold, and a quarter of the path; RK4 takes 3 million
/// steps there). Measured: 8.9e-11 m (RK4) and 5.8e-9 m (ESDIRK34) over the whole 60 s.
#[test]
fn integrators_agree_on_stage_three() {
    let mut s = Scenario::paper();
    s.duration = 15.0;
    let m = BondGraphModel::new(&s);
    let st = m.model.scenario.stage("III").unwrap().clone();
    let run = |method| simulate(&m, &st, method, &NoProgress).unwrap();
    let (bdf, rk4) = (run(Method::Bdf(Tolerances::new(1e-10, 1e-12))), run(Method::Rk4 { dt: 5e-6 }));
    let esdirk = run(Method::Esdirk34(Tolerances::default()));
    assert_eq!(bdf.trajectory.rows.len(), 1501);
    let diff = |a: &RunOutput, b: &RunOutput| {
        a.trajectory.rows.iter().zip(&b.trajectory.rows).map(|(x, y)| (x.tip - y.tip).norm()).fold(0.0, Real::max)
    };
    let (d_rk4, d_esdirk) = (diff(&bdf, &rk4), diff(&bdf, &esdirk));
    eprintln!("tip difference: BDF–RK4 {d_rk4:e} m, BDF–ESDIRK34 {d_esdirk:e} m");
    assert!(d_rk4 < 1e-5, "BDF vs RK4: {d_rk4:e}");
    assert!(d_esdirk < 1e-5, "BDF vs ESDIRK34: {d_esdirk:e}");
}

#[test]
fn bad_settings_are_refused() {
    let m = BondGraphModel::new(&Scenario::paper());
    let st = m.model.scenario.stages[0].clone();
    let e = simulate(&m, &st, Method::Rk4 { dt: -1.0 }, &NoProgress).unwrap_err().to_string();
    assert!(e.contains("--dt") && e.contains("-1"), "{e}");
    let e = simulate(&m, &st, Method::Bdf(Tolerances::new(0.0, 1e-9)), &NoProgress).unwrap_err().to_string();
    assert!(e.contains("--rtol"), "{e}");
}

#[test]
fn a_blow_up_says_when_and_where() {
    let mut s = Scenario::paper();
    s.tip_pid.kd = -5e5; // destabilising: the controller pumps energy in
    let m = BondGraphModel::new(&s);
    let st = s.stages[0].clone();
    let e = simulate(&m, &st, Method::Rk4 { dt: 5e-6 }, &NoProgress).unwrap_err();
    match e {
        space_robot::run::SimulationError::Diverged { t, variable, .. } => {
            assert!(t > 0.0 && t < 60.0);
            assert!(!variable.is_empty());
        }
        other => panic!("expected a divergence, got {other}"),
    }
}

/// A run cut in two spans, the second continuing from the first's end condition, is the
/// same run (to the integrator's tolerance; BDF restarts at order 1 at the cut).
#[test]
fn a_run_continues_across_spans() {
    use bondgraph_model::{InitialCondition, simulate_span};
    use space_robot::control::Schedule;
    let m = BondGraphModel::new(&Scenario::paper());
    let schedule = Schedule::from_stage(m.model.scenario.stage("III").unwrap()).unwrap();
    let ic = InitialCondition::start(&m, &schedule);
    let method = Method::default();
    let (whole, _) = simulate_span(&m, &ic, &schedule, 30.0, method, &NoProgress).unwrap();
    let (first, mid) = simulate_span(&m, &ic, &schedule, 12.345, method, &NoProgress).unwrap();
    let (second, end) = simulate_span(&m, &mid, &schedule, 30.0, method, &NoProgress).unwrap();
    assert_eq!(end.modes.active, [1, 6]);
    assert_eq!(first.trajectory.rows.len() + second.trajectory.rows.len(), whole.trajectory.rows.len());
    let joined = first.trajectory.rows.iter().chain(&second.trajectory.rows);
    for (a, b) in joined.zip(&whole.trajectory.rows) {
        assert!((a.t - b.t).abs() < 1e-9);
        assert!((a.tip - b.tip).norm() < 1e-7, "t = {}: {:e}", a.t, (a.tip - b.tip).norm());
        assert_eq!(a.active, b.active);
    }
}

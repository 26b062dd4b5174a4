//! Guards the work-precision study: it runs from one call, is deterministic in everything
//! but wall time, and its errors fall as the tolerance tightens, for the bond graph's and
//! the rigid model's integrators alike (each against its own model's reference).

use space_robot::Scenario;
use studies::work_precision::{StudyPlan, run_study};

#[test]
fn the_study_is_reproducible_and_errors_fall_with_tolerance() {
    let mut s = Scenario::paper();
    s.duration = 2.0;
    let plan = StudyPlan::quick("III");
    let a = run_study(&s, &plan, &|_, _| {}).unwrap();
    let b = run_study(&s, &plan, &|_, _| {}).unwrap();
    assert_eq!(a.points.len(), plan.settings.len());
    for (x, y) in a.points.iter().zip(&b.points) {
        assert_eq!(x.method, y.method);
        assert_eq!((x.steps, x.rhs_evals), (y.steps, y.rhs_evals), "{}", x.method);
        assert_eq!(x.max_tip_error, y.max_tip_error, "{}: same input, same output", x.method);
        assert!(x.wall_time > 0.0 && x.real_time_factor > 0.0);
    }
    // The reference and its check (another method family) agree far below every method's error.
    assert!(a.reference_check_difference < 1e-9, "{}", a.reference_check_difference);
    let bdf: Vec<f64> = a.points.iter().filter(|p| p.family == "bdf").map(|p| p.max_tip_error).collect();
    assert!(bdf[1] < bdf[0] / 10.0, "BDF 1e-8 must beat BDF 1e-5 by far: {bdf:?}");
    // The rigid family is judged against the rigid reference, not the bond graph's: the
    // pads' deflection (about 1.8e-4 m) would otherwise floor its error. Rigid BDF and
    // ESDIRK34 at 1e-6 are far below that floor.
    assert!(a.rigid_reference.as_deref().is_some_and(|r| r.starts_with("rigid bdf")), "{:?}", a.rigid_reference);
    let rigid: Vec<&studies::work_precision::StudyPoint> = a.points.iter().filter(|p| p.family.starts_with("rigid")).collect();
    assert_eq!(rigid.len(), 2);
    for p in &rigid {
        assert_eq!(p.against, "rigid_reference");
        assert!(p.max_tip_error > 0.0 && p.max_tip_error < 1e-5, "{}: {:e}", p.method, p.max_tip_error);
    }
    let dir = std::env::temp_dir().join(format!("xcheck-study-{}", std::process::id()));
    let files = a.write(&dir, &space_robot::provenance::Provenance::library(&s)).unwrap();
    assert_eq!(files.len(), 5);
    let csv = std::fs::read_to_string(dir.join("study.csv")).unwrap();
    assert_eq!(csv.lines().count(), plan.settings.len() + 1);
    assert!(!csv.contains("NaN"));
}

//! The harness end to end on a short stage-I run: every model agrees, the outputs are
//! complete and nothing temporary is left; bad input is an error, not a panic.

use std::sync::Arc;

use judge::{CompareError, exit_code};
use judge::{CompareOptions, compare_stage};
use judge::{ModelSettings, Registry};
use report::write_outputs;
use space_robot::{Classify, Scenario};

fn short() -> Scenario {
    let mut s = Scenario::paper();
    s.duration = 2.0;
    s.stages.retain(|st| st.name == "I"); // the later stages switch after 2 s
    s
}

#[test]
fn short_stage_one_agrees_and_writes_everything() {
    let s = short();
    let r = compare_stage(&s, "I", &CompareOptions::default(), &|_, _| {}).unwrap();
    assert!(r.agree(), "failing: {:?}", r.failing());
    assert_eq!(r.runs.len(), 3);
    assert_eq!(r.pairs.len(), 3, "every pair of three models");
    assert!(r.runs.iter().all(|m| m.output.trajectory.rows.len() == 201));
    assert_eq!(exit_code(std::slice::from_ref(&r)), 0);
    let dir = std::env::temp_dir().join(format!("compare-harness-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let files = write_outputs(&dir, &s, std::slice::from_ref(&r)).unwrap();
    for f in [
        "report.json",
        "report.html",
        "I/rigid.csv",
        "I/bondgraph.csv",
        "I/rapier.csv",
        "I/tip_path.svg",
        "I/tip_path.png",
        "I/distances.png",
        "I/joints.svg",
        "I/drift.png",
        "I/animation.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
        assert!(files.contains(&dir.join(f)));
    }
    let leftovers: Vec<_> = walk(&dir).into_iter().filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(".partial")).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(json["agree"], true);
    assert_eq!(json["stages"][0]["reference"], "rigid");
    assert_eq!(json["stages"][0]["pairs"][0]["models"], serde_json::json!(["rigid", "bondgraph"]));
    assert_eq!(json["stages"][0]["pairs"][0]["criteria"][3]["name"], "tip position");
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("<svg") && html.contains("<animate") && !html.contains("FAIL"));
    // The CSV audit of the written file matches the in-memory audit.
    let from_csv = judge::audit::audit_csv(&s, &dir.join("I/bondgraph.csv"), &judge::AuditSettings::default()).unwrap();
    let bg = &r.run("bondgraph").unwrap().audit;
    assert_eq!(from_csv.samples, bg.samples);
    for (a, b) in from_csv.obstacles.iter().zip(&bg.obstacles) {
        assert!((a.min_clearance - b.min_clearance).abs() < 1e-9);
        assert_eq!(a.contacts.len(), b.contacts.len());
    }
    assert_eq!(from_csv.exit_code(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn writing_into_a_file_fails_cleanly() {
    let s = short();
    let r = compare_stage(&s, "I", &CompareOptions::default(), &|_, _| {}).unwrap();
    let file = std::env::temp_dir().join(format!("compare-harness-file-{}", std::process::id()));
    std::fs::write(&file, "not a directory").unwrap();
    let e = write_outputs(&file, &s, std::slice::from_ref(&r)).unwrap_err();
    assert!(matches!(&e, CompareError::Output(o) if o.is_bad_input()), "{e}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a directory");
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn unknown_stage_is_a_scenario_error() {
    let e = compare_stage(&short(), "IV", &CompareOptions::default(), &|_, _| {}).unwrap_err();
    assert!(matches!(e, CompareError::Scenario(_)), "{e}");
}

#[test]
fn bad_step_is_a_simulation_error_naming_the_model() {
    let settings = ModelSettings { step: Some(3e-3), ..Default::default() };
    let models: Vec<Arc<dyn engine::simulator::Simulator>> = Registry::builtin().all(&settings);
    let e = compare_stage(&short(), "I", &CompareOptions::with_models(models), &|_, _| {}).unwrap_err();
    match &e {
        CompareError::Simulation { model, .. } => assert_eq!(model, "rapier"),
        other => panic!("{other}"),
    }
}

fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() { out.extend(walk(&p)) } else { out.push(p) }
    }
    out
}

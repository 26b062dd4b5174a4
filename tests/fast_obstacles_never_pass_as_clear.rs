//! The attack's verdict cases end to end: a plan is clear only when the exact audit of its
//! own run certifies it, and a contact found between samples reaches every printed line,
//! `report.json` and the exit code.

use crate::run_xcheck::output as xcheck;

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("xcheck-fast-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `xcheck scenario --moving` with the debris given `center` and `motion`, not turning.
fn moving_with(dir: &std::path::Path, center: &str, motion: &str) -> std::path::PathBuf {
    let text = String::from_utf8(xcheck(&["scenario", "--moving"]).stdout).unwrap();
    let mut out = String::new();
    let mut in_debris = false;
    for line in text.lines() {
        in_debris |= line == "name = \"debris\"";
        let line = match line {
            l if in_debris && l.starts_with("center = ") => format!("center = {center}"),
            l if in_debris && l.starts_with("motion = ") => format!("motion = {motion}"),
            l if in_debris && l.starts_with("rotation_rate = ") => "rotation_rate = 0.0".to_string(),
            l => l.to_string(),
        };
        in_debris &= !line.is_empty();
        out += &line;
        out.push('\n');
    }
    let file = dir.join("s.toml");
    std::fs::write(&file, out).unwrap();
    file
}

#[test]
fn a_plan_past_a_millisecond_orbit_is_no_clear_plan() {
    let dir = scratch("orbit");
    let s = moving_with(&dir, "[1.73, 0.7]", "{ kind = \"orbit\", center = [1.63, 0.7], period = 1e-3 }");
    let json = dir.join("p.json");
    let out = xcheck(&["plan", "--scenario", s.to_str().unwrap(), "--json", json.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("no clear plan for stage auto") && err.contains("exact audit between samples"), "{err}");
    let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let contacts = doc["plans"][0]["contacts"].as_array().unwrap();
    assert!(contacts.iter().any(|c| c["obstacle"] == "debris" && c["least_clearance"].as_f64().unwrap() < 0.0), "{contacts:?}");
}

#[test]
fn a_contact_between_samples_is_in_every_line_of_compare() {
    let dir = scratch("waypoints");
    let s = moving_with(&dir, "[-10.0, 0.7]", "{ kind = \"waypoints\", times = [0.011, 0.0311], points = [[-10.0, 0.7], [10.0, 0.7]] }");
    let o = dir.join("out");
    let out = xcheck(&[
        "compare",
        "--scenario",
        s.to_str().unwrap(),
        "--stage",
        "I",
        "--models",
        "rigid,bondgraph",
        "--out",
        o.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    let verdict = text.lines().find(|l| l.starts_with("stage I:")).unwrap();
    assert!(verdict.contains("CONTACT in the exact audit (rigid, bondgraph)"), "{verdict}");
    for model in ["rigid ", "bondgraph "] {
        let line = text.lines().find(|l| l.trim_start().starts_with(model)).unwrap();
        let exact = line.rsplit("debris: ").next().unwrap().rsplit(" / ").next().unwrap();
        assert_ne!(exact, "none", "{line}");
    }
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(o.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["agree"], true);
    assert_eq!(report["contact"], true);
    assert_eq!(report["certified_clear"], false);
    assert_eq!(report["exit_code"], 1);
    for run in report["stages"][0]["runs"].as_array().unwrap() {
        let debris = run["summary"]["obstacles"].as_array().unwrap().iter().find(|o| o["name"] == "debris").unwrap();
        assert!(debris["min_clearance"].as_f64().unwrap() < 0.0, "{debris}");
    }
}

//! Guards `--limit` in `compare` and `sweep`: a raised budget lets a scenario beyond the
//! default run (it was refused with "raise it with --limit" even when raised), and a lowered
//! one refuses the built-in scenario as it would refuse the same file.

use std::path::Path;

use crate::run_xcheck::codes_and_text as xcheck;

/// 1 s of the paper's stage I with the hexagon made a 1200-gon of about its size: over the
/// default limit of 1000 vertices.
fn fine_polygon(dir: &Path) -> String {
    let mut s = space_robot::Scenario::paper();
    s.stages.truncate(1);
    s.duration = 1.0;
    let p = s.obstacles[0].polygon.as_mut().expect("the paper's hexagon is a regular polygon");
    p.sides = 1200;
    p.side = 0.001;
    let path = dir.join("fine.toml");
    std::fs::write(&path, s.to_toml_string()).unwrap();
    path.display().to_string()
}

#[test]
fn a_raised_limit_lets_compare_and_sweep_run_beyond_the_default() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let file = fine_polygon(d);
    let out = d.join("c").display().to_string();
    let compare = ["compare", "--scenario", &file, "--models", "rigid,bondgraph", "--out", &out];
    let (code, _, err) = xcheck(&compare);
    assert_eq!(code, 2, "the default limit must refuse 1200 vertices: {err}");
    assert!(err.contains("--limit vertices"), "{err}");
    let raised: Vec<&str> = ["--limit", "vertices=2000"].into_iter().chain(compare).collect();
    let (code, _, err) = xcheck(&raised);
    assert!(code == 0 || code == 1, "compare with --limit vertices=2000 exited {code}: {err}");
    assert!(d.join("c").join("report.json").is_file(), "compare did not run: {err}");

    let sweep =
        "name = \"fine\"\nbase = \"fine.toml\"\nmodels = [\"rigid\", \"bondgraph\"]\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [3000.0]\n";
    std::fs::write(d.join("s.toml"), sweep).unwrap();
    let s = d.join("s.toml").display().to_string();
    let o = d.join("o").display().to_string();
    let (code, _, err) = xcheck(&["--limit", "vertices=2000", "sweep", &s, "--out", &o]);
    assert!(code == 0 || code == 1, "sweep exited {code}: {err}");
    let csv = std::fs::read_to_string(d.join("o").join("summary.csv")).unwrap();
    let row = csv.lines().nth(1).expect("one row");
    assert!(row.contains(",ok,"), "the case did not run within the raised limit: {row}");
}

#[test]
fn a_lowered_limit_refuses_the_builtin_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    // The paper's stages have 6001 samples each.
    let (code, _, err) = xcheck(&["--limit", "samples=1000", "compare", "--stage", "I", "--out", &out.display().to_string()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("built-in scenario") && err.contains("over the limit of 1000"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!out.join("report.json").exists());
    let (code, _, err) = xcheck(&["--limit", "samples=1000", "plan"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("over the limit of 1000"), "{err}");
}

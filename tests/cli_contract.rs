//! Guards the command line's contract: the scenario round-trips, bad input exits 2 with one
//! line naming the problem, and `simulate` writes the CSV columns of model.md §10.

use crate::run_xcheck::output as xcheck;

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("xcheck-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn scenario_round_trips_through_check() {
    let out = xcheck(&["scenario"]);
    assert!(out.status.success());
    let dir = scratch("roundtrip");
    let file = dir.join("s.toml");
    std::fs::write(&file, &out.stdout).unwrap();
    let check = xcheck(&["check", file.to_str().unwrap()]);
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
}

#[test]
fn a_broken_scenario_exits_2_with_one_line() {
    let dir = scratch("broken");
    let file = dir.join("bad.toml");
    let text = String::from_utf8(xcheck(&["scenario"]).stdout).unwrap().replace("mass = 200.0", "mass = -3.0");
    std::fs::write(&file, text).unwrap();
    let out = xcheck(&["check", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("base.mass") && err.contains("-3"), "{err}");
    assert!(!err.contains("panicked") && !err.contains("backtrace"), "{err}");
}

#[test]
fn simulate_writes_the_spec_columns_and_nothing_on_bad_input() {
    let dir = scratch("simulate");
    let csv = dir.join("III.csv");
    let out = xcheck(&["simulate", "--model", "bondgraph", "--stage", "III", "--out", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    let expected = "t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6,tip_x,tip_y,ref_x,ref_y,pseudo_1,pseudo_arm_1,clearance_1,pseudo_2,pseudo_arm_2,clearance_2,active";
    assert!(header.starts_with(expected), "{header}");
    assert_eq!(text.lines().count(), 6002);
    let row_at = |t: &str| text.lines().find(|l| l.starts_with(&format!("{t},"))).unwrap().to_string();
    // model.md §4: a row at a switch time already shows the new pair.
    assert!(row_at("9").contains(",4-6,"), "{}", row_at("9"));
    assert!(row_at("17.5").contains(",1-6,"), "{}", row_at("17.5"));
    assert!(!text.contains("NaN") && !text.contains("inf"));

    let bad = dir.join("never.csv");
    let out = xcheck(&["simulate", "--model", "bondgraph", "--stage", "IV", "--out", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("IV"));
    assert!(!bad.exists());
}

#[test]
fn bondgraph_dot_is_written() {
    let out = xcheck(&["bondgraph", "--dot"]);
    assert!(out.status.success());
    let dot = String::from_utf8(out.stdout).unwrap();
    assert!(dot.starts_with("digraph") && dot.contains("C:pad x_1") && dot.contains("MSe:τ_6"));
}

/// `text` with field `col` of line `line` replaced.
fn with_field(text: &str, line: usize, col: usize, value: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut f: Vec<&str> = lines[line].split(',').collect();
    f[col] = value;
    lines[line] = f.join(",");
    lines.join("\n")
}

#[test]
fn audit_refuses_bad_trajectories_and_writes_nothing() {
    let dir = scratch("audit");
    let good = dir.join("good.csv");
    let out = xcheck(&["simulate", "--model", "bondgraph", "--stage", "I", "--out", good.to_str().unwrap()]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&good).unwrap();
    let cases = [
        ("missing-column", text.replacen("clearance_2,", "", 1)),
        ("nan", with_field(&text, 5, 1, "NaN")),
        ("wrong-n", text.replacen("q6,", "q6,q7,", 1)),
    ];
    for (name, body) in cases {
        let f = dir.join(format!("{name}.csv"));
        std::fs::write(&f, body).unwrap();
        let json = dir.join(format!("{name}.json"));
        let out = xcheck(&["audit", f.to_str().unwrap(), "--json", json.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{name}: {err}");
        assert!(!json.exists(), "{name}: wrote a report for bad input");
    }
    let json = dir.join("good.json");
    let out = xcheck(&["audit", good.to_str().unwrap(), "--json", json.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(json.exists());
}

#[test]
fn compare_refuses_a_bad_scenario_and_writes_nothing() {
    let dir = scratch("compare-bad");
    let file = dir.join("bad.toml");
    let text = String::from_utf8(xcheck(&["scenario"]).stdout).unwrap().replace("active = [1, 4] }]", "active = [1, 1] }]");
    std::fs::write(&file, text).unwrap();
    let out_dir = dir.join("out");
    let out = xcheck(&["compare", "--scenario", file.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("[1, 1]"));
    assert!(!out_dir.exists());
}

#[test]
fn the_moving_example_checks_and_a_plan_without_a_clear_schedule_exits_1_with_its_contact() {
    let dir = scratch("moving");
    let file = dir.join("moving.toml");
    let out = xcheck(&["scenario", "--moving"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("motion = { kind = \"waypoints\""));
    std::fs::write(&file, &text).unwrap();
    assert!(xcheck(&["check", file.to_str().unwrap()]).status.success());
    // The hexagon moved onto the arm at t = 0: no pair is clear from the start.
    let blocked = dir.join("blocked.toml");
    std::fs::write(&blocked, text.replacen("center = [0.90, 0.72]", "center = [1.4, 0.72]", 1)).unwrap();
    for cmd in [vec!["plan", "--scenario"], vec!["compare", "--stage", "auto", "--out", dir.join("out").to_str().unwrap(), "--scenario"]] {
        let out = xcheck(&[cmd.as_slice(), &[blocked.to_str().unwrap()]].concat());
        assert_eq!(out.status.code(), Some(1), "{cmd:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("least-bad schedule") && err.contains("has contact") && err.contains("'hexagon'"), "{err}");
    }
    assert!(!dir.join("out").exists(), "no report without a plan");
}

/// `simulate --out F --json F` would let the JSON replace the trajectory: refused up front.
#[test]
fn simulate_refuses_one_file_for_trajectory_and_json() {
    let d = scratch("same-file");
    let f = d.join("same.x");
    let out = xcheck(&["simulate", "--model", "rigid", "--out", f.to_str().unwrap(), "--json", f.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("the same file"), "{err}");
    assert!(!f.exists(), "something was written");
    std::fs::remove_dir_all(&d).ok();
}

//! What the attack found refused late or under the wrong name is refused up front, naming
//! what is wrong: an output folder ending in `.` or `..`, a scenario key that sets Rapier's
//! step, a column map that reads one file column twice or one of ours twice, a trajectory of
//! one row; and `--with NAME=-` reads standard input as `audit -` does.

use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};

use space_robot::Scenario;

use crate::run_xcheck::codes_and_text;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The paper's stage I cut to `seconds`, in `dir`.
fn short(dir: &Path, seconds: f64) -> std::path::PathBuf {
    let mut sc = Scenario::paper();
    sc.duration = seconds;
    sc.stages.retain(|st| st.name == "I");
    let path = dir.join("short.toml");
    std::fs::write(&path, sc.to_toml_string()).unwrap();
    path
}

#[test]
fn an_output_folder_ending_in_a_dot_is_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let sc = short(dir.path(), 1.0);
    let out = dir.path().join("out");
    let (code, _, err) = codes_and_text(&["compare", "--quiet", "--scenario", s(&sc), "--models", "rigid,rapier", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    std::fs::create_dir(out.join("x")).unwrap();
    for given in [format!("{}/.", s(&out)), format!("{}/x/..", s(&out)), format!("{}/./", s(&out))] {
        let t0 = std::time::Instant::now();
        let (code, _, err) = codes_and_text(&["compare", "--quiet", "--scenario", s(&sc), "--out", &given]);
        assert_eq!(code, 2, "{given}: {err}");
        assert!(err.contains(&given) && err.contains("ending in `.` or `..`"), "{err}");
        assert!(t0.elapsed().as_secs_f64() < 2.0, "refused before the run");
    }
    assert!(out.join("report.json").is_file(), "the old folder is left as it was");
}

#[test]
fn a_tip_gain_that_sets_rapiers_step_is_named_not_a_dt_never_given() {
    let dir = tempfile::tempdir().unwrap();
    for (kd, shown) in [(1e12, "1e12"), (1e9, "1e9")] {
        let mut sc = Scenario::paper();
        sc.tip_pid.kd = kd;
        let path = dir.path().join("stiff.toml");
        std::fs::write(&path, sc.to_toml_string()).unwrap();
        let (code, _, err) = codes_and_text(&["simulate", "--quiet", "--model", "rapier", "--scenario", s(&path), "--out", "-"]);
        assert_eq!(code, 2, "{err}");
        let line = err.lines().find(|l| l.contains("error")).unwrap_or(&err);
        assert!(line.contains(&format!("tip_pid.kd = {shown}:")) && !line.contains("--dt ="), "{err}");
        // The step in a short form, not 0.0000000000023816581915951365.
        assert!(line.contains("default step to 2.38") && !line.contains("0.00000"), "{err}");
    }
}

#[test]
fn rapiers_default_step_over_the_step_budget_names_the_duration_not_a_dt_never_given() {
    let dir = tempfile::tempdir().unwrap();
    let sc = short(dir.path(), 3.0);
    let (code, _, err) =
        codes_and_text(&["--limit", "steps=10", "simulate", "--quiet", "--model", "rapier", "--scenario", s(&sc), "--out", "-"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("duration = 3: at Rapier's default step of 0.001 s (its longest)") && !err.contains("--dt ="), "{err}");
}

#[test]
fn a_column_map_reading_one_column_twice_or_naming_ours_twice_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run.csv");
    std::fs::write(&file, "t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0,0,0,0\n0.01,0,0,0,0,0,0,0,0,0\n").unwrap();
    for (map, both) in [("q1=q2", "both q1 and q2"), ("t=q1", "both t and q1")] {
        let (code, _, err) = codes_and_text(&["audit", "--quiet", s(&file), "--column", map]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(&format!("column map `{map}`")) && err.contains(both), "{err}");
    }
    let (code, _, err) = codes_and_text(&["audit", "--quiet", s(&file), "--column", "q1=q1", "--column", "q1=q3"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--column q1=q3") && err.contains("mapped already"), "{err}");
}

#[test]
fn a_trajectory_of_one_row_is_refused_not_certified() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("one.csv");
    std::fs::write(&file, "t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0,0,0,0\n").unwrap();
    let (code, out, err) = codes_and_text(&["audit", s(&file)]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("one sample only") && !out.contains("certified"), "{err}");
}

#[test]
fn with_a_dash_reads_the_outside_run_from_standard_input() {
    let dir = tempfile::tempdir().unwrap();
    let sc = short(dir.path(), 1.0);
    let rigid = dir.path().join("rigid.csv");
    let (code, _, err) = codes_and_text(&["simulate", "--quiet", "--model", "rigid", "--scenario", s(&sc), "--out", s(&rigid)]);
    assert_eq!(code, 0, "{err}");
    let out = dir.path().join("cmp");
    let args = ["compare", "--quiet", "--scenario", s(&sc), "--models", "rigid", "--with", "me=-", "--out", s(&out)];
    let mut child = Command::new(env!("CARGO_BIN_EXE_xcheck")).args(args).stdin(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(&std::fs::read(&rigid).unwrap()).unwrap();
    let done = child.wait_with_output().unwrap();
    assert_eq!(done.status.code(), Some(0), "{}", String::from_utf8_lossy(&done.stderr));
    assert!(out.join("I").join("me.csv").is_file());
    let (code, _, err) = codes_and_text(&["compare", "--quiet", "--scenario", s(&sc), "--with", "a=-", "--with", "b=-", "--out", s(&out)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("standard input"), "{err}");
}

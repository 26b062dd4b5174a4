//! Guards the bad-input contract for values that used to be blamed on the wrong thing or
//! printed whole: a huge list is cut and counted, a study's length blames its flag, a
//! `--dt` that nothing run takes is refused, and tolerances outside their documented bounds
//! (`RTOL_RANGE`, `ATOL_RANGE`) are refused up front; each exits 2 with one line naming the
//! flag or key and the value.

use std::process::Command;

use space_robot::scenario::PAPER_TOML;

fn xcheck(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_xcheck")).arg("--quiet").args(args).output().expect("xcheck runs");
    (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
}

fn scratch(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("xcheck-flags-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.toml");
    std::fs::write(&file, text).unwrap();
    file.to_str().unwrap().to_string()
}

/// A two-second paper scenario with stage I only: refused runs never get far, and a run that
/// is not refused stays short.
fn short(name: &str) -> String {
    let head = &PAPER_TOML[..PAPER_TOML.find("[[stages]]").unwrap()];
    let text =
        head.replace("duration = 60.0", "duration = 2.0") + "[[stages]]\nname = \"I\"\nschedule = [{ time = 0.0, active = [1, 4] }]\n";
    scratch(name, &text)
}

/// Exit 2, one line, naming every one of `needles` and none of `absent`.
fn refused(case: (Option<i32>, String), needles: &[&str], absent: &[&str]) {
    let (code, err) = case;
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    needles.iter().for_each(|n| assert!(err.contains(n), "no {n:?} in: {err}"));
    absent.iter().for_each(|n| assert!(!err.contains(n), "{n:?} in: {err}"));
}

#[test]
fn a_hundred_thousand_masses_give_a_short_line_that_counts_them() {
    let masses = vec!["1.0"; 100_000].join(", ");
    let text = PAPER_TOML.replacen("mass = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]", &format!("mass = [{masses}]"), 1);
    assert_ne!(text, PAPER_TOML);
    let (code, err) = xcheck(&["check", &scratch("masses", &text)]);
    assert!(err.len() < 400, "{} bytes: {}…", err.len(), &err[..400.min(err.len())]);
    refused((code, err), &["links.mass", "100000 elements", "one per link"], &[]);
}

#[test]
fn a_study_length_blames_its_flag_not_duration() {
    let s = short("study");
    for d in ["0", "0.013", "-1", "NaN", "3.0"] {
        let out = std::env::temp_dir().join(format!("xcheck-flags-{}-bench", std::process::id()));
        let flag = format!("--convergence={d}");
        let case = xcheck(&["bench", "--scenario", &s, "--stage", "I", &flag, "--out", out.to_str().unwrap()]);
        refused(case, &[&format!("--convergence = {d}")], &["duration ="]);
    }
    let out = std::env::temp_dir().join(format!("xcheck-flags-{}-compare", std::process::id()));
    let case = xcheck(&[
        "compare",
        "--scenario",
        &s,
        "--stage",
        "I",
        "--models",
        "rigid,bondgraph",
        "--convergence",
        "0.013",
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(case, &["--convergence = 0.013", "whole number of sample_interval"], &["duration ="]);
}

#[test]
fn a_step_given_to_an_adaptive_integrator_alone_is_refused() {
    let s = short("dt");
    for integrator in ["esdirk34", "bdf", "tsit45"] {
        for model in ["rigid", "bondgraph"] {
            let case = xcheck(&["simulate", "--model", model, "--scenario", &s, "--integrator", integrator, "--dt", "1e-4", "--out", "-"]);
            refused(case, &["--dt = 0.0001", &format!("--integrator {integrator} chooses its own steps")], &[]);
        }
    }
    let out = std::env::temp_dir().join(format!("xcheck-flags-{}-dt-out", std::process::id()));
    let case = xcheck(&["compare", "--scenario", &s, "--models", "rigid,bondgraph", "--dt", "1e-4", "--out", out.to_str().unwrap()]);
    refused(case, &["--dt = 0.0001"], &[]);
}

#[test]
fn tolerances_beyond_their_bounds_are_refused_up_front() {
    let s = short("tolerances");
    for (flag, value, shown) in [
        ("--atol", "1e-300", "1e-300"),
        ("--atol", "1e-16", "1e-16"),
        ("--atol", "0.1", "0.1"),
        ("--rtol", "1e-20", "1e-20"),
        ("--rtol", "0.5", "0.5"),
    ] {
        for model in ["rigid", "bondgraph"] {
            let case = xcheck(&["simulate", "--model", model, "--scenario", &s, flag, value, "--out", "-"]);
            refused(case, &[&format!("{flag} = {shown}"), "must lie in ["], &[]);
        }
    }
    let out = std::env::temp_dir().join(format!("xcheck-flags-{}-tol", std::process::id()));
    refused(xcheck(&["compare", "--scenario", &s, "--atol", "1e-300", "--out", out.to_str().unwrap()]), &["--atol = 1e-300"], &[]);
}

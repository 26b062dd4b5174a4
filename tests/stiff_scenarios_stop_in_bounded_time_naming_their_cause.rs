//! Guards model.md §9's promise that every accepted scenario runs in bounded wall time or
//! stops with a message a user can act on: a scenario far stiffer than the paper's makes an
//! adaptive run stop once it exceeds its budget of right-hand-side evaluations (exit 3,
//! naming `--limit rhs`), and a run that diverges or whose solver fails is blamed on the
//! scenario's fastest time scale by key and value, not on a state entry. The wall bound
//! asserted is only a guard against a hang; the claim is the exit code and the message.

use std::process::Command;
use std::time::{Duration, Instant};

use space_robot::scenario::PAPER_TOML;

/// Generous: the runs below take a few seconds; before the budget they took minutes.
const HANG_GUARD: Duration = Duration::from_secs(60);

/// The paper scenario cut to `duration` s, with `edits` (exact text, replacement) applied,
/// and one stage `sw` switching from 1-4 to 4-6 half-way.
fn scenario(name: &str, duration: f64, edits: &[(&str, &str)]) -> std::path::PathBuf {
    let mut text = PAPER_TOML[..PAPER_TOML.find("[[stages]]").unwrap()].replace("duration = 60.0", &format!("duration = {duration}"));
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    text += &format!(
        "[[stages]]\nname = \"sw\"\nschedule = [{{ time = 0.0, active = [1, 4] }}, {{ time = {}, active = [4, 6] }}]\n",
        duration / 2.0
    );
    let dir = std::env::temp_dir().join(format!("xcheck-stiff-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.toml");
    std::fs::write(&file, text).unwrap();
    file
}

/// Simulates `model` with `integrator` on `file`: exit code and stderr, within the guard.
fn simulate(file: &std::path::Path, model: &str, integrator: &str) -> (Option<i32>, String) {
    simulate_with(file, model, integrator, &[])
}

/// [`simulate`] with more arguments before the command, e.g. `--limit`.
fn simulate_with(file: &std::path::Path, model: &str, integrator: &str, global: &[&str]) -> (Option<i32>, String) {
    let out = file.with_extension("csv");
    let start = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .args(global)
        .args(["--quiet", "simulate", "--model", model, "--integrator", integrator, "--stage", "sw"])
        .arg("--scenario")
        .arg(file)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("xcheck runs");
    assert!(start.elapsed() < HANG_GUARD, "{model} {integrator} took {:?}", start.elapsed());
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    (o.status.code(), err)
}

/// Exit 3 with one line that names every one of `needles`.
fn stops_naming(case: (Option<i32>, String), needles: &[&str]) {
    let (code, err) = case;
    assert_eq!(code, Some(3), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "no {n:?} in: {err}");
    }
}

#[test]
fn tsit45_on_stiff_pads_stops_at_its_budget_naming_the_pads_and_the_limit() {
    // Pads of 1e12 N/m need 8e6 evaluations a simulated second with Tsit45, four times the
    // budget: the run stops within the first half second instead of running for minutes.
    let file = scenario("tsit-pads", 1.0, &[("stiffness = 5.0e4", "stiffness = 1.0e12")]);
    stops_naming(simulate(&file, "bondgraph", "tsit45"), &["--limit rhs", "pads.stiffness = 1e12", "--integrator bdf"]);
}

#[test]
fn tsit45_on_heavily_damped_pads_stops_at_once_naming_the_damping() {
    let file = scenario("tsit-damping", 1.0, &[("damping = 1.0e4", "damping = 1.0e12")]);
    stops_naming(simulate(&file, "bondgraph", "tsit45"), &["--limit rhs", "pads.damping = 1e12"]);
}

#[test]
fn bdf_on_stiff_pads_stops_at_its_budget_naming_the_pads() {
    // BDF follows the undamped 1e6 rad/s pad oscillation: 1e7 evaluations a simulated second.
    // (A lowered budget keeps the test short; the default stops it at about 0.26 s.)
    let file = scenario("bdf-pads", 1.0, &[("stiffness = 5.0e4", "stiffness = 1.0e12")]);
    let case = simulate_with(&file, "bondgraph", "bdf", &["--limit", "rhs=500000"]);
    stops_naming(case, &["--limit rhs=500000", "pads.stiffness = 1e12"]);
}

#[test]
fn locks_of_1e12_fail_at_the_switch_blaming_the_lock_not_a_state_entry() {
    let file = scenario("locks", 0.2, &[("kp = 5.0e4\nkd = 5.0e4", "kp = 1.0e12\nkd = 1.0e12")]);
    for model in ["rigid", "bondgraph"] {
        let case = simulate(&file, model, "bdf");
        assert!(!case.1.contains("θ̇ of joint") && !case.1.contains("of link"), "{model}: {}", case.1);
        stops_naming(case, &["lock.kd = 1e12", "switch to pair 4-6", "try a smaller lock.kd"]);
    }
}

#[test]
fn a_rigid_run_blown_up_by_the_tip_damping_names_tip_pid_kd() {
    for kd in ["1.0e6", "1.0e9"] {
        let file = scenario(&format!("kd{kd}"), 0.2, &[("kd = 2000.0", &format!("kd = {kd}"))]);
        let value = format!("tip_pid.kd = {}", kd.replace(".0", ""));
        stops_naming(simulate(&file, "rigid", "bdf"), &[&value, "try a smaller tip_pid.kd"]);
    }
}

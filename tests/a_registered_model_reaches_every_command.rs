//! One registration makes a model available to every command: a fifth model (the rigid
//! model under another id) registered on a registry handed to `xcheck::run_with` is run by
//! `simulate`, `compare`, `sweep`, `bench --scale` and, since it can plan, `plan`, and is
//! named in the help texts, with no other edit; a sixth, declared to take a fixed step, gets
//! `--dt` as Rapier does, though no command knows its name.

use std::path::Path;
use std::sync::Arc;

use engine::integrate::Method;
use judge::Registry;
use rigid_model::RigidSimulator;
use space_robot::Scenario;

fn registry() -> Registry {
    let mut r = Registry::builtin();
    r.register("twin", "the rigid model under another id", |k| Arc::new(RigidSimulator { method: k.method, id: "twin".into() }));
    let stepping = judge::Capabilities { fixed_step: true, integrator: false };
    r.register_with("stepper", "the rigid model at a fixed RK4 step of --dt", stepping, |k| {
        Arc::new(RigidSimulator { method: Method::Rk4 { dt: k.step.unwrap_or(1e-4) }, id: "stepper".into() })
    });
    r
}

#[test]
fn a_model_declared_to_take_a_fixed_step_gets_dt_as_rapier_does() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let sc = short(dir.path(), false);
    assert_eq!(run(&["simulate", "--model", "stepper", "--dt", "5e-6", "--scenario", &sc, "--out", &d("stepper.csv")]), 0);
    // The same run as the rigid model's RK4 at that step, bit for bit: `--dt` reached it.
    assert_eq!(run(&["simulate", "--model", "rigid", "--integrator", "rk4", "--dt", "5e-6", "--scenario", &sc, "--out", &d("rk4.csv")]), 0);
    assert_eq!(std::fs::read(d("stepper.csv")).unwrap(), std::fs::read(d("rk4.csv")).unwrap());
    assert_eq!(run(&["simulate", "--model", "stepper", "--dt", "4e-6", "--scenario", &sc, "--out", &d("finer.csv")]), 0);
    assert_ne!(std::fs::read(d("stepper.csv")).unwrap(), std::fs::read(d("finer.csv")).unwrap());
    // A model that takes no step refuses it, as before.
    assert_eq!(run(&["simulate", "--model", "rigid", "--dt", "2e-4", "--scenario", &sc, "--out", &d("no.csv")]), 2);
    assert_eq!(run(&["compare", "--scenario", &sc, "--models", "rigid,stepper", "--dt", "5e-6", "--out", &d("cmp")]), 0);
}

fn run(args: &[&str]) -> i32 {
    let mut all = vec!["xcheck", "--quiet"];
    all.extend(args);
    xcheck::run_with(registry(), all)
}

fn short(dir: &Path, auto: bool) -> String {
    let mut s = if auto { Scenario::paper_auto() } else { Scenario::paper() };
    s.duration = 3.0;
    s.stages.retain(|st| if auto { st.is_auto() } else { st.name == "I" });
    let p = dir.join(if auto { "auto.toml" } else { "short.toml" });
    std::fs::write(&p, s.to_toml_string()).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn simulate_compare_plan_sweep_and_bench_run_a_newly_registered_model() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let sc = short(dir.path(), false);
    assert_eq!(run(&["simulate", "--model", "twin", "--scenario", &sc, "--out", &d("twin.csv")]), 0);
    assert_eq!(std::fs::read(d("twin.csv")).unwrap().len() > 1000, true);
    assert_eq!(run(&["compare", "--scenario", &sc, "--models", "rigid,twin", "--out", &d("cmp"), "--json", &d("r.json")]), 0);
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d("r.json")).unwrap()).unwrap();
    assert_eq!(report["stages"][0]["pairs"][0]["models"], serde_json::json!(["rigid", "twin"]));
    let auto = short(dir.path(), true);
    assert_eq!(run(&["plan", "--scenario", &auto, "--planner-model", "twin", "--json", &d("plan.json")]), 0);
    let sweep = format!(
        "name = \"twin\"\nbase = \"{sc}\"\nstages = [\"I\"]\nmodels = [\"rigid\", \"twin\"]\n\n[[vary]]\nkey = \"obstacles.hexagon.center[0]\"\ngrid = {{ from = 0.8, to = 0.9, steps = 2 }}\n"
    );
    std::fs::write(d("sweep.toml"), sweep).unwrap();
    assert_eq!(run(&["sweep", &d("sweep.toml"), "--out", &d("sw")]), 0);
    assert!(std::fs::read_to_string(d("sw/summary.csv")).unwrap().contains("twin"));
    let bench = ["bench", "--scale", "--links", "6", "--models", "twin", "--duration", "0.5", "--repeats", "1", "--out", &d("scale")];
    assert_eq!(run(&bench), 0);
    assert!(std::fs::read_to_string(d("scale/scale.csv")).unwrap().contains("twin"));
}

#[test]
fn the_help_texts_name_every_registered_model() {
    let help = |cmd: &str| {
        let e = match xcheck::cli_command(&registry()).try_get_matches_from(["xcheck", cmd, "--help"]) {
            Err(e) => e.render().to_string(),
            Ok(_) => panic!("--help is an early exit"),
        };
        e
    };
    for cmd in ["simulate", "compare", "plan"] {
        let text = help(cmd);
        assert!(text.contains("twin"), "{cmd} --help: {text}");
        assert!(!text.contains("rapier") || cmd != "plan", "plan --help names only models that can plan: {text}");
    }
}

//! Guards the machine-readable outputs: the committed JSON Schemas in docs/schemas are those
//! the code derives, every JSON output of a real run validates against its schema, carries
//! its provenance, and the scenario in it re-parses to the scenario that was run; `--json -`
//! and `--quiet` leave nothing else on standard output.
//!
//! After changing an output type, refresh the schemas with
//! `XCHECK_WRITE_SCHEMAS=1 cargo test --test json_outputs_match_their_schemas`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

use crate::run_xcheck::output as xcheck;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("xcheck-schemas-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn schema_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/schemas")
}

fn ok(o: &Output) {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
}

/// `text` parsed and validated against docs/schemas/<name>.schema.json; returns the value.
fn validated(name: &str, text: &str) -> Value {
    let schema: Value = serde_json::from_str(&std::fs::read_to_string(schema_dir().join(format!("{name}.schema.json"))).unwrap()).unwrap();
    let value: Value = serde_json::from_str(text).unwrap_or_else(|e| panic!("{name}: not JSON ({e}): {text:.300}"));
    let validator = jsonschema::validator_for(&schema).unwrap_or_else(|e| panic!("{name}: the schema does not compile: {e}"));
    let errors: Vec<String> = validator.iter_errors(&value).map(|e| format!("{} at {}", e, e.instance_path())).take(5).collect();
    assert!(errors.is_empty(), "{name} output does not match its schema: {errors:#?}");
    value
}

/// The provenance of an output: present, complete, and its scenario the one that was run.
fn check_provenance(v: &Value, scenario_file: &Path, args: &[&str]) {
    let p = &v["provenance"];
    assert_eq!(p["tool"], "xcheck");
    assert_eq!(p["build"]["version"], env!("CARGO_PKG_VERSION"));
    for dep in ["rapier2d_f64", "parry2d_f64", "diffsol"] {
        assert!(p["build"]["dependencies"][dep].as_str().is_some_and(|s| s.contains('.')), "{dep}: {p}");
    }
    let toml = p["scenario_toml"].as_str().unwrap();
    let ran = space_robot::Scenario::from_file(scenario_file).unwrap();
    assert_eq!(space_robot::Scenario::from_toml_str(toml).unwrap(), ran, "the scenario in the output is not the one run");
    assert_eq!(p["scenario_sha256"], space_robot::provenance::sha256_hex(toml.as_bytes()));
    let line: Vec<&str> = p["command_line"].as_array().unwrap().iter().map(|a| a.as_str().unwrap()).collect();
    assert_eq!(&line[1..], args, "the command line");
    let time = p["time"].as_str().unwrap();
    assert!(time.len() == 20 && time.ends_with('Z') && &time[10..11] == "T", "not RFC 3339 UTC: {time}");
}

/// The paper scenario cut to `seconds`, with one stage: `III` (locking joints as the paper's
/// stage III starts) or, with `auto`, the automatic stage `auto` of the paper-auto scenario.
fn short(dir: &Path, seconds: &str, auto: bool) -> PathBuf {
    let paper = String::from_utf8(xcheck(if auto { &["scenario", "--auto"] } else { &["scenario"] }).stdout).unwrap();
    assert!(paper.contains("duration = 60.0"), "the paper scenario changed; adapt this test");
    let head = paper[..paper.find("[[stages]]").expect("the paper scenario has stages")]
        .replace("duration = 60.0", &format!("duration = {seconds}"));
    let stage = if auto {
        let from = paper.find("name = \"auto\"").expect("the auto scenario has stage auto");
        format!("[[stages]]\n{}", &paper[from..])
    } else {
        "[[stages]]\nname = \"III\"\nschedule = [{ time = 0.0, active = [1, 4] }]\n".to_string()
    };
    let path = dir.join(if auto { "auto.toml" } else { "short.toml" });
    std::fs::write(&path, head + &stage).unwrap();
    path
}

#[test]
fn committed_schemas_are_the_derived_ones() {
    let dir = schema_dir();
    let files = xcheck::schema_files();
    if std::env::var_os("XCHECK_WRITE_SCHEMAS").is_some() {
        std::fs::create_dir_all(&dir).unwrap();
        for (name, text) in &files {
            std::fs::write(dir.join(name), text).unwrap();
        }
    }
    for (name, text) in &files {
        let committed = std::fs::read_to_string(dir.join(name)).unwrap_or_default();
        assert!(committed == *text, "docs/schemas/{name} is stale: rerun with XCHECK_WRITE_SCHEMAS=1");
    }
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    on_disk.sort();
    let mut derived: Vec<String> = files.into_iter().map(|(n, _)| n).collect();
    derived.sort();
    assert_eq!(on_disk, derived, "docs/schemas holds a schema no output has");
}

#[test]
fn the_validator_rejects_a_wrong_document() {
    // A schema check that cannot fail proves nothing: a summary with a string for a number
    // and a missing provenance must be refused.
    let dir = scratch("wrong");
    let scenario = short(&dir, "1.0", false);
    let out = dir.join("sim.csv");
    let o = xcheck(&[
        "simulate",
        "--model",
        "rigid",
        "--scenario",
        scenario.to_str().unwrap(),
        "--stage",
        "III",
        "--out",
        out.to_str().unwrap(),
        "--json",
        "-",
    ]);
    ok(&o);
    let mut v: Value = serde_json::from_slice(&o.stdout).unwrap();
    v["summary"]["tracking_rms"] = Value::String("small".into());
    let r = std::panic::catch_unwind(|| validated("simulate", &v.to_string()));
    assert!(r.is_err(), "a string for a number passed the schema");
    let mut v: Value = serde_json::from_slice(&o.stdout).unwrap();
    v.as_object_mut().unwrap().remove("provenance");
    assert!(std::panic::catch_unwind(|| validated("simulate", &v.to_string())).is_err(), "a missing provenance passed");
}

#[test]
fn simulate_and_audit_json_validate_and_own_stdout() {
    let dir = scratch("simulate");
    let scenario = short(&dir, "3.0", false);
    let sc = scenario.to_str().unwrap();
    let csv = dir.join("III.csv");
    let args = ["simulate", "--model", "rigid", "--scenario", sc, "--stage", "III", "--out", csv.to_str().unwrap(), "--json", "-"];
    let o = xcheck(&args);
    ok(&o);
    let v = validated("simulate", &String::from_utf8(o.stdout).unwrap());
    check_provenance(&v, &scenario, &args);
    assert_eq!(v["model"], "rigid");
    assert_eq!(v["stage"], "III");
    assert!(v["stats"]["steps"].as_u64().unwrap() > 0);

    let args = ["audit", csv.to_str().unwrap(), "--scenario", sc, "--json", "-"];
    let o = xcheck(&args);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", String::from_utf8_lossy(&o.stderr));
    let v = validated("audit", &String::from_utf8(o.stdout).unwrap());
    check_provenance(&v, &scenario, &args);
    assert_eq!(v["samples"], 301, "3 s at 0.01 s, both ends");

    // --quiet: nothing on stdout; a file target still written.
    let json = dir.join("audit.json");
    let o = xcheck(&["--quiet", "audit", csv.to_str().unwrap(), "--scenario", sc, "--json", json.to_str().unwrap()]);
    assert!(o.stdout.is_empty(), "{}", String::from_utf8_lossy(&o.stdout));
    validated("audit", &std::fs::read_to_string(&json).unwrap());

    // Both the CSV and the JSON on stdout cannot be told apart: refused up front.
    let o = xcheck(&["simulate", "--model", "rigid", "--scenario", sc, "--stage", "III", "--out", "-", "--json", "-"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
}

#[test]
fn a_failed_plan_still_writes_its_least_bad_schedule() {
    // The hexagon moved onto the arm: no pair is clear at t = 0, so no schedule is.
    let dir = scratch("failed-plan");
    let mut s = space_robot::Scenario::paper_auto();
    s.obstacles[0].center = [1.4, 0.72];
    let scenario = dir.join("blocked.toml");
    std::fs::write(&scenario, s.to_toml_string()).unwrap();
    let sc = scenario.to_str().unwrap();
    let out = dir.join("plans.json");
    let args = ["--quiet", "plan", "--scenario", sc, "--json", out.to_str().unwrap()];
    let o = xcheck(&args);
    assert_eq!(o.status.code(), Some(1), "no clear plan is a negative finding: {}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no clear plan for stage auto"));
    let v = validated("plans", &std::fs::read_to_string(&out).unwrap());
    check_provenance(&v, &scenario, &args);
    let plan = &v["plans"][0];
    assert_eq!(plan["found_by"], "least-bad");
    let contacts = plan["contacts"].as_array().unwrap();
    assert!(contacts.first().is_some_and(|c| c["obstacle"] == "hexagon" && c["start"] == 0.0), "{contacts:?}");
}

#[test]
fn plan_and_compare_json_validate() {
    let dir = scratch("compare");
    let scenario = short(&dir, "2.0", true);
    let sc = scenario.to_str().unwrap();
    let args = ["plan", "--scenario", sc, "--json", "-"];
    let o = xcheck(&args);
    ok(&o);
    let v = validated("plans", &String::from_utf8(o.stdout).unwrap());
    check_provenance(&v, &scenario, &args);
    assert!(!v["plans"].as_array().unwrap().is_empty());

    let out = dir.join("out");
    let args =
        ["compare", "--scenario", sc, "--stage", "auto", "--models", "rigid,bondgraph", "--out", out.to_str().unwrap(), "--json", "-"];
    let o = xcheck(&args);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    let v = validated("report", &stdout);
    check_provenance(&v, &scenario, &args);
    // The file in the folder is the same document (same provenance, same time).
    assert_eq!(std::fs::read_to_string(out.join("report.json")).unwrap(), stdout);
    let plans = validated("plans", &std::fs::read_to_string(out.join("plans.json")).unwrap());
    check_provenance(&plans, &scenario, &args);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let sha = v["provenance"]["scenario_sha256"].as_str().unwrap();
    assert!(html.contains("Provenance") && html.contains(sha), "the page shows no provenance");
}

#[test]
fn bench_studies_validate() {
    let dir = scratch("bench");
    let scenario = short(&dir, "1.0", false);
    let sc = scenario.to_str().unwrap();
    let out = dir.join("wp");
    let args = ["--quiet", "bench", "--scenario", sc, "--quick", "--repeats", "1", "--out", out.to_str().unwrap()];
    let o = xcheck(&args);
    ok(&o);
    assert!(o.stdout.is_empty(), "--quiet printed: {}", String::from_utf8_lossy(&o.stdout));
    let v = validated("bench-study", &std::fs::read_to_string(out.join("study.json")).unwrap());
    check_provenance(&v, &scenario, &args);

    let out = dir.join("conv");
    let args = ["bench", "--scenario", sc, "--convergence", "0.2", "--out", out.to_str().unwrap()];
    let o = xcheck(&args);
    ok(&o);
    let v = validated("convergence", &std::fs::read_to_string(out.join("convergence.json")).unwrap());
    check_provenance(&v, &scenario, &args);
}

#[test]
fn source_date_epoch_pins_the_time() {
    let dir = scratch("epoch");
    let scenario = short(&dir, "0.5", false);
    let csv = dir.join("III.csv");
    let run = || {
        Command::new(env!("CARGO_BIN_EXE_xcheck"))
            .env("SOURCE_DATE_EPOCH", "951782400")
            .args(["simulate", "--model", "rigid", "--scenario", scenario.to_str().unwrap(), "--stage", "III"])
            .args(["--out", csv.to_str().unwrap(), "--json", "-"])
            .output()
            .unwrap()
    };
    let (a, b) = (run(), run());
    ok(&a);
    let va: Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(va["provenance"]["time"], "2000-02-29T00:00:00Z");
    // Wall times differ between runs; everything else, provenance included, is the same.
    let strip = |o: &Output| {
        let mut v: Value = serde_json::from_slice(&o.stdout).unwrap();
        v["stats"]["wall_time"] = Value::Null;
        v["stats"]["output_time"] = Value::Null;
        v
    };
    assert_eq!(strip(&a), strip(&b));
}

//! Guards a campaign folder's JSON like every other output: `sweep.json`, `cases/*.json` and
//! `summary.json` validate against docs/schemas and carry the provenance of the build and
//! the base scenario; a folder of another build is refused for resume and merge; `--quiet`
//! draws nothing, not even the progress bar on a terminal.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use crate::run_xcheck::codes_and_text as xcheck;

/// `path` parsed and validated against docs/schemas/<name>.schema.json.
fn validated(name: &str, path: &Path) -> Value {
    let schema_path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("docs/schemas/{name}.schema.json"));
    let schema: Value = serde_json::from_str(&std::fs::read_to_string(schema_path).unwrap()).unwrap();
    let value: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap_or_else(|e| panic!("{name}: the schema does not compile: {e}"));
    let errors: Vec<String> = validator.iter_errors(&value).map(|e| format!("{e} at {}", e.instance_path())).take(5).collect();
    assert!(errors.is_empty(), "{} does not match {name}.schema.json: {errors:#?}", path.display());
    value
}

/// A folder with `base.toml` (1 s of the paper's stage I) and a two-case sweep `s.toml`.
fn campaign() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let mut base = space_robot::Scenario::paper();
    base.stages.truncate(1);
    base.duration = 1.0;
    std::fs::write(dir.path().join("base.toml"), base.to_toml_string()).unwrap();
    let sweep = "name = \"prov\"\nbase = \"base.toml\"\nmodels = [\"rigid\", \"bondgraph\"]\nsamples = 2\n[[vary]]\nkey = \"tip_pid.kp\"\nnormal = { mean = 3000.0, sd = 100.0 }\n";
    let file = dir.path().join("s.toml");
    std::fs::write(&file, sweep).unwrap();
    (dir, file)
}

fn check_provenance(v: &Value, base: &Path) {
    let p = &v["provenance"];
    assert_eq!(p["tool"], "xcheck");
    assert_eq!(p["build"]["version"], env!("CARGO_PKG_VERSION"));
    let toml = p["scenario_toml"].as_str().expect("the base scenario");
    assert_eq!(space_robot::Scenario::from_toml_str(toml).unwrap(), space_robot::Scenario::from_file(base).unwrap());
    assert!(p["command_line"].as_array().unwrap().iter().any(|a| a == "sweep"), "{p}");
}

#[test]
fn sweep_json_outputs_validate_and_carry_provenance() {
    let (dir, file) = campaign();
    let out = dir.path().join("o");
    let (code, _, err) = xcheck(&["sweep", &file.display().to_string(), "--out", &out.display().to_string()]);
    assert!(code == 0 || code == 1, "{err}");
    let base = dir.path().join("base.toml");
    check_provenance(&validated("sweep", &out.join("sweep.json")), &base);
    check_provenance(&validated("sweep-summary", &out.join("summary.json")), &base);
    let cases: Vec<PathBuf> = out.join("cases").read_dir().unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(cases.len(), 2);
    for c in &cases {
        check_provenance(&validated("sweep-case", c), &base);
    }
}

/// Rewrites the build's commit in a folder's JSON file, as another build would have written it.
fn as_other_build(path: &Path) {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["provenance"]["build"]["commit"] = Value::String("0123456789abcdef0123456789abcdef01234567".into());
    std::fs::write(path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
}

#[test]
fn resume_and_merge_refuse_a_folder_or_a_row_of_another_build() {
    let (dir, file) = campaign();
    let (f, d) = (file.display().to_string(), dir.path());
    let p = |n: &str| d.join(n).display().to_string();
    let (code, _, err) = xcheck(&["sweep", &f, "--out", &p("a"), "--shard", "0/2"]);
    assert!(code <= 1, "{err}");
    let (code, _, err) = xcheck(&["sweep", &f, "--out", &p("b"), "--shard", "1/2"]);
    assert!(code <= 1, "{err}");
    // A row of another build slipped into folder b.
    let row = d.join("b").join("cases").read_dir().unwrap().next().unwrap().unwrap().path();
    as_other_build(&row);
    let (code, _, err) = xcheck(&["sweep", "merge", &p("a"), &p("b"), "--out", &p("m")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("written by xcheck") && err.contains("commit 0123456789abcdef") && err.contains("two builds"), "{err}");
    // The whole folder a of another build: resuming it is refused before any case runs.
    as_other_build(&d.join("a").join("sweep.json"));
    let (code, _, err) = xcheck(&["sweep", &f, "--out", &p("a")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("sweep.json") && err.contains("written by xcheck") && err.contains("two builds"), "{err}");
    assert_eq!(d.join("a").join("cases").read_dir().unwrap().count(), 1, "a case ran in a folder of another build");
    let (code, _, err) = xcheck(&["sweep", "merge", &p("a"), "--out", &p("m2")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("two builds"), "{err}");
}

/// `--quiet` draws nothing on a terminal either: run under `script`, which gives the command
/// a pseudo-terminal and copies everything it draws there.
#[test]
fn quiet_sweep_draws_no_progress_on_a_terminal() {
    let (dir, file) = campaign();
    let run = |quiet: bool, out: &str| {
        let cmd = format!(
            "{} {} sweep {} --out {}",
            env!("CARGO_BIN_EXE_xcheck"),
            if quiet { "--quiet" } else { "" },
            file.display(),
            dir.path().join(out).display()
        );
        let o = Command::new("script").args(["-qec", &cmd, "/dev/null"]).output().expect("script (util-linux) runs");
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let loud = run(false, "loud");
    assert!(loud.contains("cases"), "the terminal showed nothing without --quiet: {loud:?}");
    let quiet = run(true, "quiet");
    assert!(quiet.trim().is_empty(), "--quiet drew on the terminal: {quiet:?}");
}

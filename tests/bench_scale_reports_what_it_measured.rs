//! Guards `xcheck bench --scale`, the scaling study: one CSV row per (n, model), finite and
//! small integration errors, each against its own model's tight run, the exponent in
//! scale.md the one the CSV's times give, every output written (the JSON valid against its
//! schema), everything but the times deterministic, and bad flags refused (exit 2, one line
//! naming the flag and the value) before anything runs.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::run_xcheck::output as xcheck;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("xcheck-scale-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A quick study (2 s of stage III, two sizes, the two ODE models, one run each) into `out`.
fn study(out: &Path) -> Output {
    let o = xcheck(&[
        "--quiet",
        "bench",
        "--scale",
        "--links",
        "6,12",
        "--models",
        "rigid,bondgraph",
        "--repeats",
        "1",
        "--duration",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    assert!(o.stdout.is_empty(), "--quiet printed {}", String::from_utf8_lossy(&o.stdout));
    o
}

/// The CSV's rows as column name → value maps.
fn rows(csv: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines.map(|l| header.iter().map(|h| h.to_string()).zip(l.split(',').map(String::from)).collect()).collect()
}

/// Least-squares slope of log y on log x, computed here independently of the library.
fn slope(pts: &[(f64, f64)]) -> f64 {
    let k = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0.ln(), b + p.1.ln()));
    let (sxx, sxy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0.ln().powi(2), b + p.0.ln() * p.1.ln()));
    (k * sxy - sx * sy) / (k * sxx - sx * sx)
}

#[test]
fn the_study_reports_one_row_per_size_and_model_and_its_fit() {
    let out = scratch("ok");
    study(&out);
    for f in ["scale.csv", "scale.md", "scale.json", "scale.png", "scale.svg"] {
        assert!(out.join(f).metadata().is_ok_and(|m| m.len() > 0), "{f} missing or empty");
    }
    let csv = std::fs::read_to_string(out.join("scale.csv")).unwrap();
    let rows = rows(&csv);
    let keys: Vec<(String, String)> = rows.iter().map(|r| (r["n"].clone(), r["model"].clone())).collect();
    let want: Vec<(String, String)> = [("6", "rigid"), ("6", "bondgraph"), ("12", "rigid"), ("12", "bondgraph")]
        .iter()
        .map(|(n, m)| (n.to_string(), m.to_string()))
        .collect();
    assert_eq!(keys, want, "one row per (n, model)");
    for r in &rows {
        let e: f64 = r["error_m"].parse().unwrap();
        assert!(e.is_finite() && e > 0.0 && e < 1e-5, "{r:?}");
        assert!(r["reference"].starts_with(&format!("{} bdf rtol=1e-12", r["model"])), "an ODE model against its own tight run: {r:?}");
        let t: f64 = r["time_s"].parse().unwrap();
        let per: f64 = r["time_per_simulated_s"].parse().unwrap();
        assert!(t > 0.0 && (per - t / 2.0).abs() <= 1e-12 * t, "{r:?}");
    }
    let md = std::fs::read_to_string(out.join("scale.md")).unwrap();
    for model in ["rigid", "bondgraph"] {
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r["model"] == model)
            .map(|r| (r["n"].parse().unwrap(), r["time_per_simulated_s"].parse().unwrap()))
            .collect();
        let line = md.lines().find(|l| l.starts_with(&format!("| {model} |"))).unwrap_or_else(|| panic!("no fit row for {model}:\n{md}"));
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        assert_eq!(cells[2], format!("{:.2}", slope(&pts)), "{line}");
        assert_eq!((cells[3], cells[4]), ("6, 12", "—"), "no size of 24 links or more: {line}");
    }
    // scale.json: valid against its committed schema, with the provenance of the base scenario.
    let schema: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/schemas/scale.schema.json")).unwrap(),
    )
    .unwrap();
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("scale.json")).unwrap()).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    let errors: Vec<String> = validator.iter_errors(&doc).map(|e| e.to_string()).take(5).collect();
    assert!(errors.is_empty(), "{errors:#?}");
    assert_eq!(doc["provenance"]["scenario_name"], "paper");
    assert_eq!(doc["points"].as_array().unwrap().len(), 4);
    // Everything but the two time columns is the same on a second run.
    let again = scratch("again");
    study(&again);
    let strip = |csv: &str| -> Vec<Vec<String>> {
        csv.lines().map(|l| l.split(',').enumerate().filter(|(i, _)| *i != 3 && *i != 4).map(|(_, c)| c.to_string()).collect()).collect()
    };
    assert_eq!(strip(&csv), strip(&std::fs::read_to_string(again.join("scale.csv")).unwrap()));
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&again).ok();
}

#[test]
fn bad_flags_exit_2_naming_the_flag_before_any_run() {
    let out = scratch("bad");
    let o = out.to_str().unwrap();
    for (args, flag, value) in [
        (vec!["--links", "6,7"], "--links", "7"),
        (vec!["--links", "0"], "--links", "0"),
        (vec!["--links", "6,6"], "--links", "6"),
        (vec!["--links", "600"], "--links", "600"),
        (vec!["--models", "rigid,mujoco"], "--models", "mujoco"),
        (vec!["--rtol", "NaN"], "--rtol", "NaN"),
        (vec!["--atol", "inf"], "--atol", "inf"),
        (vec!["--duration", "0"], "--duration", "0"),
        (vec!["--repeats", "0"], "--repeats", "0"),
        (vec!["--stage", "IV"], "--stage", "IV"),
    ] {
        let mut all = vec!["bench", "--scale", "--out", o];
        all.extend(&args);
        let r = xcheck(&all);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(flag) && err.contains(value), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}: something was written before the refusal");
    }
    // A study flag without --scale, and an empty list: clap's usage errors.
    assert_eq!(xcheck(&["bench", "--links", "6", "--out", o]).status.code(), Some(2));
    assert_eq!(xcheck(&["bench", "--scale", "--links", "", "--out", o]).status.code(), Some(2));
    assert!(!out.exists());
}

//! Guards the sweep's varied keys: two spellings of one value (spaces or a sign in an index,
//! an obstacle by name or by position) or a key inside another are refused with exit 2 naming
//! both; an accepted key is recorded in its one spelling, the one that was simulated.

use std::path::Path;

use crate::run_xcheck::codes_and_text as xcheck;

/// A scratch folder holding `base.toml`: the paper's stage I for 1 s.
fn folder_with_short_base() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let mut base = space_robot::Scenario::paper();
    base.stages.truncate(1);
    base.duration = 1.0;
    std::fs::write(dir.path().join("base.toml"), base.to_toml_string()).unwrap();
    dir
}

fn sweep_of(dir: &Path, name: &str, keys: &[(&str, &str)]) -> String {
    let mut text = format!("name = \"{name}\"\nbase = \"base.toml\"\nmodels = [\"rigid\", \"bondgraph\"]\n");
    for (key, values) in keys {
        text.push_str(&format!("[[vary]]\nkey = \"{key}\"\nvalues = {values}\n"));
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn two_spellings_of_one_value_are_refused_naming_both() {
    let dir = folder_with_short_base();
    let d = dir.path();
    for (a, b) in [
        ("links.mass[1]", "links.mass[ 1 ]"),
        ("links.mass[1]", "links.mass[+01]"),
        ("obstacles.hexagon.center[0]", "obstacles[0].center[0]"),
        ("obstacles[1].polygon.side", "obstacles.square.polygon.side"),
        ("links.mass", "links.mass[2]"),
    ] {
        let values = if a == "links.mass" { "[[1.0, 1.0, 1.0, 1.0, 1.0, 1.0]]" } else { "[0.2]" };
        let file = sweep_of(d, "twice", &[(a, values), (b, "[0.2]")]);
        let (code, _, err) = xcheck(&["sweep", &file, "--out", &d.join("o").display().to_string()]);
        assert_eq!(code, 2, "{a} and {b} were both accepted: {err}");
        assert!(err.contains(&format!("vary[1].key = {b}")) && err.contains(&format!("vary[0].key = {a}")), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!d.join("o").exists(), "cases ran");
    }
}

#[test]
fn the_row_records_the_key_in_its_one_spelling() {
    let dir = folder_with_short_base();
    let d = dir.path();
    let file = sweep_of(d, "alias", &[("obstacles[0].center[ 0 ]", "[0.9]"), ("links.mass[+1]", "[1.0]")]);
    let out = d.join("o");
    let (code, _, err) = xcheck(&["sweep", &file, "--out", &out.display().to_string()]);
    assert!(code == 0 || code == 1, "{err}");
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"obstacles.hexagon.center[0]") && header.contains(&"links.mass[1]"), "{header:?}");
    let manifest = std::fs::read_to_string(out.join("sweep.json")).unwrap();
    assert!(manifest.contains("\"obstacles.hexagon.center[0]\"") && !manifest.contains("obstacles[0]"), "{manifest}");
}

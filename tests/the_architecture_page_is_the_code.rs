//! ARCHITECTURE.md is held to the code: every workspace crate's dependencies on other
//! workspace crates (from `cargo metadata`) run down its `layers:` line, never beside or
//! above, and every path the page names exists.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn page() -> String {
    std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap()
}

/// The crates of each layer of the page's `layers:` line, lowest first.
fn layers() -> Vec<Vec<String>> {
    let text = page();
    let line = text.lines().find_map(|l| l.strip_prefix("layers:")).expect("ARCHITECTURE.md has a `layers:` line");
    line.split('←').map(|layer| layer.split(',').map(|c| c.trim().trim_matches('`').to_string()).collect()).collect()
}

/// The crates the page's `models:` line says only `judge` names.
fn models() -> Vec<String> {
    let text = page();
    let line = text.lines().find_map(|l| l.strip_prefix("models:")).expect("ARCHITECTURE.md has a `models:` line");
    let names = line.split(" are named by").next().unwrap();
    names.split(',').map(|c| c.trim().trim_matches('`').to_string()).collect()
}

/// Every workspace crate and its normal (and build) dependencies on workspace crates, from
/// `cargo metadata`: tests and benches may reach any crate.
fn workspace_dependencies() -> Vec<(String, Vec<String>)> {
    let out = std::process::Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let packages = meta["packages"].as_array().unwrap();
    let members: Vec<&str> = packages.iter().map(|p| p["name"].as_str().unwrap()).collect();
    let deps = |p: &serde_json::Value| {
        let all = p["dependencies"].as_array().unwrap().iter();
        let normal = all.filter(|d| d["kind"].as_str() != Some("dev")).map(|d| d["name"].as_str().unwrap());
        normal.filter(|d| members.contains(d)).map(String::from).collect()
    };
    packages.iter().map(|p| (p["name"].as_str().unwrap().to_string(), deps(p))).collect()
}

#[test]
fn every_crate_depends_only_on_crates_in_the_layers_below_it() {
    let layers = layers();
    let layer_of = |name: &str| layers.iter().position(|l| l.iter().any(|c| c == name));
    let mut wrong = Vec::new();
    for (name, deps) in workspace_dependencies() {
        let own = layer_of(&name).unwrap_or_else(|| panic!("{name} is in no layer of ARCHITECTURE.md"));
        wrong.extend(deps.iter().filter(|d| layer_of(d).is_none_or(|l| l >= own)).map(|d| format!("{name} → {d}")));
    }
    assert!(wrong.is_empty(), "dependencies beside or above their crate's layer: {wrong:?}");
}

#[test]
fn only_the_judge_names_a_model_crate() {
    let models = models();
    assert_eq!(models.len(), 3, "{models:?}");
    let wrong: Vec<String> = workspace_dependencies()
        .into_iter()
        .filter(|(name, _)| name != "judge")
        .flat_map(|(name, deps)| deps.into_iter().filter(|d| models.contains(d)).map(move |d| format!("{name} → {d}")))
        .collect();
    assert!(wrong.is_empty(), "model crates named outside the judge: {wrong:?}");
}

/// The page's paths: words with a slash that start at a top-level entry of the repository.
fn named_paths(text: &str) -> Vec<String> {
    let tops: Vec<String> = std::fs::read_dir(root()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    let words = text.split(|c: char| c.is_whitespace() || "`(),;:".contains(c));
    let paths = words.map(|w| w.trim_end_matches(['.', '\'']).to_string()).filter(|w| w.contains('/') && !w.contains("://"));
    paths.filter(|w| tops.iter().any(|t| w.split('/').next() == Some(t.as_str()))).collect()
}

#[test]
fn every_path_the_page_names_exists() {
    let named = named_paths(&page());
    assert!(named.len() > 10, "{named:?}");
    let missing: Vec<&String> = named.iter().filter(|p| !Path::new(&root().join(p)).exists()).collect();
    assert!(missing.is_empty(), "ARCHITECTURE.md names paths that do not exist: {missing:?}");
}

#[test]
fn the_page_is_a_page() {
    let lines = page().lines().count();
    assert!(lines <= 150, "ARCHITECTURE.md has {lines} lines");
}

//! Guards that `cargo test --workspace` and `cargo build` resolve the same features for every
//! dependency they share. Cargo unifies the dev-dependencies' features into the test build
//! only; where a shared dependency's features differ, the README's main command after the
//! tests compiles that dependency and everything above it a second time, and runs a binary
//! the tests did not run. The root Cargo.toml turns such features on for the binary too;
//! this test names any dependency that a change of the dependencies makes differ.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// Every package `cargo tree` lists over `edges`, with the feature sets it is built with
/// (a package built for the host and for the target may have two).
fn features(edges: &str) -> BTreeMap<String, BTreeSet<String>> {
    features_of(&["--workspace"], edges)
}

/// [`features`] of the packages `selection` selects (`--workspace`, `-p NAME`).
fn features_of(selection: &[&str], edges: &str) -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("tree")
        .args(selection)
        .args(["--locked", "--offline", "--prefix", "none", "-e", edges])
        .args(["--format", "{p}|{f}"])
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "cargo tree -e {edges}: {}", String::from_utf8_lossy(&out.stderr));
    let mut map: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in String::from_utf8(out.stdout).expect("cargo tree writes UTF-8").lines() {
        let line = line.trim_end_matches(" (*)");
        if let Some((package, features)) = line.split_once('|') {
            map.entry(package.to_string()).or_default().insert(features.to_string());
        }
    }
    map
}

#[test]
fn the_test_build_and_the_binary_build_share_every_dependency() {
    let binary = features("normal,build");
    let tests = features("normal,build,dev");
    assert!(binary.len() > 100 && tests.len() > binary.len(), "{} and {} packages", binary.len(), tests.len());
    let differ: Vec<String> = binary
        .iter()
        .filter_map(|(package, set)| {
            let with_dev = &tests[package];
            (with_dev != set).then(|| format!("{package}: {set:?} without dev-dependencies, {with_dev:?} with"))
        })
        .collect();
    assert!(differ.is_empty(), "turn these features on in the root Cargo.toml:\n{}", differ.join("\n"));
}

/// `cargo build --bin xcheck` builds the root package alone and `maturin develop` the Python
/// package alone: every dependency they share must have the features it has in the other
/// (and so in `cargo test --workspace`), or each of the three builds compiles it again.
#[test]
fn the_binary_and_the_python_package_share_every_dependency() {
    let binary = features_of(&["-p", "xcheck"], "normal,build");
    let python = features_of(&["-p", "xcheck-python"], "normal,build");
    let differ: Vec<String> = binary
        .iter()
        .filter_map(|(package, set)| {
            let theirs = python.get(package)?;
            (theirs != set).then(|| format!("{package}: {set:?} in the binary, {theirs:?} in the Python package"))
        })
        .collect();
    assert!(binary.len() > 100, "{} packages", binary.len());
    assert!(differ.is_empty(), "turn these features on in the root Cargo.toml:\n{}", differ.join("\n"));
}

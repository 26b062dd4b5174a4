//! Records what the `xcheck` binary was built from, for the provenance of its outputs: the
//! git commit and a dirty flag (only when built in a git checkout of this repository) and
//! the versions of rapier2d-f64, parry2d-f64 and diffsol in Cargo.lock. Whatever is missing
//! (no git, no checkout, no lock file) is simply left out: this script never fails the build.

use std::path::{Path, PathBuf};
use std::process::Command;

/// `git -C dir args…`, without git's optional locks: `git status` would otherwise rewrite the
/// index it reads, which Cargo watches, and the next build would run this script again.
fn git(dir: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git").env("GIT_OPTIONAL_LOCKS", "0").arg("-C").arg(dir).args(args).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Rebuild when the checked-out commit moves or the index changes (a commit, a checkout, an add).
fn watch_git(dir: &Path) {
    let mut files = vec!["HEAD".to_string(), "index".to_string(), "packed-refs".to_string()];
    if let Some(r) = git(dir, &["symbolic-ref", "-q", "HEAD"]) {
        files.push(r);
    }
    for f in files {
        // A file that is not there (a checkout without packed-refs) would make Cargo rerun
        // this script, and rebuild the binary, on every build.
        if let Some(p) = git(dir, &["rev-parse", "--path-format=absolute", "--git-path", &f]).filter(|p| Path::new(p).exists()) {
            println!("cargo:rerun-if-changed={p}");
        }
    }
}

fn commit(dir: &Path) {
    // Only this repository's checkout: a source tree unpacked inside another repository
    // must not claim that repository's commit.
    let top = git(dir, &["rev-parse", "--show-toplevel"]).map(PathBuf::from);
    let same = |a: &Path, b: &Path| a.canonicalize().ok().is_some_and(|a| b.canonicalize().ok().is_some_and(|b| a == b));
    if !top.is_some_and(|t| same(&t, dir)) {
        return;
    }
    let Some(head) = git(dir, &["rev-parse", "HEAD"]) else { return };
    watch_git(dir);
    println!("cargo:rustc-env=XCHECK_GIT_COMMIT={head}");
    if let Some(status) = git(dir, &["status", "--porcelain"]) {
        println!("cargo:rustc-env=XCHECK_GIT_DIRTY={}", !status.is_empty());
    }
}

/// `version = "…"` of `[[package]] name = "<name>"` in a Cargo.lock.
fn locked_version(lock: &str, name: &str) -> Option<String> {
    let mut lines = lock.lines();
    while let Some(l) = lines.next() {
        if l.trim() == format!("name = \"{name}\"") {
            let v = lines.next()?.trim().strip_prefix("version = \"")?.strip_suffix('"')?;
            return Some(v.to_string());
        }
    }
    None
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    commit(&dir);
    let lock = dir.join("Cargo.lock");
    println!("cargo:rerun-if-changed={}", lock.display());
    if let Ok(text) = std::fs::read_to_string(&lock) {
        for (name, key) in [("rapier2d-f64", "RAPIER2D_F64"), ("parry2d-f64", "PARRY2D_F64"), ("diffsol", "DIFFSOL")] {
            if let Some(v) = locked_version(&text, name) {
                println!("cargo:rustc-env=XCHECK_{key}_VERSION={v}");
            }
        }
    }
}

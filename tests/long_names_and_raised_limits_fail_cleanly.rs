//! Guards two edges of the writer and the budgets: an output name as long as the file
//! system takes is written (the temporary name beside it is short), and a size allowed by a
//! raised `--limit` that the system cannot allocate exits 3 with one line naming it,
//! instead of aborting. The child runs with its address space capped at 4 GiB, so "cannot
//! allocate" does not depend on the machine's memory or overcommit policy.

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use crate::run_xcheck::output_without_stdin as xcheck;

/// `xcheck` with at most 4 GiB of address space.
fn xcheck_capped(args: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_xcheck"));
    c.args(args).stdin(Stdio::null());
    // SAFETY: setrlimit is async-signal-safe and touches only the child.
    unsafe {
        c.pre_exec(|| {
            let cap = libc::rlimit { rlim_cur: 4 << 30, rlim_max: 4 << 30 };
            if libc::setrlimit(libc::RLIMIT_AS, &cap) == 0 { Ok(()) } else { Err(std::io::Error::last_os_error()) }
        });
    }
    c.output().expect("xcheck runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The paper scenario with `edit` applied to its head (before the stages), one stage I.
fn scenario(dir: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let paper = String::from_utf8(xcheck(&["scenario"]).stdout).unwrap();
    let head = &paper[..paper.find("[[stages]]").expect("the paper scenario has stages")];
    assert!(head.contains("duration = 60.0") && head.contains("sides = 6"), "the paper scenario changed; adapt this test");
    let text = edit(head) + "[[stages]]\nname = \"I\"\nschedule = [{ time = 0.0, active = [1, 4] }]\n";
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Exit 3 with one line holding every one of `words`, and no abort.
fn assert_out_of_memory(o: &Output, words: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(words.iter().all(|w| err.contains(w)), "{err}");
}

#[test]
fn a_250_character_output_name_is_written_and_so_is_a_folder() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path(), "short.toml", |h| h.replace("duration = 60.0", "duration = 1.0"));
    let csv = dir.path().join(format!("{}.csv", "n".repeat(246)));
    let o = xcheck(&["simulate", "--model", "rigid", "--scenario", s.to_str().unwrap(), "--out", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read(&csv).unwrap().starts_with(b"t,base_x"));
    let out = dir.path().join("d".repeat(250));
    let args = ["compare", "--scenario", s.to_str().unwrap(), "--models", "rigid,bondgraph", "--out", out.to_str().unwrap()];
    let o = xcheck(&args);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{}", stderr(&o));
    assert!(out.join("report.json").is_file() && out.join("I/rigid.csv").is_file());
    let mut names: Vec<String> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(names, ["d".repeat(250), csv.file_name().unwrap().to_str().unwrap().to_string(), "short.toml".into()]);
}

#[test]
fn a_polygon_too_large_to_allocate_exits_3_naming_its_sides() {
    let dir = tempfile::tempdir().unwrap();
    let sides = "1000000000000";
    let s = scenario(dir.path(), "big.toml", |h| h.replacen("sides = 6", &format!("sides = {sides}"), 1));
    let o = xcheck_capped(&["--limit", &format!("vertices={sides}"), "check", s.to_str().unwrap()]);
    assert_out_of_memory(&o, &[&format!("polygon.sides = {sides}"), "cannot allocate"]);
}

#[test]
fn a_stage_with_too_many_samples_to_allocate_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    // 1e10 samples: 80 GB of sample times alone.
    let s = scenario(dir.path(), "long.toml", |h| {
        h.replace("duration = 60.0", "duration = 1000000.0").replace("sample_interval = 0.01", "sample_interval = 0.0001")
    });
    let text = std::fs::read_to_string(&s).unwrap();
    assert!(text.contains("sample_interval = 0.0001"), "the paper scenario changed; adapt this test");
    let sc = s.to_str().unwrap();
    let limits = ["--limit", "samples=20000000000", "--limit", "steps=100000000000000"];
    for model in ["rigid", "rapier"] {
        let out = dir.path().join(format!("{model}.csv"));
        let o = xcheck_capped(
            &[&limits[..], &["--quiet", "simulate", "--model", model, "--scenario", sc, "--out", out.to_str().unwrap()]].concat(),
        );
        assert_out_of_memory(&o, &["samples", "cannot allocate"]);
        assert!(!out.exists());
    }
}

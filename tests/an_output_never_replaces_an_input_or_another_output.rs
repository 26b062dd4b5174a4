//! Guards that no command writes an output onto one of its inputs, onto another of its
//! outputs, or inside its output folder: paths are compared by file identity (through
//! symbolic links, dangling ones too, and hard links), refused before anything runs with
//! exit 2 and one line naming both paths, and nothing is written.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::run_xcheck::output_without_stdin as xcheck;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The paper scenario cut to 1 s, with one stage I.
fn short_scenario(dir: &Path) -> PathBuf {
    let paper = String::from_utf8(xcheck(&["scenario"]).stdout).unwrap();
    let head = &paper[..paper.find("[[stages]]").expect("the paper scenario has stages")];
    assert!(head.contains("duration = 60.0"), "the paper scenario changed; adapt this test");
    let text =
        head.replace("duration = 60.0", "duration = 1.0") + "[[stages]]\nname = \"I\"\nschedule = [{ time = 0.0, active = [1, 4] }]\n";
    let path = dir.join("short.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Exit 2 with one line that names both paths (by the names given on the command line).
fn assert_refused(o: &Output, a: &Path, b: &Path) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains(s(a)) && err.contains(s(b)), "the line must name {} and {}: {err}", a.display(), b.display());
}

#[test]
fn audit_refuses_its_json_on_its_trajectory_even_through_a_hard_link() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let csv = dir.path().join("in.csv");
    let o = xcheck(&["simulate", "--model", "rigid", "--scenario", s(&scenario), "--out", s(&csv)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(&csv).unwrap();
    let o = xcheck(&["audit", s(&csv), "--scenario", s(&scenario), "--json", s(&csv)]);
    assert_refused(&o, &csv, &csv);
    let hard = dir.path().join("hard.csv");
    std::fs::hard_link(&csv, &hard).unwrap();
    let o = xcheck(&["audit", s(&csv), "--scenario", s(&scenario), "--json", s(&hard)]);
    assert_refused(&o, &csv, &hard);
    assert_eq!(std::fs::read(&csv).unwrap(), before, "the trajectory was touched");
}

#[test]
fn simulate_refuses_a_json_that_is_a_symlink_to_its_csv_dangling_or_not() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    std::os::unix::fs::symlink("a.csv", &b).unwrap();
    let run = || xcheck(&["simulate", "--model", "rigid", "--scenario", s(&scenario), "--out", s(&a), "--json", s(&b)]);
    assert_refused(&run(), &b, &a);
    assert!(!a.exists(), "something was written through the dangling link");
    std::fs::write(&a, "old").unwrap();
    assert_refused(&run(), &b, &a);
    assert_eq!(std::fs::read(&a).unwrap(), b"old");
    assert!(std::fs::symlink_metadata(&b).unwrap().file_type().is_symlink());
}

#[test]
fn compare_refuses_a_json_inside_its_output_folder() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let d = dir.path().join("D");
    let json = d.join("I/rigid.csv");
    let run = || xcheck(&["compare", "--scenario", s(&scenario), "--models", "rigid,bondgraph", "--out", s(&d), "--json", s(&json)]);
    assert_refused(&run(), &json, &d);
    assert!(!d.exists(), "the folder was created");
    std::fs::create_dir_all(d.join("I")).unwrap();
    std::fs::write(&json, "t\n").unwrap();
    assert_refused(&run(), &json, &d);
    assert_eq!(std::fs::read(&json).unwrap(), b"t\n", "a model CSV was replaced");
}

#[test]
fn the_scenario_given_as_an_output_is_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let text = std::fs::read(&scenario).unwrap();
    let sc = s(&scenario);
    let link = dir.path().join("link.toml");
    std::os::unix::fs::symlink(&scenario, &link).unwrap();
    let runs: [&[&str]; 4] = [
        &["simulate", "--model", "rigid", "--scenario", sc, "--out", s(&link)],
        &["simulate", "--model", "rigid", "--scenario", sc, "--json", sc],
        &["plan", "--scenario", sc, "--json", sc],
        &["compare", "--scenario", sc, "--models", "rigid,bondgraph", "--out", s(dir.path())],
    ];
    for args in runs {
        let o = xcheck(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(sc) && stderr(&o).trim().lines().count() == 1, "{args:?}: {}", stderr(&o));
        assert_eq!(std::fs::read(&scenario).unwrap(), text, "{args:?} replaced the scenario");
    }
    let o = xcheck(&["audit", "-", "--scenario", sc, "--json", sc]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read(&scenario).unwrap(), text);
}

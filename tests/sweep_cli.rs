//! Guards `xcheck sweep`'s command line: the printed example, refusals with exit 2, a
//! campaign with exit 0, a merge missing a shard with exit 3.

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

#[test]
fn sweep_exit_codes_follow_the_scheme() {
    let (code, example, _) = xcheck(&["sweep", "--example"]);
    assert_eq!(code, 0);
    assert!(example.contains("[[vary]]"));
    // A base of 1 s of stage I only, and two cases.
    let dir = folder_with_short_base();
    let d = dir.path();
    let sweep = "name = \"cli\"\nbase = \"base.toml\"\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [2900.0, 3100.0]\n";
    std::fs::write(d.join("s.toml"), sweep).unwrap();
    std::fs::write(d.join("bad.toml"), sweep.replace("tip_pid.kp", "tip_pid.kx")).unwrap();
    let p = |n: &str| d.join(n).display().to_string();
    let (code, _, err) = xcheck(&["sweep", &p("bad.toml"), "--out", &p("o")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("vary[0].key = tip_pid.kx") && err.trim().lines().count() == 1, "{err}");
    let (code, _, err) = xcheck(&["sweep", &p("s.toml"), "--out", &p("o"), "--shard", "2/2"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--shard = 2/2"), "{err}");
    let (code, out, err) = xcheck(&["sweep", &p("s.toml"), "--out", &p("all")]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("agree 2, disagree 0, contact 0"), "{out}");
    let (code, _, err) = xcheck(&["sweep", &p("s.toml"), "--out", &p("half"), "--shard", "1/2"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = xcheck(&["sweep", "merge", &p("half"), "--out", &p("merged")]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("1 of 2 cases"), "{err}");
    let (code, _, err) = xcheck(&["sweep", "report", &p("all"), "7"]);
    assert_eq!(code, 2, "{err}");
}

/// What a hostile user found: `--quiet` must silence the campaign's summary, a name with a
/// newline is refused like a scenario's, and a summary path that is a directory is refused
/// before any case runs (no case record written).
#[test]
fn sweep_quiet_names_and_unwritable_summaries() {
    let dir = folder_with_short_base();
    let d = dir.path();
    let sweep = "name = \"q\"\nbase = \"base.toml\"\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [3000.0]\n";
    std::fs::write(d.join("s.toml"), sweep).unwrap();
    std::fs::write(d.join("nl.toml"), sweep.replace("name = \"q\"", "name = \"a\\nb\"")).unwrap();
    let p = |n: &str| d.join(n).display().to_string();
    let (code, out, err) = xcheck(&["--quiet", "sweep", &p("s.toml"), "--out", &p("quiet")]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, "", "--quiet printed on stdout");
    let (code, _, err) = xcheck(&["sweep", &p("nl.toml"), "--out", &p("nl")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("name") && err.contains("control characters"), "{err}");
    std::fs::create_dir_all(d.join("blocked").join("sweep.html")).unwrap();
    let (code, _, err) = xcheck(&["sweep", &p("s.toml"), "--out", &p("blocked")]);
    assert_eq!(code, 2, "{err}");
    assert!(!d.join("blocked").join("cases").exists(), "cases ran although the summary could not be written");
}

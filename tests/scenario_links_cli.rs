//! Guards `xcheck scenario --links N`, the scaling study's scenarios: a valid file for
//! multiples of 6, exit 2 with one line naming the flag otherwise, the limit honoured.

use crate::run_xcheck::output as xcheck;

#[test]
fn links_scenarios_check_and_bad_counts_exit_2() {
    let out = xcheck(&["scenario", "--links", "24"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let dir = std::env::temp_dir().join(format!("xcheck-links-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("links24.toml");
    std::fs::write(&file, &out.stdout).unwrap();
    let check = xcheck(&["check", file.to_str().unwrap()]);
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
    assert!(String::from_utf8_lossy(&check.stdout).contains("24 links"), "{}", String::from_utf8_lossy(&check.stdout));
    // Counts that parse: our one-line refusal naming the flag and the value.
    for bad in ["0", "7", "132"] {
        let out = xcheck(&["scenario", "--links", bad]);
        assert_eq!(out.status.code(), Some(2), "--links {bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "--links {bad}: {err}");
        assert!(err.contains("--links") && err.contains(bad), "{err}");
    }
    // Not a count at all: clap's usage error, whose first line names the value.
    for bad in ["-6", "1e300", "NaN", "<b>6</b>"] {
        let out = xcheck(&["scenario", "--links", bad]);
        assert_eq!(out.status.code(), Some(2), "--links {bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.lines().next().unwrap_or("").contains(bad), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(xcheck(&["--limit", "links=200", "scenario", "--links", "132"]).status.success());
    assert_eq!(xcheck(&["scenario", "--links", "12", "--auto"]).status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

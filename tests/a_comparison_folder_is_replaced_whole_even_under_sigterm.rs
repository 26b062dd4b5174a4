//! Guards that `compare --out DIR` replaces its folder as a whole: a SIGTERM at any moment of
//! a run into a folder holding an earlier run's outputs leaves the earlier complete set or
//! the new complete set (report.json's scenario and every CSV, plot and animation of one
//! run), never a mix, and no temporary file or folder; and a reader that looks the moment
//! the first file of the folder changes (the run frozen there) sees the whole new set.

use std::collections::BTreeMap;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::run_xcheck::output_without_stdin as xcheck;

/// The paper scenario cut to 1 s, one stage I, the hexagon's centre at x = `hexagon_x`.
fn scenario(dir: &Path, hexagon_x: &str) -> PathBuf {
    let paper = String::from_utf8(xcheck(&["scenario"]).stdout).unwrap();
    let head = &paper[..paper.find("[[stages]]").expect("the paper scenario has stages")];
    assert!(head.contains("duration = 60.0") && head.contains("center = [0.90, 0.72]"), "the paper scenario changed; adapt this test");
    let text = head.replace("duration = 60.0", "duration = 1.0").replace("center = [0.90, 0.72]", &format!("center = [{hexagon_x}, 0.72]"))
        + "[[stages]]\nname = \"I\"\nschedule = [{ time = 0.0, active = [1, 4] }]\n";
    let path = dir.join(format!("hexagon-{hexagon_x}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn compare_args<'a>(scenario: &'a Path, out: &'a Path) -> [&'a str; 7] {
    ["compare", "--scenario", scenario.to_str().unwrap(), "--models", "rigid,bondgraph", "--out", out.to_str().unwrap()]
}

/// The inode of every file below `dir` (no contents read: fast enough to poll); with
/// `finals`, only files under their final names (no temporary file).
fn inodes(dir: &Path, finals: bool) -> Vec<u64> {
    fn walk(d: &Path, finals: bool, out: &mut Vec<u64>) {
        for e in std::fs::read_dir(d).into_iter().flatten().flatten() {
            match e.metadata() {
                Ok(m) if m.is_dir() => walk(&e.path(), finals, out),
                Ok(_) if finals && e.file_name().to_string_lossy().starts_with(space_robot::TEMP_PREFIX) => {}
                Ok(m) => out.push(m.ino()),
                Err(_) => {}
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, finals, &mut out);
    out
}

/// Every file below `dir` (relative path → bytes, inode).
fn files(dir: &Path) -> BTreeMap<PathBuf, (Vec<u8>, u64)> {
    fn walk(root: &Path, rel: &Path, out: &mut BTreeMap<PathBuf, (Vec<u8>, u64)>) {
        let Ok(entries) = std::fs::read_dir(root.join(rel)) else { return };
        for e in entries.flatten() {
            let rel = rel.join(e.file_name());
            match e.metadata() {
                Ok(m) if m.is_dir() => walk(root, &rel, out),
                Ok(m) => {
                    out.insert(rel.clone(), (std::fs::read(root.join(&rel)).unwrap_or_default(), m.ino()));
                }
                Err(_) => {} // renamed away meanwhile
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, Path::new(""), &mut out);
    out
}

fn scenario_sha(set: &BTreeMap<PathBuf, (Vec<u8>, u64)>) -> String {
    let json: serde_json::Value = serde_json::from_slice(&set[Path::new("report.json")].0).expect("report.json parses");
    json["provenance"]["scenario_sha256"].as_str().expect("a scenario sha").to_string()
}

/// Whether `got` is exactly the run `want`: the same files, each CSV, plot and animation
/// byte for byte, report.json of the same scenario (its command line differs).
fn is_run(got: &BTreeMap<PathBuf, (Vec<u8>, u64)>, want: &BTreeMap<PathBuf, (Vec<u8>, u64)>) -> bool {
    got.keys().eq(want.keys())
        && got.iter().all(|(p, (b, _))| p.parent() == Some(Path::new("")) || *b == want[p].0)
        && scenario_sha(got) == scenario_sha(want)
}

/// How far into the run the TERM is sent.
#[derive(Debug, Clone, Copy)]
enum KillAt {
    /// When `k` files of the new run exist anywhere (staged).
    Staged(usize),
    /// As soon as a file of the folder itself (under its final name) is replaced.
    FirstReplaced,
    /// Never: the run completes.
    Never,
}

/// What the folder held at the moment the first file changed.
type Seen = Option<BTreeMap<PathBuf, (Vec<u8>, u64)>>;

/// Puts `old` into `out` afresh, runs the new compare into it and sends TERM at `at`; returns
/// the exit code and, for [`KillAt::FirstReplaced`], the folder as seen with the run frozen
/// (SIGSTOP) the moment its first file changed.
fn run_killed(root: &Path, scenario: &Path, out: &Path, old: &BTreeMap<PathBuf, (Vec<u8>, u64)>, at: KillAt) -> (Option<i32>, Seen) {
    let _ = std::fs::remove_dir_all(out);
    for (rel, (bytes, _)) in old {
        std::fs::create_dir_all(out.join(rel).parent().unwrap()).unwrap();
        std::fs::write(out.join(rel), bytes).unwrap();
    }
    let old_inodes = inodes(root, false);
    let mut child = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .args(compare_args(scenario, out))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("xcheck starts");
    let start = Instant::now();
    let fresh = |dir: &Path, finals| inodes(dir, finals).iter().filter(|ino| !old_inodes.contains(ino)).count();
    let pid = child.id() as libc::pid_t;
    // SAFETY (every kill and waitpid below): signals to, and the stop of, our own child.
    let signal = |sig| assert_eq!(unsafe { libc::kill(pid, sig) }, 0);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return (status.code(), None);
        }
        assert!(start.elapsed() < Duration::from_secs(300), "compare did not end in 300 s");
        let fire = match at {
            KillAt::Staged(k) => fresh(root, false) >= k,
            KillAt::FirstReplaced => fresh(out, true) > 0,
            KillAt::Never => false,
        };
        if fire {
            let mut seen = None;
            if matches!(at, KillAt::FirstReplaced) {
                signal(libc::SIGSTOP);
                let mut status = 0;
                assert_eq!(unsafe { libc::waitpid(pid, &mut status, libc::WUNTRACED) }, pid);
                seen = Some(files(out));
                if libc::WIFEXITED(status) {
                    return (Some(libc::WEXITSTATUS(status)), seen); // it ended first
                }
            }
            signal(libc::SIGTERM);
            signal(libc::SIGCONT);
            return (child.wait().unwrap().code(), seen);
        }
        if !matches!(at, KillAt::FirstReplaced) {
            std::thread::sleep(Duration::from_millis(2));
        }
    }
}

#[test]
fn sigterm_at_any_moment_leaves_the_old_set_or_the_new_set_and_no_temporary() {
    let root = tempfile::tempdir().unwrap();
    let (old_scenario, new_scenario) = (scenario(root.path(), "0.90"), scenario(root.path(), "0.95"));
    let reference = |name: &str, s: &Path| {
        let dir = root.path().join(name);
        let o = xcheck(&compare_args(s, &dir));
        assert!(o.status.code().is_some_and(|c| c <= 1), "{}", String::from_utf8_lossy(&o.stderr));
        let set = files(&dir);
        std::fs::remove_dir_all(&dir).unwrap();
        set
    };
    let (old, new) = (reference("old", &old_scenario), reference("new", &new_scenario));
    assert!(old.len() > 10 && !is_run(&new, &old), "the two runs must differ for this test to mean anything");
    let out = root.path().join("kc");
    let mut outcomes = Vec::new();
    for at in [
        KillAt::Staged(1),
        KillAt::Staged(4),
        KillAt::Staged(8),
        KillAt::FirstReplaced,
        KillAt::FirstReplaced,
        KillAt::FirstReplaced,
        KillAt::FirstReplaced,
        KillAt::Never,
    ] {
        let (code, seen) = run_killed(root.path(), &new_scenario, &out, &old, at);
        if let Some(seen) = seen {
            assert!(is_run(&seen, &new), "{at:?}: the folder held a mix the moment it changed: {:?}", seen.keys().collect::<Vec<_>>());
        }
        let got = files(&out);
        let which = if is_run(&got, &old) {
            "old"
        } else if is_run(&got, &new) {
            "new"
        } else {
            panic!("{at:?}: a mixed folder (exit {code:?}): {:?}", got.keys().collect::<Vec<_>>())
        };
        let mut beside: Vec<_> = std::fs::read_dir(root.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        beside.sort();
        assert_eq!(beside, ["hexagon-0.90.toml", "hexagon-0.95.toml", "kc"], "{at:?}: a temporary folder was left");
        assert!(got.keys().all(|p| !p.to_string_lossy().contains(".partial")), "{at:?}: a temporary file was left");
        assert!(code == Some(143) || (which == "new" && code.is_some_and(|c| c <= 1)), "{at:?}: exit {code:?} with the {which} set");
        eprintln!("{at:?}: exit {code:?}, the {which} set");
        outcomes.push(which);
    }
    assert_eq!(outcomes[0], "old", "a TERM while the first file is staged must leave the old set");
    assert_eq!(outcomes.last(), Some(&"new"), "a completed run must leave the new set");
}

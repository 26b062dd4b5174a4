//! Guards how `xcheck` writes its outputs: a symlink is followed, a FIFO, a device or `-` is
//! streamed into and never replaced, a directory is refused before the run, an error or a
//! signal leaves no temporary file or folder, and two runs on one path never leave a mixed
//! file.

use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::run_xcheck::output_without_stdin as xcheck;

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("xcheck starts")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The paper scenario cut to 2 s, with stage I and a stage J locking a different pair.
fn short_scenario(dir: &Path) -> PathBuf {
    let paper = String::from_utf8(xcheck(&["scenario"]).stdout).unwrap();
    let head = &paper[..paper.find("[[stages]]").expect("the paper scenario has stages")];
    assert!(head.contains("duration = 60.0"), "the paper scenario changed; adapt this test");
    let text = head.replace("duration = 60.0", "duration = 2.0")
        + "[[stages]]\nname = \"I\"\nschedule = [{ time = 0.0, active = [1, 4] }]\n\n"
        + "[[stages]]\nname = \"J\"\nschedule = [{ time = 0.0, active = [4, 6] }]\n";
    let path = dir.join("short.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `simulate --model bondgraph` of `stage` onto `out`.
fn simulate(scenario: &Path, stage: &str, out: &Path) -> Output {
    simulate_with("bondgraph", scenario, stage, out, &[])
}

/// `simulate --model model` of `stage` onto `out`, with `extra` flags.
fn simulate_with(model: &str, scenario: &Path, stage: &str, out: &Path, extra: &[&str]) -> Output {
    let (scenario, out) = (scenario.to_str().unwrap(), out.to_str().unwrap());
    let mut args = vec!["simulate", "--model", model, "--scenario", scenario, "--stage", stage, "--out", out];
    args.extend_from_slice(extra);
    xcheck(&args)
}

/// The short scenario in `dir` and a target `run.csv` beside it that holds `old`.
fn scenario_and_old_target(dir: &Path) -> (PathBuf, PathBuf) {
    let out = dir.join("run.csv");
    std::fs::write(&out, "old").unwrap();
    (short_scenario(dir), out)
}

/// The CSV of `stage` written to a plain new file, for comparing bytes (runs are deterministic).
fn reference(scenario: &Path, stage: &str) -> Vec<u8> {
    let dir = scenario.parent().unwrap().join(format!("reference-{stage}"));
    let path = dir.join("run.csv");
    let o = simulate(scenario, stage, &path);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.starts_with(b"t,base_x") && bytes.len() > 10_000, "{} bytes", bytes.len());
    bytes
}

/// Every temporary output file below `dir`.
fn temps_below(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() && !p.is_symlink() {
                out.extend(temps_below(&p));
            } else if p.file_name().unwrap().to_string_lossy().starts_with(space_robot::TEMP_PREFIX) {
                out.push(p);
            }
        }
    }
    out
}

fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0, "mkfifo {}", path.display());
}

#[test]
fn a_symlink_is_followed_and_stays_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let want = reference(&scenario, "I");
    std::fs::create_dir(dir.path().join("real")).unwrap();
    let target = dir.path().join("real/target.csv");
    std::fs::write(&target, "old").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("real/target.csv", &link).unwrap();
    let o = simulate(&scenario, "I", &link);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link was replaced by a file");
    assert_eq!(std::fs::read(&target).unwrap(), want);
    assert!(temps_below(dir.path()).is_empty());
}

#[test]
fn a_fifo_is_streamed_into() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let want = reference(&scenario, "I");
    let fifo = dir.path().join("pipe.csv");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let o = simulate(&scenario, "I", &fifo);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(reader.join().unwrap(), want);
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "the FIFO was replaced");
    assert!(temps_below(dir.path()).is_empty());
}

#[test]
fn dev_null_is_written_not_replaced_and_dev_full_is_a_runtime_failure() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let o = simulate(&scenario, "I", Path::new("/dev/null"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata("/dev/null").unwrap().file_type().is_char_device(), "/dev/null was replaced");
    // Writing into a full device fails midway: exit 3, one line naming the path.
    let o = simulate(&scenario, "I", Path::new("/dev/full"));
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("/dev/full") && err.trim().lines().count() == 1, "{err}");
    assert!(std::fs::symlink_metadata("/dev/full").unwrap().file_type().is_char_device());
}

#[test]
fn a_full_standard_output_is_a_runtime_failure_not_a_panic() {
    // `println!` panics when stdout cannot be written; every command's text goes through a
    // writer that says so instead (exit 3, one line).
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let csv = dir.path().join("run.csv");
    let cases: [&[&str]; 2] = [
        &["scenario"],
        &["simulate", "--model", "rigid", "--scenario", scenario.to_str().unwrap(), "--stage", "I", "--out", csv.to_str().unwrap()],
    ];
    for args in cases {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_xcheck")).args(args).stdin(Stdio::null()).stdout(full).output().unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(3), "{args:?}: {err}");
        assert!(err.contains("standard output: writing failed") && !err.contains("panicked"), "{err}");
    }
    assert!(std::fs::read(&csv).unwrap().starts_with(b"t,base_x"), "the CSV was written before the summary");
}

#[test]
fn a_json_that_cannot_be_written_leaves_the_old_csv() {
    // The CSV and the JSON of `simulate` are put in place together: a JSON streamed into a
    // full device fails before the CSV's temporary file is renamed.
    let dir = tempfile::tempdir().unwrap();
    let (scenario, csv) = scenario_and_old_target(dir.path());
    let o = simulate_with("rigid", &scenario, "I", &csv, &["--json", "/dev/full", "--quiet"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("/dev/full"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "old");
    assert!(temps_below(dir.path()).is_empty());
}

#[test]
fn dash_and_dev_stdout_write_the_csv_to_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let want = reference(&scenario, "I");
    let o = simulate(&scenario, "I", Path::new("-"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, want);
    assert!(!Path::new("-").exists());
    // `/dev/stdout` ends at a /proc link naming the pipe, not a path: opened as given.
    let o = simulate(&scenario, "I", Path::new("/dev/stdout"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.starts_with(&want) && o.stdout.len() > want.len(), "the CSV, then the human summary");
    // The audit's JSON alone on stdout, parseable, of the run's 201 samples.
    let csv = dir.path().join("reference-I/run.csv");
    let o = xcheck(&["audit", csv.to_str().unwrap(), "--scenario", scenario.to_str().unwrap(), "--json", "-"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is the JSON alone");
    assert_eq!(json["samples"], 201);
}

#[test]
fn a_path_ending_in_a_slash_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["new.csv/", "old.csv/"] {
        std::fs::write(dir.path().join("old.csv"), "old").unwrap();
        let target = format!("{}/{name}", dir.path().display());
        let o = xcheck(&["simulate", "--model", "rigid", "--stage", "I", "--out", &target]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(&target), "{}", stderr(&o));
        assert_eq!(std::fs::read_to_string(dir.path().join("old.csv")).unwrap(), "old");
    }
    assert!(temps_below(dir.path()).is_empty());
}

#[test]
fn a_write_past_the_file_size_limit_fails_as_io_and_leaves_no_temp() {
    // Under `ulimit -f` a write that passes it raises SIGXFSZ, which would kill the process
    // with its temporary file behind; ignored, the write fails (exit 3) and it is removed.
    let dir = tempfile::tempdir().unwrap();
    let (scenario, out) = scenario_and_old_target(dir.path());
    let script = format!(
        "ulimit -f 20; exec {} simulate --model bondgraph --scenario {} --stage I --out {} --quiet",
        env!("CARGO_BIN_EXE_xcheck"),
        scenario.display(),
        out.display()
    );
    let o = Command::new("sh").args(["-c", &script]).stdin(Stdio::null()).output().unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains(out.to_str().unwrap()), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    assert!(temps_below(dir.path()).is_empty(), "{:?}", temps_below(dir.path()));
}

#[test]
fn an_existing_directory_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("outdir");
    std::fs::create_dir(&target).unwrap();
    // The whole 60 s paper stage: refused at once, so it must not take a run's time.
    let start = Instant::now();
    let o = xcheck(&["simulate", "--model", "bondgraph", "--stage", "III", "--out", target.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(start.elapsed() < Duration::from_secs(5), "it ran before refusing: {:?}", start.elapsed());
    let err = stderr(&o);
    assert!(err.contains(target.to_str().unwrap()) && err.contains("is a directory"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert_eq!(std::fs::read_dir(&target).unwrap().count(), 0);
    let mut names: Vec<String> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(names, ["outdir"], "something was created beside it");
}

#[test]
fn a_failing_compare_leaves_no_temp_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let out = dir.path().join("cmp");
    // A folder where report.html goes: the folder, replaced as a whole, is refused up front.
    std::fs::create_dir_all(out.join("report.html")).unwrap();
    let o = xcheck(&["compare", "--scenario", scenario.to_str().unwrap(), "--stage", "I", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("report.html") && stderr(&o).contains("a directory"), "{}", stderr(&o));
    assert!(temps_below(&out).is_empty(), "{:?}", temps_below(&out));
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, ["report.html"], "outputs or folders were left");
}

/// Files staged in a temporary folder (a new comparison folder) directly in `dir`.
fn staged_in(dir: &Path) -> usize {
    let staging = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path());
    let mut n = 0;
    for p in staging.filter(|p| p.is_dir() && p.file_name().unwrap().to_string_lossy().starts_with(space_robot::TEMP_PREFIX)) {
        let mut stack = vec![p];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
                if e.path().is_dir() { stack.push(e.path()) } else { n += 1 }
            }
        }
    }
    n
}

/// Runs `compare` into a new folder and sends `signal` once five of its files are staged
/// (in the new folder beside it); then every temporary file and folder must be gone.
fn interrupted_compare(signal: i32) -> (Option<i32>, Vec<PathBuf>, Vec<std::ffi::OsString>) {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let out = dir.path().join("cmp");
    let mut child = spawn(&["compare", "--scenario", scenario.to_str().unwrap(), "--stage", "I", "--out", out.to_str().unwrap()]);
    let start = Instant::now();
    // Stage I: three CSVs, four SVG and four PNG plots, the animation; then the reports.
    while staged_in(dir.path()) < 5 {
        assert!(child.try_wait().unwrap().is_none(), "compare ended before staging its outputs");
        assert!(start.elapsed() < Duration::from_secs(300), "compare staged nothing in 300 s");
        std::thread::sleep(Duration::from_millis(2));
    }
    // SAFETY: sending a signal to our own child process.
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, signal) }, 0);
    let status = child.wait().unwrap();
    let mut left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    left.sort();
    (status.code(), temps_below(dir.path()), left)
}

#[test]
fn sigint_removes_every_temp_file_and_exits_130() {
    let (code, temps, left) = interrupted_compare(libc::SIGINT);
    assert_eq!(code, Some(130));
    assert!(temps.is_empty(), "{temps:?}");
    assert_eq!(left, ["short.toml"], "outputs or folders were left");
}

#[test]
fn sigterm_removes_every_temp_file_and_exits_143() {
    let (code, temps, left) = interrupted_compare(libc::SIGTERM);
    assert_eq!(code, Some(143));
    assert!(temps.is_empty(), "{temps:?}");
    assert_eq!(left, ["short.toml"], "outputs or folders were left");
}

#[test]
fn two_runs_on_one_path_leave_one_whole_file() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path());
    let (i, j) = (reference(&scenario, "I"), reference(&scenario, "J"));
    assert_ne!(i, j, "the two stages must differ for this test to mean anything");
    let path = dir.path().join("shared.csv");
    for round in 0..3 {
        let args = |stage: &'static str| {
            [
                "simulate",
                "--model",
                "bondgraph",
                "--scenario",
                scenario.to_str().unwrap(),
                "--stage",
                stage,
                "--out",
                path.to_str().unwrap(),
            ]
            .map(String::from)
        };
        let runs: Vec<Child> = ["I", "J"].map(|s| spawn(&args(s).each_ref().map(String::as_str))).into();
        let outs: Vec<Output> = runs.into_iter().map(|c| c.wait_with_output().unwrap()).collect();
        for o in &outs {
            let said_wrote = String::from_utf8_lossy(&o.stdout).contains("wrote");
            assert_eq!(said_wrote, o.status.success(), "round {round}: {}", stderr(o));
            if !o.status.success() {
                assert_eq!(stderr(o).trim().lines().count(), 1, "round {round}: {}", stderr(o));
            }
        }
        assert!(outs.iter().any(|o| o.status.success()), "round {round}: both failed");
        let got = std::fs::read(&path).unwrap();
        assert!(got == i || got == j, "round {round}: the file is neither run's output ({} bytes)", got.len());
        assert!(temps_below(dir.path()).is_empty());
    }
}

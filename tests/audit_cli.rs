//! Guards the `xcheck audit` contract: any tool's CSV (a file or standard input, with the
//! column map, degrees), and the exit codes 0 no contact, 1 contact, 2 bad input.

use std::io::Write;
use std::process::{Command, Stdio};

fn xcheck(args: &[&str], stdin: Option<&str>) -> (i32, String, String) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_xcheck"));
    c.args(args).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped());
    let mut child = c.spawn().unwrap();
    let mut input = child.stdin.take().unwrap();
    // The command may refuse its arguments before reading: a closed pipe is no failure here.
    let _ = input.write_all(stdin.unwrap_or("").as_bytes());
    drop(input);
    let out = child.wait_with_output().unwrap();
    (out.status.code().unwrap(), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn audit_reads_files_and_stdin_and_says_so_in_its_exit_code() {
    let dir = std::env::temp_dir().join(format!("xcheck-audit-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, toml, _) = xcheck(&["scenario"], None);
    let moved = toml.replace("center = [0.90, 0.72]", "center = [0.95, 0.72]").replace("duration = 60.0", "duration = 25.0");
    assert_ne!(moved, toml);
    let scen = dir.join("moved.toml");
    std::fs::write(&scen, moved).unwrap();
    let csv = dir.join("I.csv");
    let (code, _, err) = xcheck(
        &["simulate", "--model", "bondgraph", "--scenario", scen.to_str().unwrap(), "--stage", "I", "--out", csv.to_str().unwrap()],
        None,
    );
    assert_eq!(code, 0, "{err}");
    let s = scen.to_str().unwrap();
    let (code, ours, _) = xcheck(&["audit", csv.to_str().unwrap(), "--scenario", s], None);
    assert_eq!(code, 1, "the moved hexagon is hit: {ours}");
    let contacts = ours.lines().find(|l| l.starts_with("hexagon:")).unwrap().to_string();
    // The same motion as another tool might write it: time, pose in degrees, other names.
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut foreign = String::from("\"time\",\"x\",\"y\",\"phi\",a1,a2,a3,a4,a5,a6\r\n");
    for l in lines {
        let f: Vec<f64> = l.split(',').take(head.iter().position(|h| *h == "tip_x").unwrap()).map(|v| v.parse().unwrap()).collect();
        let deg: Vec<String> = f[3..].iter().map(|a| a.to_degrees().to_string()).collect();
        foreign += &format!("{},{},{},{}\r\n", f[0], f[1], f[2], deg.join(","));
    }
    let mut args = vec!["audit", "-", "--scenario", s, "--degrees", "--column", "t=time", "--column", "base_x=x", "--column", "base_y=y"];
    let map = dir.join("map.toml");
    std::fs::write(&map, "base_angle = \"phi\"\nq1 = \"a1\"\nq2 = \"a2\"\nq3 = \"a3\"\nq4 = \"a4\"\nq5 = \"a5\"\nq6 = \"a6\"\n").unwrap();
    args.extend(["--columns", map.to_str().unwrap()]);
    let (code, theirs, err) = xcheck(&args, Some(&foreign));
    assert_eq!(code, 1, "{err}");
    assert_eq!(theirs.lines().find(|l| l.starts_with("hexagon:")).unwrap(), contacts);
    // Bad input: one line naming the line and the column, exit 2.
    let broken = foreign.replacen("\r\n0.01,", "\r\n0.01x,", 1);
    let (code, _, err) = xcheck(&args, Some(&broken));
    assert_eq!(code, 2);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("line 3, column `time`"), "{err}");
    let (code, _, err) = xcheck(&["audit", "-", "--scenario", s, "--column", "q9=x"], Some(&foreign));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("q9"), "{err}");
    // A missing file is bad input, as a missing scenario is: exit 2.
    let (code, _, err) = xcheck(&["audit", dir.join("absent.csv").to_str().unwrap(), "--scenario", s], None);
    assert_eq!(code, 2, "{err}");
    // A clear run: exit 0.
    let clear = dir.join("clear.csv");
    let (_, _, _) = xcheck(&["simulate", "--model", "bondgraph", "--stage", "I", "--out", clear.to_str().unwrap()], None);
    let (code, out, _) = xcheck(&["audit", clear.to_str().unwrap()], None);
    assert_eq!(code, 0, "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

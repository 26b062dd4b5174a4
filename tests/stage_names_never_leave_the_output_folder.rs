//! Guards that a stage's name becomes a file name only through the one sanitiser
//! (`space_robot::file_name_part`): a stage named `../../esc` writes inside `out/`, under
//! the same name `compare` gives its folder.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn xcheck_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xcheck")).args(args).current_dir(cwd).stdin(Stdio::null()).output().expect("xcheck runs")
}

/// Every file below `dir`, relative to it.
fn files_below(dir: &Path, rel: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir.join(rel)).unwrap() {
        let e = e.unwrap();
        let rel = rel.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            files_below(dir, &rel, out);
        } else {
            out.push(rel);
        }
    }
}

#[test]
fn a_stage_named_to_climb_out_is_written_inside_out() {
    let root = tempfile::tempdir().unwrap();
    let cwd = root.path().join("a/b");
    std::fs::create_dir_all(&cwd).unwrap();
    let paper = String::from_utf8(xcheck_in(&cwd, &["scenario"]).stdout).unwrap();
    let head = &paper[..paper.find("[[stages]]").expect("the paper scenario has stages")];
    assert!(head.contains("duration = 60.0"), "the paper scenario changed; adapt this test");
    let stage = "../../esc";
    let text = head.replace("duration = 60.0", "duration = 1.0")
        + &format!("[[stages]]\nname = \"{stage}\"\nschedule = [{{ time = 0.0, active = [1, 4] }}]\n");
    std::fs::write(root.path().join("s.toml"), text).unwrap();
    let o = xcheck_in(&cwd, &["simulate", "--model", "rigid", "--scenario", "../../s.toml", "--stage", stage]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let expected = format!("a/b/out/{}-rigid.csv", space_robot::file_name_part(stage));
    let mut files = Vec::new();
    files_below(root.path(), Path::new(""), &mut files);
    files.sort();
    assert_eq!(files, [PathBuf::from(expected), PathBuf::from("s.toml")], "written outside out/");
    let o = xcheck_in(&cwd, &["compare", "--scenario", "../../s.toml", "--models", "rigid,bondgraph", "--out", "cmp"]);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(cwd.join("cmp").join(space_robot::file_name_part(stage)).join("rigid.csv").is_file(), "compare names it otherwise");
}

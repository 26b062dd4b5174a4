//! `xcheck compare --with NAME=FILE[@STAGE]`: an outside tool's run is judged like a model
//! (every pair criterion, the audit, momentum from its rate columns), brought onto the
//! stage's sample times from its own; bad files are exit 2 naming the file, a run that
//! departs is exit 1.

use std::path::{Path, PathBuf};

use space_robot::Scenario;

use crate::run_xcheck::codes_and_text;

/// The paper's stage I cut to 3 s, in `dir`.
fn short_scenario(dir: &Path) -> PathBuf {
    let mut s = Scenario::paper();
    s.duration = 3.0;
    s.stages.retain(|st| st.name == "I");
    let path = dir.join("short.toml");
    std::fs::write(&path, s.to_toml_string()).unwrap();
    path
}

/// The rigid model's run of the short stage I, as its CSV text.
fn rigid_csv(dir: &Path, scenario: &Path) -> String {
    let out = dir.join("rigid.csv");
    let (code, _, err) = codes_and_text(&["simulate", "--quiet", "--model", "rigid", "--scenario", s(scenario), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    std::fs::read_to_string(out).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The first `cols` columns of every line of `csv` whose index `keep` accepts (the header always).
fn cut(csv: &str, cols: usize, keep: impl Fn(usize) -> bool) -> String {
    let mut out = String::new();
    for (i, line) in csv.lines().enumerate() {
        if i == 0 || keep(i - 1) {
            out += &line.split(',').take(cols).collect::<Vec<_>>().join(",");
            out.push('\n');
        }
    }
    out
}

fn compare(dir: &Path, scenario: &Path, extra: &[&str]) -> (i32, String, serde_json::Value) {
    let json = dir.join("report.json");
    let _ = std::fs::remove_file(&json);
    let mut args = vec!["compare", "--quiet", "--scenario", s(scenario), "--models", "rigid", "--out"];
    let out = dir.join("cmp");
    args.push(s(&out));
    args.extend(["--json", s(&json)]);
    args.extend(extra);
    let (code, _, err) = codes_and_text(&args);
    let doc = std::fs::read_to_string(&json).map(|t| serde_json::from_str(&t).unwrap()).unwrap_or(serde_json::Value::Null);
    (code, err, doc)
}

fn tip(doc: &serde_json::Value, other: &str) -> f64 {
    let pair = doc["stages"][0]["pairs"].as_array().unwrap().iter().find(|p| p["models"][1] == other).unwrap();
    pair["criteria"].as_array().unwrap().iter().find(|c| c["name"] == "tip position").unwrap()["value"].as_f64().unwrap()
}

#[test]
fn a_copy_of_the_rigid_run_agrees_with_it_to_the_last_bit_and_its_momentum_is_not_judged() {
    let dir = tempfile::tempdir().unwrap();
    let sc = short_scenario(dir.path());
    let poses = dir.path().join("poses.csv");
    std::fs::write(&poses, cut(&rigid_csv(dir.path(), &sc), 10, |_| true)).unwrap();
    let with = format!("copy={}", s(&poses));
    let (code, err, doc) = compare(dir.path(), &sc, &["--with", &with]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(tip(&doc, "copy"), 0.0);
    let run = doc["stages"][0]["runs"].as_array().unwrap().iter().find(|r| r["model"] == "copy").unwrap();
    assert!(run["conservation"].as_array().unwrap().iter().all(|c| c["not_judged"] == true && c["pass"] == false), "{run}");
    assert_eq!(run["audit"]["certified_clear"], true);
}

#[test]
fn a_run_sampled_coarser_is_interpolated_onto_the_stage_times_linearly_in_its_coordinates() {
    let dir = tempfile::tempdir().unwrap();
    let sc = short_scenario(dir.path());
    // Every third sample, and the last: 30 ms steps where the stage samples every 10 ms.
    let rows = 301;
    let full = rigid_csv(dir.path(), &sc);
    let poses = dir.path().join("coarse.csv");
    std::fs::write(&poses, cut(&full, 10, |i| i % 3 == 0 || i == rows - 1)).unwrap();
    let with = format!("coarse={}", s(&poses));
    let (code, err, doc) = compare(dir.path(), &sc, &["--with", &with]);
    assert_eq!(code, 0, "{err}");
    assert!(tip(&doc, "coarse") > 0.0, "nothing was interpolated");
    let table = |text: &str| -> Vec<Vec<f64>> {
        text.lines().skip(1).map(|l| l.split(',').take(10).map(|v| v.parse().unwrap()).collect()).collect()
    };
    let (ours, theirs) = (table(&full), table(&std::fs::read_to_string(dir.path().join("cmp/I/coarse.csv")).unwrap()));
    assert_eq!(theirs.len(), rows);
    for (i, row) in theirs.iter().enumerate() {
        assert_eq!(row[0], ours[i][0], "the stage's sample times");
        let (a, b) = (i / 3 * 3, (i / 3 * 3 + 3).min(rows - 1));
        let f = (ours[i][0] - ours[a][0]) / (ours[b][0] - ours[a][0]).max(f64::MIN_POSITIVE);
        for c in 1..10 {
            // The joint angles here turn by far less than π in 30 ms: no wrap.
            let want = ours[a][c] + f * (ours[b][c] - ours[a][c]);
            assert!((row[c] - want).abs() <= 1e-12 * want.abs().max(1.0), "row {i}, column {c}: {} vs {want}", row[c]);
            if i % 3 == 0 {
                assert_eq!(row[c], ours[i][c], "a sample of the file is taken as it is");
            }
        }
    }
}

#[test]
fn momentum_is_judged_from_the_rate_columns() {
    // The robot at its initial pose drifting at 0.1 m/s in x, rigidly: P = (200 + 6) kg × 0.1.
    let dir = tempfile::tempdir().unwrap();
    let sc = short_scenario(dir.path());
    let q0 = Scenario::paper().links.initial_angles.iter().map(|a| a.to_radians().to_string()).collect::<Vec<_>>().join(",");
    let mut csv = "t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6,base_vx,base_vy,base_omega,dq1,dq2,dq3,dq4,dq5,dq6\n".to_string();
    for k in 0..=300 {
        let t = k as f64 * 0.01;
        csv += &format!("{t},{},0,0,{q0},0.1,0,0,0,0,0,0,0,0\n", 0.1 * t);
    }
    let doc = compared_with(dir.path(), &sc, "drift", csv);
    let run = run_of(&doc, "drift");
    let rates = criterion(run, "rates agree with poses");
    assert!(rates["pass"] == true && rates["value"].as_f64().unwrap() < 1e-9, "the rates are the poses': {rates}");
    let linear = criterion(run, "linear momentum");
    assert_eq!(linear["not_judged"], serde_json::Value::Null, "{linear}");
    assert!((linear["value"].as_f64().unwrap() - 20.6).abs() < 1e-9, "{linear}");
    assert_eq!(linear["pass"], false);
}

/// `compare` of the short stage with `csv` as the outside run `name`, which departs from the
/// rigid run (exit 1): report.json.
fn compared_with(dir: &Path, sc: &Path, name: &str, csv: String) -> serde_json::Value {
    let path = dir.join(format!("{name}.csv"));
    std::fs::write(&path, csv).unwrap();
    let (code, err, doc) = compare(dir, sc, &["--with", &format!("{name}={}", s(&path))]);
    assert_eq!(code, 1, "{err}");
    doc
}

/// The run of `model` in report.json's first stage.
fn run_of<'a>(doc: &'a serde_json::Value, model: &str) -> &'a serde_json::Value {
    doc["stages"][0]["runs"].as_array().unwrap().iter().find(|r| r["model"] == model).unwrap()
}

/// The run's conservation criterion whose name starts with `name`.
fn criterion<'a>(run: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    run["conservation"].as_array().unwrap().iter().find(|c| c["name"].as_str().unwrap().starts_with(name)).unwrap()
}

#[test]
fn rates_that_are_not_the_poses_fail_their_criterion_and_leave_momentum_unjudged() {
    // The rigid run's poses with every rate column zero while the arm moves: its momentum
    // would pass at zero; the rates disagree with the poses' differences, so it is not judged.
    let dir = tempfile::tempdir().unwrap();
    let sc = short_scenario(dir.path());
    let mut csv = cut(&rigid_csv(dir.path(), &sc), 10, |_| true);
    csv = csv.replacen("q6\n", "q6,base_vx,base_vy,base_omega,dq1,dq2,dq3,dq4,dq5,dq6\n", 1);
    csv = csv.lines().enumerate().map(|(i, l)| if i == 0 { format!("{l}\n") } else { format!("{l},0,0,0,0,0,0,0,0,0\n") }).collect();
    let doc = compared_with(dir.path(), &sc, "zero", csv);
    let run = run_of(&doc, "zero");
    let rates = criterion(run, "rates agree with poses");
    assert!(rates["pass"] == false && rates["value"].as_f64().unwrap() > 0.99, "{rates}");
    for name in ["linear momentum", "angular momentum"] {
        let c = criterion(run, name);
        assert!(c["not_judged"] == true && c["detail"].as_str().unwrap().contains("rate columns disagree"), "{c}");
    }
}

#[test]
fn bad_outside_files_are_exit_2_naming_the_file_and_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let sc = short_scenario(dir.path());
    let csv = rigid_csv(dir.path(), &sc);
    let write = |name: &str, text: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let five = write("five.csv", cut(&csv, 9, |_| true));
    let seven = write("seven.csv", cut(&csv, 10, |_| true).replace("q6\n", "q6,q7\n").replace('\n', ",0\n").replacen(",0\n", "\n", 1));
    let backwards = write("backwards.csv", cut(&csv, 10, |_| true).replacen("\n0.01,", "\n-0.01,", 1));
    let mut lines: Vec<String> = cut(&csv, 10, |_| true).lines().map(String::from).collect();
    let mut fields: Vec<&str> = lines[3].split(',').collect();
    fields[1] = "NaN";
    lines[3] = fields.join(",");
    let nan = write("nan.csv", lines.join("\n") + "\n");
    let short = write("short.csv", cut(&csv, 10, |i| i < 100));
    let cases: Vec<(String, &str)> = vec![
        (format!("x={}", s(&five)), "missing column `q6`"),
        (format!("x={}", s(&seven)), "q7"),
        (format!("x={}", s(&backwards)), "not after"),
        (format!("x={}", s(&nan)), "NaN"),
        (format!("x={}", s(&short)), "covers t = 0 … 0.99 s"),
        (format!("rigid={}", s(&short)), "is taken"),
        (format!("x={}@II", s(&short)), "stage II is not compared"),
        (format!("x={}", s(dir.path())), "directory"),
        ("nofile".into(), "expected NAME=FILE"),
        (format!("x={}", s(&dir.path().join("missing.csv"))), "No such file"),
        (format!("{}={}", "n".repeat(65), s(&short)), "1 to 64 letters"),
        (
            format!(
                "x={}",
                s(&write(
                    "dq7.csv",
                    cut(&csv, 10, |_| true).replacen("q6\n", "q6,dq7\n", 1).replace('\n', ",0\n").replacen(",0\n", "\n", 1)
                ))
            ),
            "dq7",
        ),
    ];
    for (with, says) in cases {
        let (code, err, _) = compare(dir.path(), &sc, &["--with", &with]);
        assert_eq!(code, 2, "--with {with}: {err}");
        assert!(err.contains(says) && err.lines().count() == 1, "--with {with}: {err}");
    }
}

#[test]
fn an_outside_file_is_never_an_output_nor_inside_the_output_folder() {
    let dir = tempfile::tempdir().unwrap();
    let sc = short_scenario(dir.path());
    let poses = dir.path().join("poses.csv");
    std::fs::write(&poses, cut(&rigid_csv(dir.path(), &sc), 10, |_| true)).unwrap();
    let before = std::fs::read(&poses).unwrap();
    let with = format!("x={}", s(&poses));
    let (code, _, err) = codes_and_text(&[
        "compare",
        "--quiet",
        "--scenario",
        s(&sc),
        "--models",
        "rigid",
        "--with",
        &with,
        "--json",
        s(&poses),
        "--out",
        s(&dir.path().join("o")),
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(std::fs::read(&poses).unwrap(), before, "the input is intact");
    let out = dir.path().join("o2");
    std::fs::create_dir_all(out.join("I")).unwrap();
    let inside = out.join("I/x.csv");
    std::fs::copy(&poses, &inside).unwrap();
    let with = format!("x={}", s(&inside));
    let (code, _, err) =
        codes_and_text(&["compare", "--quiet", "--scenario", s(&sc), "--models", "rigid", "--with", &with, "--out", s(&out)]);
    assert_eq!(code, 2, "{err}");
    assert!(inside.is_file(), "the input inside the output folder is intact");
}

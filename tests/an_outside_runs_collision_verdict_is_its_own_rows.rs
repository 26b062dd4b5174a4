//! `compare --with` judges an outside run's collisions on the file's own rows, as `xcheck
//! audit` does: a contact or a gap between two of its rows is never hidden by the copy
//! resampled onto the stage's 10 ms grid (the copy serves only the pair criteria).

use std::fmt::Write as _;
use std::path::Path;

use crate::run_xcheck::codes_and_text;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The rigid model's stage I of the paper, linearly resampled at 1 ms; `edit(t, fields)`
/// may change a row's pose (`t, base_x, base_y, base_angle, q1 … q6`) or drop it (false).
fn rigid_at_1ms(dir: &Path, name: &str, edit: impl Fn(f64, &mut [f64]) -> bool) -> std::path::PathBuf {
    let rigid = dir.join("rigid-I.csv");
    if !rigid.exists() {
        let (code, _, err) = codes_and_text(&["simulate", "--quiet", "--model", "rigid", "--stage", "I", "--out", s(&rigid)]);
        assert_eq!(code, 0, "{err}");
    }
    let text = std::fs::read_to_string(&rigid).unwrap();
    let rows: Vec<Vec<f64>> = text.lines().skip(1).map(|l| l.split(',').take(10).map(|v| v.parse().unwrap()).collect()).collect();
    let mut out = String::from("t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6\n");
    for k in 0..=60_000 {
        let t = k as f64 * 1e-3;
        let i = ((k / 10) as usize).min(rows.len() - 2);
        let w = (t - rows[i][0]) / (rows[i + 1][0] - rows[i][0]);
        let mut f: Vec<f64> = (0..10).map(|c| rows[i][c] + w * (rows[i + 1][c] - rows[i][c])).collect();
        f[0] = t;
        if edit(t, &mut f) {
            let line: Vec<String> = f.iter().map(|v| v.to_string()).collect();
            let _ = writeln!(out, "{}", line.join(","));
        }
    }
    let path = dir.join(name);
    std::fs::write(&path, out).unwrap();
    path
}

/// `xcheck audit FILE` and `xcheck compare --stage I --models rigid --with me=FILE`: both
/// exit codes and the outside run's audit in report.json.
fn audit_and_compare(dir: &Path, file: &Path) -> (i32, i32, serde_json::Value) {
    let (audit, _, err) = codes_and_text(&["audit", "--quiet", s(file)]);
    assert!(audit == 0 || audit == 1, "{err}");
    let json = dir.join("report.json");
    let with = format!("me={}", s(file));
    let out = dir.join("cmp");
    let args = ["compare", "--quiet", "--stage", "I", "--models", "rigid", "--with", &with, "--out", s(&out), "--json", s(&json)];
    let (code, _, err) = codes_and_text(&args);
    assert!(code == 0 || code == 1, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let run = doc["stages"][0]["runs"].as_array().unwrap().iter().find(|r| r["model"] == "me").unwrap().clone();
    (audit, code, run["audit"].clone())
}

#[test]
fn a_contact_between_the_stage_samples_fails_compare_as_it_fails_audit() {
    let dir = tempfile::tempdir().unwrap();
    // q2 raised by 0.15 rad for 4 ms, between two of the stage's 10 ms samples: the arm
    // dips into the hexagon at 14.70 s (the attack's file).
    let file = rigid_at_1ms(dir.path(), "dip.csv", |t, f| {
        if (14.703..=14.707 + 1e-9).contains(&t) {
            f[5] += 0.15;
        }
        true
    });
    let (audit, compare, a) = audit_and_compare(dir.path(), &file);
    assert_eq!(audit, 1, "xcheck audit finds the contact");
    assert_eq!(compare, 1, "compare --with finds it too: {a}");
    assert_eq!(a["certified_clear"], false, "{a}");
    assert_eq!(a["samples"], 60_001, "the file's own rows are audited, not the 6 001 of the stage");
    let hexagon = a["obstacles"].as_array().unwrap().iter().find(|o| o["name"] == "hexagon").unwrap();
    let c = &hexagon["contacts"][0];
    assert!(c["start"].as_f64().unwrap() > 14.69 && c["end"].as_f64().unwrap() < 14.72, "{hexagon}");
    assert!(hexagon["min_clearance"].as_f64().unwrap() < -0.04, "{hexagon}");
}

#[test]
fn a_gap_in_the_files_rows_is_not_certified_by_compare_as_by_audit() {
    let dir = tempfile::tempdir().unwrap();
    let file = rigid_at_1ms(dir.path(), "gap.csv", |t, _| !(30.0095..30.1905).contains(&t));
    let (audit, compare, a) = audit_and_compare(dir.path(), &file);
    assert_eq!((audit, compare), (1, 1), "{a}");
    let coarse = a["coarse"].as_array().unwrap();
    assert_eq!(coarse.len(), 1, "{a}");
    assert!((coarse[0]["start"].as_f64().unwrap() - 30.009).abs() < 1e-9, "{coarse:?}");
}

#[test]
fn a_base_leaping_every_row_is_not_certified_though_its_resampled_copy_stands_still() {
    let dir = tempfile::tempdir().unwrap();
    // Every 10 ms grid point lands on an even row, the base at -999 km: the copy stands
    // still; the file's own rows leap ±999 km every 1 ms.
    let file = rigid_at_1ms(dir.path(), "leap.csv", |t, f| {
        f[1] = if (t * 1e3).round() as i64 % 2 == 1 { 9.99e5 } else { -9.99e5 };
        true
    });
    let (audit, compare, a) = audit_and_compare(dir.path(), &file);
    assert_eq!((audit, compare), (1, 1), "{a}");
    assert_eq!(a["certified_clear"], false);
    assert!(a["coarse"].as_array().unwrap().iter().all(|c| c["reason"].as_str().unwrap().contains("--limit leap")), "{a}");
}

#[test]
fn the_unchanged_file_is_certified_clear_by_both() {
    let dir = tempfile::tempdir().unwrap();
    let file = rigid_at_1ms(dir.path(), "same.csv", |_, _| true);
    let (audit, compare, a) = audit_and_compare(dir.path(), &file);
    assert_eq!((audit, compare), (0, 0), "{a}");
    assert_eq!(a["certified_clear"], true);
    assert_eq!(a["samples"], 60_001);
}

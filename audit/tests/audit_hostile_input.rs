//! Guards that no CSV makes `audit` panic, hang or print NaN: mutated fields of a real run
//! give a report or one clean error naming the line and the column; finite inputs whose
//! geometry f64 cannot resolve are refused, not audited as "clear".

use std::sync::OnceLock;
use std::time::{Duration, Instant};

use audit::AuditError;
use audit::{AuditReport, AuditSettings, audit_reader};
use bondgraph_model::{BondGraphModel, Method, simulate};
use proptest::prelude::*;
use space_robot::run::NoProgress;
use space_robot::trajectory::{ReadOptions, SampleReader};
use space_robot::{Model, Scenario};

/// A real 0.6 s run of stage I (61 rows) as our CSV, split into header and rows of fields.
fn real() -> &'static (Model, Vec<Vec<String>>) {
    static REAL: OnceLock<(Model, Vec<Vec<String>>)> = OnceLock::new();
    REAL.get_or_init(|| {
        let mut s = Scenario::paper();
        s.duration = 0.6;
        s.stages.retain(|st| st.name == "I");
        let out = simulate(&BondGraphModel::new(&s), s.stage("I").unwrap(), Method::default(), &NoProgress).unwrap();
        let text = out.trajectory.to_csv().unwrap();
        (Model::new(&s), text.lines().map(|l| l.split(',').map(String::from).collect()).collect())
    })
}

fn join(lines: &[Vec<String>]) -> String {
    lines.iter().map(|l| l.join(",")).collect::<Vec<_>>().join("\n") + "\n"
}

fn run(text: &str) -> Result<AuditReport, AuditError> {
    let (model, _) = real();
    let r = SampleReader::new(text.as_bytes(), model.robot.n, model.obstacles.len(), &ReadOptions::default())?;
    audit_reader(model, r, &AuditSettings::default())
}

fn error_of(text: &str) -> String {
    match run(text) {
        Ok(r) => panic!("expected an error, got a report of {} samples", r.samples),
        Err(e) => e.to_string(),
    }
}

/// The column index of `name` in the real header.
fn col(name: &str) -> usize {
    real().1[0].iter().position(|h| h == name).unwrap()
}

const VALUES: &[&str] =
    &["0", "-1", "-0", "NaN", "nan", "inf", "-inf", "1e300", "-1e300", "1e-300", "1e308", "", "junk", "\"", "\"1\"", "0x10", "1,2", " 7 "];

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]
    #[test]
    fn mutated_csvs_give_a_report_or_a_clean_error(
        edits in prop::collection::vec((0usize..62, 0usize..40, 0usize..VALUES.len()), 1..4),
        structural in 0usize..6,
    ) {
        let (_, lines) = real();
        let mut lines = lines.clone();
        for &(r, c, v) in &edits {
            let row = r.min(lines.len() - 1);
            let c = c % lines[row].len();
            lines[row][c] = VALUES[v].to_string();
        }
        let r0 = edits[0].0.clamp(1, lines.len() - 1);
        match structural {
            1 => { lines[r0].pop(); }                        // a missing field
            2 => lines[r0].push("9".into()),                 // an extra field
            3 => { let h = lines[0][4].clone(); lines[0][5] = h; } // duplicate header q1
            4 => lines.truncate(r0),                         // cut short
            _ => {}
        }
        let start = Instant::now();
        let result = run(&join(&lines));
        // 61 rows audit in milliseconds; 5 s means something loops.
        prop_assert!(start.elapsed() < Duration::from_secs(5));
        match result {
            Ok(rep) => {
                for o in &rep.obstacles {
                    prop_assert!(o.min_clearance.is_finite() && o.contacts.iter().all(|i| i.start.is_finite() && i.end.is_finite()));
                }
                prop_assert!(!rep.to_json().contains("null") || rep.to_json().contains("cast_time_of_impact"));
            }
            Err(e) => {
                let m = e.to_string();
                prop_assert!(!m.contains('\n') && !m.is_empty(), "{m}");
                prop_assert!(!m.contains("trajectory: trajectory"), "{m}");
            }
        }
    }
}

#[test]
fn a_huge_angle_is_refused_naming_line_column_and_limit() {
    let (_, lines) = real();
    let mut lines = lines.clone();
    lines[7][col("q3")] = "1e308".into(); // finite, but sin and cos of it mean nothing
    let m = error_of(&join(&lines));
    assert!(m.contains("line 8, column `q3`") && m.contains("1e6 rad"), "{m}");
    let mut lines = real().1.clone();
    lines[3][col("base_x")] = "-2e6".into();
    let m = error_of(&join(&lines));
    assert!(m.contains("line 4, column `base_x`") && m.contains("1e6 m"), "{m}");
}

#[test]
fn times_not_increasing_name_the_line_and_gaps_are_audited_as_coarse_spans() {
    let (_, lines) = real();
    let mut l = lines.clone();
    l[5][0] = l[4][0].clone();
    let m = error_of(&join(&l));
    assert!(m.contains("line 6, column `t`") && m.contains("not after"), "{m}");
    // Rows 20–39 missing: the step 0.01 → 0.21 s is 21 × the median 0.01 s: its samples
    // are audited, the step itself is a coarse span, never certified.
    let mut l = lines.clone();
    l.drain(20..40);
    let r = run(&join(&l)).unwrap();
    assert_eq!(r.coarse.len(), 1, "{:?}", r.coarse);
    assert!((r.coarse[0].start - 0.18).abs() < 1e-9 && (r.coarse[0].end - 0.39).abs() < 1e-9, "{:?}", r.coarse);
    assert!(r.coarse[0].reason.contains("more than 10 × the median step"), "{:?}", r.coarse);
    assert!(!r.certified_clear && r.exit_code() == 1 && r.text().contains("NOT CERTIFIED"));
    // Nine rows missing (a 10 × step) is still searched between its samples.
    let mut l = lines.clone();
    l.drain(20..29);
    assert!(run(&join(&l)).unwrap().coarse.is_empty());
}

#[test]
fn other_robots_and_broken_files_are_refused_clearly() {
    let (_, lines) = real();
    let mut l = lines.clone();
    for (i, row) in l.iter_mut().enumerate() {
        row.push(if i == 0 { "q7".into() } else { "0".into() });
    }
    assert!(error_of(&join(&l)).contains("column `q7` does not fit the scenario's 6 links"));
    let l: Vec<Vec<String>> =
        lines.iter().map(|r| r.iter().enumerate().filter(|(i, _)| *i != col("q6")).map(|(_, f)| f.clone()).collect()).collect();
    assert!(error_of(&join(&l)).contains("missing column `q6`"));
    let mut l = lines.clone();
    l[12].pop();
    let m = error_of(&join(&l));
    assert!(m.contains("line 13:") && m.contains("fields, the header has"), "{m}");
    // A short first data row is named too, not reported as "no samples".
    for first_short in [1, 2] {
        let mut l = lines.clone();
        l[first_short].truncate(3);
        let m = error_of(&join(&l));
        assert!(m.contains(&format!("line {}: 3 fields, the header has", first_short + 1)), "{m}");
    }
    assert_eq!(error_of(""), "no samples: a header line and at least one row are needed");
    assert_eq!(error_of(&join(&lines[..1])), "no samples: a header line and at least one row are needed");
    let mut l = lines.clone();
    l[9][col("tip_x")] = "NaN".into();
    assert_eq!(error_of(&join(&l)), "line 10, column `tip_x`: bad value \"NaN\"");
}

#[test]
fn line_numbers_count_the_header_with_crlf_and_a_bom() {
    let (_, lines) = real();
    let mut l = lines.clone();
    l[3][col("q2")] = "x".into();
    let text = format!("\u{feff}{}", join(&l).replace('\n', "\r\n"));
    assert_eq!(error_of(&text), "line 4, column `q2`: bad value \"x\"");
}

#[test]
fn an_angle_turning_too_far_between_samples_is_a_coarse_span_audited_at_its_samples() {
    // Two samples 1e6 s apart with the base turned by 900 000 rad (2.82 rad once wrapped):
    // parry's nonlinear cast over that turn ran without end; the interpolation is a guess.
    let q = "0.17453292519943295,0.5235987755982988,0.5235987755982988,-0.5235987755982988,-0.5235987755982988,-0.5235987755982988";
    let text = format!("t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6\n0,0,0,0,{q}\n1e6,0,0,900000,{q}\n");
    let r = run(&text).unwrap();
    assert_eq!(r.samples, 2);
    assert_eq!(r.coarse.len(), 1);
    // A jump of a turn or more is no wrap: the interval is coarse, and said why.
    assert!(r.coarse[0].reason.starts_with("base_angle changes by 900000.000 rad, a turn or more"), "{:?}", r.coarse);
    assert!(r.wraps.is_empty(), "{:?}", r.wraps);
    // A joint's turn is named by its column; a quarter turn less is searched between samples.
    let text =
        format!("t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6\n0,0,0,0,{q}\n1,0,0,0,{}\n", q.replacen("0.5235987755982988", "2.2", 1));
    assert!(run(&text).unwrap().coarse[0].reason.starts_with("q2 turns"));
    let text = format!("t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6\n0,0,0,0,{q}\n1,0,0,1.2,{q}\n");
    let r = run(&text).unwrap();
    assert!(r.coarse.is_empty() && r.wraps.is_empty());
}

#[test]
fn a_joint_turning_a_whole_turn_between_samples_is_never_certified() {
    // q1 gains 2π + 0.001 rad a sample: the arm sweeps through the hexagon and the base each
    // time, though the shorter turn between the samples is 0.001 rad.
    let (_, lines) = real();
    let q1 = col("q1");
    let mut rows = vec![lines[0].clone()];
    for (k, l) in lines[1..4].iter().enumerate() {
        let mut l = l.clone();
        l[q1] = (l[q1].parse::<f64>().unwrap() + k as f64 * (std::f64::consts::TAU + 1e-3)).to_string();
        rows.push(l);
    }
    let r = run(&join(&rows)).unwrap();
    assert_eq!(r.coarse.len(), 2, "{:?}", r.coarse);
    assert!(r.coarse[0].reason.starts_with("q1 changes by 6.28") && r.coarse[0].reason.ends_with("rad, a turn or more"), "{:?}", r.coarse);
    assert!(!r.certified_clear && r.exit_code() == 1);
}

#[test]
fn rows_past_the_audits_limit_and_overlong_lines_are_bad_input() {
    use space_robot::{Classify, ExitClass};
    let (model, lines) = real();
    let text = join(&lines[..12]);
    let settings = AuditSettings { max_rows: 10, ..AuditSettings::default() };
    let r = SampleReader::new(text.as_bytes(), model.robot.n, model.obstacles.len(), &ReadOptions::default()).unwrap();
    let e = audit_reader(model, r, &settings).unwrap_err();
    assert_eq!(e.class(), ExitClass::BadInput);
    assert_eq!(
        e.to_string(),
        "audit: line 12: more than 10 rows (an audit reads up to 10 × --limit samples; raise it with --limit samples=N)"
    );
    // A line longer than the reader's 1 MiB cap is the file's fault, not the machine's.
    let long = format!("{}{}\n", join(&lines[..3]), "1".repeat(space_robot::trajectory::MAX_LINE_BYTES + 10));
    let e = run(&long).unwrap_err();
    assert_eq!(e.class(), ExitClass::BadInput, "{e}");
    assert!(e.to_string().contains("longer than"), "{e}");
}

#[test]
fn a_folded_arm_in_a_coarse_log_is_a_certain_self_contact() {
    // Every joint turned by 2.5 rad (beyond π/2) from a straight arm between samples 0.3 s
    // apart: the interval is coarse, but the folded samples self-collide, a certain finding.
    let straight = "0,0,0,0,0,0";
    let folded = "0,2.5,2.5,2.5,2.5,2.5";
    let text = format!("t,base_x,base_y,base_angle,q1,q2,q3,q4,q5,q6\n0,0,0,0,{straight}\n0.3,0,0,0,{folded}\n0.6,0,0,0,{folded}\n");
    let r = run(&text).unwrap();
    assert_eq!(r.coarse.len(), 1, "{:?}", r.coarse);
    assert!(r.any_contact && !r.self_contacts.is_empty(), "{}", r.text());
    assert!(r.self_contacts[0].start <= 0.3 + 1e-9, "{:?}", r.self_contacts);
    assert_eq!(r.exit_code(), 1);
}

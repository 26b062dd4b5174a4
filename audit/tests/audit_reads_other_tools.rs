//! Guards that `audit` judges a trajectory as another tool writes it (only the pose columns,
//! reordered, renamed, in degrees, as absolute link angles, with a BOM, quoted headers and
//! CRLF) exactly as it judges our own full CSV of the same motion: same verdict, same
//! contact intervals.

use audit::{AuditReport, AuditSettings, audit_model, audit_reader};
use bondgraph_model::{BondGraphModel, Method, simulate};
use space_robot::run::NoProgress;
use space_robot::trajectory::Trajectory;
use space_robot::trajectory::{ReadOptions, SampleReader};
use space_robot::{Model, Scenario};

/// The paper's stage I with the hexagon moved into the arm's way: a real run with a contact.
fn contact_run() -> (Model, Trajectory) {
    let mut s = Scenario::paper();
    s.obstacles[0].center = [0.95, 0.72];
    s.duration = 30.0; // the contact is 8.5–22.1 s
    s.validate().unwrap();
    let out = simulate(&BondGraphModel::new(&s), s.stage("I").unwrap(), Method::default(), &NoProgress).unwrap();
    (Model::new(&s), out.trajectory)
}

fn audit_text(model: &Model, text: &[u8], opts: &ReadOptions) -> AuditReport {
    let r = SampleReader::new(text, model.robot.n, model.obstacles.len(), opts).unwrap();
    audit_reader(model, r, &AuditSettings::default()).unwrap()
}

/// Same verdict and contact intervals. The foreign files carry the same numbers written
/// with 17 significant digits, degrees and absolute angles add a few ulps (≈1e-16 rad,
/// i.e. < 1e-15 m of clearance); at clearance rates ≥ 1e-3 m/s near the crossings that
/// moves an interval end by < 1e-12 s, so 1e-9 s is a loose but telling bound.
fn assert_same(ours: &AuditReport, theirs: &AuditReport, what: &str) {
    assert_eq!(ours.any_contact, theirs.any_contact, "{what}");
    assert_eq!(ours.samples, theirs.samples, "{what}");
    for (a, b) in ours.obstacles.iter().zip(&theirs.obstacles) {
        assert_eq!(a.contacts.len(), b.contacts.len(), "{what}: {}", a.name);
        for (x, y) in a.contacts.iter().zip(&b.contacts) {
            assert!((x.start - y.start).abs() < 1e-9 && (x.end - y.end).abs() < 1e-9, "{what}: {x:?} vs {y:?}");
        }
        assert!((a.min_clearance - b.min_clearance).abs() < 1e-12, "{what}: {} vs {}", a.min_clearance, b.min_clearance);
    }
    assert_eq!(ours.self_contacts.len(), theirs.self_contacts.len(), "{what}");
}

/// The pose columns of `tr` under other names and units, in another order.
fn foreign_csv(tr: &Trajectory, degrees: bool, absolute: bool, eol: &str, bom: bool) -> String {
    let n = tr.n_links();
    let mut head: Vec<String> = vec!["\"theta_base\"".into(), "\"time\"".into()];
    head.extend((1..=n).rev().map(|i| format!("\"angle {i}\"")));
    head.extend(["\"x\"".into(), "\"y\"".into()]);
    let mut out = String::new();
    if bom {
        out.push('\u{feff}');
    }
    out += &head.join(",");
    out += eol;
    let unit = |a: f64| if degrees { a.to_degrees() } else { a };
    for r in &tr.rows {
        let mut psi = r.phi;
        let mut angles: Vec<f64> = Vec::new();
        for &q in &r.q {
            psi += q;
            angles.push(if absolute { psi } else { q });
        }
        let mut f: Vec<String> = vec![unit(r.phi).to_string(), r.t.to_string()];
        f.extend(angles.iter().rev().map(|&a| unit(a).to_string()));
        f.extend([r.base.x.to_string(), r.base.y.to_string()]);
        out += &f.join(",");
        out += eol;
    }
    out
}

fn foreign_options(n: usize, degrees: bool, absolute: bool) -> ReadOptions {
    let mut o = ReadOptions { degrees, absolute_angles: absolute, ..ReadOptions::default() };
    for pair in ["t=time", "base_x=x", "base_y=y", "base_angle=theta_base"] {
        o.add_column_arg(pair).unwrap();
    }
    for i in 1..=n {
        o.add_column_arg(&format!("q{i}=angle {i}")).unwrap();
    }
    o
}

#[test]
fn other_tools_files_get_the_verdict_of_our_own() {
    let (model, tr) = contact_run();
    let ours_text = tr.to_csv().unwrap();
    let ours = audit_text(&model, ours_text.as_bytes(), &ReadOptions::default());
    assert!(ours.any_contact, "the moved hexagon must be hit for this test to mean anything");
    assert!(!ours.obstacles[0].contacts.is_empty());
    // Our CSV streamed equals our rows audited in memory.
    assert_same(&audit_model(&model, &tr, &AuditSettings::default()).unwrap(), &ours, "in memory");
    // Our own file checks its derived columns and agrees with them.
    assert_eq!(ours.column_checks.len(), 2 + 3 * model.obstacles.len());
    assert!(ours.column_checks.iter().all(|c| c.disagreeing == 0), "{:?}", ours.column_checks);

    let n = model.robot.n;
    for (degrees, absolute, eol, bom) in
        [(false, false, "\n", false), (true, false, "\n", false), (false, true, "\r\n", false), (true, true, "\r\n", true)]
    {
        let text = foreign_csv(&tr, degrees, absolute, eol, bom);
        let theirs = audit_text(&model, text.as_bytes(), &foreign_options(n, degrees, absolute));
        assert!(theirs.column_checks.is_empty(), "pose-only files have nothing to check");
        assert_same(&ours, &theirs, &format!("degrees {degrees}, absolute {absolute}, eol {eol:?}, bom {bom}"));
    }
}

#[test]
fn a_toml_column_map_reads_like_the_flags() {
    let (model, tr) = contact_run();
    let n = model.robot.n;
    let text = foreign_csv(&tr, true, false, "\n", false);
    let flags = audit_text(&model, text.as_bytes(), &foreign_options(n, true, false));
    let mut toml = String::from("t = \"time\"\nbase_x = \"x\"\nbase_y = \"y\"\nbase_angle = \"theta_base\"\n");
    for i in 1..=n {
        toml += &format!("q{i} = \"angle {i}\"\n");
    }
    let mut o = ReadOptions { degrees: true, ..ReadOptions::default() };
    o.add_columns_toml(&toml).unwrap();
    assert_same(&flags, &audit_text(&model, text.as_bytes(), &o), "toml map");
}

#[test]
fn a_wrong_tip_column_is_reported_as_a_disagreement() {
    let (model, mut tr) = contact_run();
    // Shift the tip by 5 mm in 10 rows: beyond the 1 mm tip tolerance.
    for r in tr.rows.iter_mut().skip(100).take(10) {
        r.tip.x += 5e-3;
    }
    let rep = audit_text(&model, tr.to_csv().unwrap().as_bytes(), &ReadOptions::default());
    let tip = rep.column_checks.iter().find(|c| c.column == "tip_x,tip_y").unwrap();
    assert_eq!(tip.disagreeing, 10);
    assert!((102..112).contains(&tip.worst_line), "{}", tip.worst_line);
    assert!(rep.text().contains("column tip_x,tip_y disagrees with the forward kinematics in 10 of"), "{}", rep.text());
}

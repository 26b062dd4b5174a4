//! Guards "one failing case never stops the others": an invalid case and a diverging case
//! are rows with their messages, beside cases that ran.

use crate::sweep_common;
use sweep_common::*;

use campaign::{Shard, Status};

#[test]
fn an_invalid_and_a_diverging_case_are_rows_with_their_messages() {
    // Masses 1 and -1 (invalid) times Rapier steps 1e-3 s and 0.01 s, 5.5 times its
    // stability limit of 1.8e-3 s, where it blows up within 0.1 s: case 0 runs, case 1
    // diverges, cases 2 and 3 are invalid.
    let s = sweep(
        r#"
name = "bad cases"
base = "paper"
stages = ["I"]
[[vary]]
key = "links.mass[2]"
values = [1.0, -1.0]
[[vary]]
key = "settings.rapier.dt"
values = [1e-3, 0.01]
"#,
    );
    let tmp = tempfile::tempdir().unwrap();
    let r = run(&s, tmp.path(), Shard::ALL, 2);
    assert_eq!(r.records.len(), 4);
    let stage = |i: usize| &r.records[i].stages[0];
    assert_eq!(stage(0).status, Status::Ok, "{}", stage(0).message);
    assert_eq!(stage(0).agree, Some(true), "{:?}", stage(0).criteria.iter().filter(|c| !c.pass).collect::<Vec<_>>());
    assert_eq!(stage(1).status, Status::Failed);
    assert!(stage(1).message.contains("rapier") && stage(1).message.contains("diverged"), "{}", stage(1).message);
    for i in [2, 3] {
        assert_eq!(stage(i).status, Status::Invalid);
        assert!(stage(i).message.contains("links.mass[2]") && stage(i).message.contains("-1"), "{}", stage(i).message);
    }
    assert!(r.negative());
    let csv = String::from_utf8(bytes(tmp.path(), "summary.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5);
    assert!(lines[0].ends_with(",message"));
    assert!(lines[2].contains(",failed,") && lines[2].contains("diverged"), "{}", lines[2]);
    assert!(lines[3].contains(",invalid,") && lines[3].contains("links.mass[2]"), "{}", lines[3]);
    // The page lists the cases that did not run first.
    let html = String::from_utf8(bytes(tmp.path(), "sweep.html")).unwrap();
    assert!(html.contains(&r.records[2].id) && html.contains("diverged"));
}

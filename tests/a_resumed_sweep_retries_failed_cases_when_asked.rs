//! Guards resuming after a refusal: a case over a `--limit` is an invalid row whose message
//! says how to run it again; rerunning with the limit raised skips it (it is done), and
//! `--retry-failed` runs it again, leaving the cases that ran untouched.

use crate::run_xcheck::codes_and_text as xcheck;

fn rows(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("summary.csv")).unwrap().lines().skip(1).map(String::from).collect()
}

#[test]
fn retry_failed_reruns_an_invalid_case_once_the_limit_is_raised() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 1 s of stage I; the hexagon a polygon of side 1 mm: 6 sides (tiny) or 1200 (about the
    // hexagon's size), over the default limit of 1000 vertices.
    let mut base = space_robot::Scenario::paper();
    base.stages.truncate(1);
    base.duration = 1.0;
    base.obstacles[0].polygon.as_mut().unwrap().side = 0.001;
    std::fs::write(d.join("base.toml"), base.to_toml_string()).unwrap();
    let sweep = "name = \"retry\"\nbase = \"base.toml\"\nmodels = [\"rigid\", \"bondgraph\"]\n[[vary]]\nkey = \"obstacles.hexagon.polygon.sides\"\nvalues = [6, 1200]\n";
    std::fs::write(d.join("s.toml"), sweep).unwrap();
    let (s, o) = (d.join("s.toml").display().to_string(), d.join("o"));
    let out = o.display().to_string();

    let (code, stdout, err) = xcheck(&["sweep", &s, "--out", &out]);
    assert_eq!(code, 1, "an invalid case is a finding: {stdout}{err}");
    let first = rows(&o);
    assert!(first[0].contains(",ok,"), "{}", first[0]);
    assert!(first[1].contains(",invalid,") && first[1].contains("--limit vertices"), "{}", first[1]);
    assert!(first[1].contains("--retry-failed"), "the advice to raise --limit must say how to rerun: {}", first[1]);
    assert!(stdout.contains("--retry-failed"), "{stdout}");
    let ran = std::fs::read(o.join("cases").read_dir().unwrap().map(|e| e.unwrap().path()).min().unwrap()).unwrap();

    // Raised, without the flag: both cases count as done; nothing runs.
    let (_, stdout, err) = xcheck(&["--limit", "vertices=2000", "sweep", &s, "--out", &out]);
    assert!(stdout.contains("0 run now"), "{stdout}{err}");
    assert!(rows(&o)[1].contains(",invalid,"));

    // Raised, with the flag: the invalid case runs again, the other is kept as it was.
    let (code, stdout, err) = xcheck(&["--limit", "vertices=2000", "sweep", &s, "--out", &out, "--retry-failed"]);
    assert!(code == 0 || code == 1, "{stdout}{err}");
    assert!(stdout.contains("1 run now, 1 of them again; 1 already done"), "{stdout}");
    let again = rows(&o);
    assert!(again[1].contains(",ok,"), "{}", again[1]);
    assert_eq!(again[0], first[0]);
    let kept = std::fs::read(o.join("cases").read_dir().unwrap().map(|e| e.unwrap().path()).min().unwrap()).unwrap();
    assert_eq!(kept, ran, "the case that ran was run again");
}

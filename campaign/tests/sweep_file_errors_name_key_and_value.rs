//! Guards the sweep file's refusals: every bad file is refused before any case runs, with
//! one line naming the key and the value.

use campaign::{Sweep, SweepFile};

fn error_of(body: &str) -> String {
    let text = format!("name = \"t\"\nbase = \"paper\"\nstages = [\"I\"]\n{body}");
    match SweepFile::from_toml_str(&text) {
        Err(e) => e.to_string(),
        Ok(f) => Sweep::new(f, space_robot::Scenario::paper(), &Default::default()).map(|_| ()).unwrap_err().to_string(),
    }
}

#[test]
fn bad_sweep_files_are_refused_naming_key_and_value() {
    let cases: &[(&str, &[&str])] = &[
        ("[[vary]]\nkey = \"tip_pid.kq\"\nvalues = [1.0]", &["vary[0].key", "tip_pid.kq", "kp"]),
        ("[[vary]]\nkey = \"obstacles.circle.center[0]\"\nvalues = [1.0]", &["obstacles.circle", "hexagon, square"]),
        ("[[vary]]\nkey = \"links.mass[9]\"\nvalues = [1.0]", &["links.mass[9]", "[9]"]),
        ("[[vary]]\nkey = \"tip_pid.kp\"\ngrid = { from = 1.0, to = 2.0, steps = 0 }", &["vary[0].grid.steps", "= 0"]),
        ("[[vary]]\nkey = \"tip_pid.kp\"\nnormal = { mean = 1.0, sd = -1.0 }", &["vary[0].normal.sd", "-1"]),
        ("[[vary]]\nkey = \"tip_pid.kp\"\nuniform = { low = 2.0, high = 1.0 }", &["vary[0].uniform.high", "1"]),
        ("[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [nan]", &["vary[0].values[0]", "NaN"]),
        ("[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [1e300]", &["vary[0].values[0]", "1e300"]),
        ("[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [1.0]\ngrid = { from = 1.0, to = 2.0, steps = 2 }", &["vary[0].key", "values, grid"]),
        ("[[vary]]\nkey = \"tip_pid.kp\"", &["vary[0].key", "none"]),
        ("samples = 3\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [1.0]", &["samples = 3", "uniform"]),
        (
            "[[vary]]\nkey = \"tip_pid.kp\"\ngrid = { from = 1.0, to = 2.0, steps = 1000 }\n[[vary]]\nkey = \"tip_pid.kd\"\ngrid = { from = 1.0, to = 2.0, steps = 10000 }",
            &["vary[1]", "tip_pid.kd", "1000000 cases"],
        ),
        ("colour = 3\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [1.0]", &["colour"]),
        ("[tolerances]\ntip = -1.0\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [1.0]", &["tolerances.tip", "-1"]),
        ("[settings]\nrapier = { dt = 0.0 }\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [1.0]", &["settings.rapier.dt", "0"]),
        ("[[vary]]\nkey = \"settings.rapier.dtt\"\nvalues = [1.0]", &["vary[0].key", "settings.rapier.dtt"]),
        (
            "models = [\"rigid\", \"<b>x</b>\"]\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [1.0]",
            &["models[1]", "<b>x</b>", "rigid, bondgraph, rapier"],
        ),
        ("models = [\"rigid\"]\n[[vary]]\nkey = \"tip_pid.kp\"\nvalues = [1.0]", &["models", "two models"]),
        ("", &["vary", "at least one"]),
    ];
    for (body, wanted) in cases {
        let e = error_of(body);
        assert!(!e.contains('\n'), "one line: {e}");
        for w in *wanted {
            assert!(e.contains(w), "{body:?}: {e:?} lacks {w:?}");
        }
    }
    let e = Sweep::new(
        SweepFile::from_toml_str("name='t'\nbase='paper'\nstages=['IV']\n[[vary]]\nkey='tip_pid.kp'\nvalues=[1.0]").unwrap(),
        space_robot::Scenario::paper(),
        &Default::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("stages[0] = IV"), "{e}");
}

#[test]
fn the_printed_example_and_the_shipped_campaigns_are_valid() {
    let ex = Sweep::new(SweepFile::from_toml_str(campaign::EXAMPLE).unwrap(), space_robot::Scenario::paper(), &Default::default()).unwrap();
    assert_eq!(ex.case_count(), 16);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let grid = Sweep::from_file(&root.join("hexagon-grid.toml"), &Default::default()).unwrap();
    assert_eq!(grid.case_count(), 400);
    // The grid holds the paper's position (0.90, 0.72) within half a step (0.0079 m).
    let near = (0..400).map(|i| grid.case(i)).any(|c| {
        let x = campaign::as_number(&c.values[0].1).unwrap();
        let y = campaign::as_number(&c.values[1].1).unwrap();
        (x - 0.90).abs() < 0.008 && (y - 0.72).abs() < 0.008
    });
    assert!(near);
    let mc = Sweep::from_file(&root.join("gains-masses-monte-carlo.toml"), &Default::default()).unwrap();
    assert_eq!(mc.case_count(), 100);
}

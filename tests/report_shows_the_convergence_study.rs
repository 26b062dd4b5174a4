//! Guards `xcheck compare --convergence S`: the report embeds the convergence study to the
//! rigid model as a figure whose caption states the orders that `xcheck bench --convergence`
//! measures for the same stage and span, and a bad span is refused up front.

use std::path::{Path, PathBuf};

use crate::run_xcheck::output as xcheck;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("xcheck-conv-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The paper scenario cut to 1 s with one stage, III, as it starts.
fn short(dir: &Path) -> PathBuf {
    let paper = String::from_utf8(xcheck(&["scenario"]).stdout).unwrap();
    assert!(paper.contains("duration = 60.0"), "the paper scenario changed; adapt this test");
    let head = paper[..paper.find("[[stages]]").unwrap()].replace("duration = 60.0", "duration = 1.0");
    let path = dir.join("short.toml");
    std::fs::write(&path, head + "[[stages]]\nname = \"III\"\nschedule = [{ time = 0.0, active = [1, 4] }]\n").unwrap();
    path
}

#[test]
fn the_report_embeds_the_convergence_study_with_its_orders() {
    let dir = scratch("embed");
    let scenario = short(&dir);
    let sc = scenario.to_str().unwrap();
    let out = dir.join("out");
    let o = xcheck(&[
        "--quiet",
        "compare",
        "--scenario",
        sc,
        "--models",
        "rigid,bondgraph",
        "--out",
        out.to_str().unwrap(),
        "--convergence",
        "0.5",
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", String::from_utf8_lossy(&o.stderr));
    // The page escapes text as HTML (`/` as `&#x2f;`); read it back as text.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap().replace("&#x2f;", "/").replace("&#x27;", "'");

    // The same study by the bench command: its fitted orders must be those in the caption.
    let bench = dir.join("bench");
    let o = xcheck(&["--quiet", "bench", "--scenario", sc, "--convergence", "0.5", "--out", bench.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let study: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(bench.join("convergence.json")).unwrap()).unwrap();
    let (pad, rapier) = (study["pad_order"].as_f64().unwrap(), study["rapier_order"].as_f64().unwrap());
    let caption = format!("falls with order {pad:.2} in 1/K");
    assert!(html.contains(&caption), "the page lacks {caption:?}");
    assert!(html.contains(&format!("order {rapier:.2} in dt")), "the page lacks Rapier's order {rapier:.2}");
    // model.md: stiffer pads approach the rigid model, so the order in 1/K is positive.
    assert!(pad > 0.5, "pad order {pad}");
    assert!(html.matches("<svg").count() > 1 && html.contains("Convergence to the rigid reference"));
}

#[test]
fn a_bad_convergence_span_exits_2_before_any_run() {
    let dir = scratch("bad");
    let scenario = short(&dir);
    for bad in ["0", "-1", "NaN", "inf", "1e300", "2.0"] {
        let out = dir.join(format!("out-{bad}"));
        let o =
            xcheck(&["compare", "--scenario", scenario.to_str().unwrap(), "--out", out.to_str().unwrap(), &format!("--convergence={bad}")]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("--convergence") && err.trim().lines().count() == 1, "{bad}: {err}");
        assert!(!out.join("report.html").exists());
    }
}

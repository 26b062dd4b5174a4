//! The comparison as a few lines per stage for a terminal (`xcheck compare`'s summary).

use std::fmt::Write as _;

use judge::{Criterion, StageComparison, StageResult};
use space_robot::intervals::describe;

use crate::page::{RunRef, runs};

/// A few lines per stage for a terminal: verdict, each model's numbers, each pair's
/// criteria and each model's conservation.
pub fn text_summary(results: &[StageResult]) -> String {
    let mut s = String::new();
    for r in results {
        let verdict = if r.agree() { "agree" } else { "DISAGREE" };
        let _ = writeln!(s, "stage {}: {verdict} (reference {}){}", r.stage, r.reference().id, r.audit_note());
        let _ = writeln!(
            s,
            "  {:<11} {:>10} {:>10} {:>10} {:>10}  collision intervals: pseudo (joints) / pseudo (arm) / exact",
            "model", "rms err m", "max err m", "max |P|", "max |L|"
        );
        runs(r).iter().for_each(|run| run_line(&mut s, run));
        r.pairs.iter().for_each(|c| pair_lines(&mut s, c));
        let _ = writeln!(s, "  momentum conservation:");
        r.runs.iter().flat_map(|m| &m.conservation).for_each(|k| criterion_line(&mut s, k));
    }
    s
}

/// One model's line: its tracking errors, momentum drifts and collision intervals.
fn run_line(s: &mut String, run: &RunRef) {
    let sum = run.summary;
    let f = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.2e}"));
    let iv: Vec<String> = sum
        .obstacles
        .iter()
        .map(|o| format!("{}: {} / {} / {}", o.name, describe(&o.pseudo), describe(&o.pseudo_arm), describe(&o.clearance)))
        .collect();
    let _ = writeln!(
        s,
        "  {:<11} {:>10} {:>10} {:>10} {:>10}  {}",
        run.label,
        format!("{:.2e}", sum.tracking_rms),
        format!("{:.2e}", sum.tracking_max),
        f(sum.max_linear_momentum),
        f(sum.max_angular_momentum),
        iv.join("; ")
    );
}

/// One pair's verdict line (where tracking was lost, where the tips part), then its criteria.
fn pair_lines(s: &mut String, c: &StageComparison) {
    let _ = write!(s, "  {}: {}", c.label(), if c.agree { "agree" } else { "DISAGREE" });
    if let Some(t) = c.tracking_lost_at {
        let _ = write!(s, "; tracking lost at {t:.2} s ({}), judged up to then", c.tracking_lost_by.as_deref().unwrap_or(""));
    }
    if let Some(t) = c.parted_at {
        let _ = write!(s, "; tips part from {t:.2} s");
    }
    s.push('\n');
    c.criteria.iter().for_each(|k| criterion_line(s, k));
}

/// One criterion's line: ok, n/j (not judged) or FAIL, its value against its tolerance.
fn criterion_line(s: &mut String, k: &Criterion) {
    let v = k.value.map_or("—".to_string(), |v| format!("{v:.3e}"));
    let mark = if k.pass {
        "ok  "
    } else if k.not_judged {
        "n/j "
    } else {
        "FAIL"
    };
    let _ = writeln!(s, "    {} {:<55} {:>10} ≤ {:<8} {}  {}", mark, k.name, v, k.tolerance, k.unit, k.detail);
}

//! `report.html`: one self-contained page (no external file, script or font) with, per
//! stage, the verdict, the criteria table with pass/fail, a summary table of both runs,
//! the collision audit of each run and the plots as inline SVG.

use std::fmt::Write as _;

use space_robot::Scenario;
use space_robot::intervals::{Interval, describe};

use crate::animation::xml_escape;
use crate::audit::AuditReport;
use crate::harness::StageResult;
use crate::plots::Plot;

const STYLE: &str = r#"
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 24px; color: #222; max-width: 1100px; }
h1 { font-size: 24px; } h2 { font-size: 20px; border-bottom: 2px solid #ccc; padding-bottom: 4px; margin-top: 36px; }
h3 { font-size: 16px; margin-top: 22px; }
table { border-collapse: collapse; margin: 8px 0 16px 0; font-size: 13px; }
th, td { border: 1px solid #bbb; padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.pass { background: #dff5df; color: #145214; font-weight: bold; }
.fail { background: #fbdcdc; color: #8a1111; font-weight: bold; }
.verdict { font-size: 16px; padding: 6px 10px; display: inline-block; border-radius: 4px; }
figure { margin: 12px 0 24px 0; } figcaption { font-size: 13px; color: #555; margin-top: 4px; }
svg { max-width: 100%; height: auto; }
.note { font-size: 13px; color: #444; }
"#;

fn fmt_val(v: Option<f64>) -> String {
    match v {
        Some(0.0) => "0".into(),
        Some(x) if x.abs() >= 1e-2 && x.abs() < 1e4 => format!("{x:.4}"),
        Some(x) => format!("{x:.3e}"),
        None => "—".into(),
    }
}

fn opt_t(t: Option<f64>) -> String {
    t.map_or("—".into(), |t| format!("{t:.2} s"))
}

fn ivs(iv: &[Interval]) -> String {
    xml_escape(&describe(iv))
}

fn pass_cell(p: bool) -> &'static str {
    if p { r#"<td class="pass">pass</td>"# } else { r#"<td class="fail">FAIL</td>"# }
}

/// The whole page. `plots[i]` are the static plots and the animation of `results[i]`.
pub fn html(scenario: &Scenario, results: &[StageResult], plots: &[(Vec<Plot>, String)]) -> String {
    let all = !results.is_empty() && results.iter().all(|r| r.agree());
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>xcheck compare: {}</title><style>{STYLE}</style></head><body>",
        xml_escape(&scenario.name)
    );
    let _ = write!(h, "<h1>Bond graph vs Rapier — scenario “{}”</h1>", xml_escape(&scenario.name));
    let _ = write!(
        h,
        r#"<p><span class="verdict {}">{}</span></p>"#,
        if all { "pass" } else { "fail" },
        if all { "The models agree on every stage (within the judged windows)." } else { "The models disagree on at least one stage." }
    );
    // Overview.
    h.push_str("<table><tr><th>stage</th><th>verdict</th><th>judged until</th><th>tracking lost</th><th>models part at</th><th>failing criteria</th></tr>");
    for r in results {
        let c = &r.comparison;
        let _ = write!(
            h,
            "<tr><td><a href=\"#stage-{0}\">{0}</a></td>{1}<td class=\"num\">{2:.2} s</td><td>{3}</td><td>{4}</td><td>{5}</td></tr>",
            xml_escape(&r.stage),
            pass_cell(c.agree),
            c.judged_until,
            c.tracking_lost_at.map_or("no".into(), |t| format!("{t:.2} s ({})", c.tracking_lost_by.as_deref().unwrap_or(""))),
            opt_t(c.parted_at),
            xml_escape(&c.failing().join("; "))
        );
    }
    h.push_str("</table>");
    h.push_str(r#"<p class="note">SPEC §7 tolerances: tip 1 mm, joint angles 0.1°, interval ends ±0.1 s (intervals merged across gaps &lt; 0.1 s), momentum 1e-6 (bond graph) and 1e-3 (Rapier). A stage that loses tracking (tip more than 1 cm from the reference, in either model) is judged only up to that sample (SPEC §8).</p>"#);

    for (r, (figs, anim)) in results.iter().zip(plots) {
        let c = &r.comparison;
        let _ = write!(h, "<h2 id=\"stage-{0}\">Stage {0}</h2>", xml_escape(&r.stage));
        let sched: Vec<String> = r.schedule.iter().map(|(t, p)| format!("{t} s: {{{}, {}}}", p[0], p[1])).collect();
        let _ = write!(h, "<p>Schedule: {}. ", xml_escape(&sched.join("; ")));
        if c.cut_short {
            let _ = write!(
                h,
                "Tracking lost at <b>{:.2} s</b> ({}); agreement judged up to then. ",
                c.judged_until,
                c.tracking_lost_by.as_deref().unwrap_or("")
            );
        }
        match c.parted_at {
            Some(t) => {
                let _ = write!(
                    h,
                    "The tips differ by more than the tolerance from <b>{t:.2} s</b> on (max {:.3e} m over the run).",
                    c.max_tip_difference_full_run
                );
            }
            None => {
                let _ = write!(h, "The tips stay within the tolerance over the whole run (max {:.3e} m).", c.max_tip_difference_full_run);
            }
        }
        h.push_str("</p>");

        h.push_str("<h3>Criteria</h3><table><tr><th>criterion</th><th>value</th><th>tolerance</th><th>unit</th><th>worst at</th><th>result</th><th>detail</th></tr>");
        for k in &c.criteria {
            let _ = write!(
                h,
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td>{}<td>{}</td></tr>",
                xml_escape(&k.name),
                fmt_val(k.value),
                fmt_val(Some(k.tolerance)),
                xml_escape(&k.unit),
                opt_t(k.at),
                pass_cell(k.pass),
                xml_escape(&k.detail)
            );
        }
        h.push_str("</table>");

        h.push_str("<h3>Runs</h3><table><tr><th></th><th>bond graph</th><th>Rapier</th></tr>");
        let (a, b) = (&r.bondgraph, &r.rapier);
        let (sa, sb) = (&r.bondgraph_summary, &r.rapier_summary);
        let row = |h: &mut String, name: &str, x: String, y: String| {
            let _ = write!(h, "<tr><th>{name}</th><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>", xml_escape(&x), xml_escape(&y));
        };
        row(&mut h, "method", a.method.clone(), b.method.clone());
        row(&mut h, "steps", a.stats.steps.to_string(), b.stats.steps.to_string());
        row(
            &mut h,
            "rhs / Jacobian evals",
            format!("{} / {}", a.stats.rhs_evals, a.stats.jacobian_evals),
            format!("{} / {}", b.stats.rhs_evals, b.stats.jacobian_evals),
        );
        row(&mut h, "wall time", format!("{:.3} s", a.stats.wall_time), format!("{:.3} s", b.stats.wall_time));
        row(&mut h, "tracking error RMS", format!("{:.3e} m", sa.tracking_rms), format!("{:.3e} m", sb.tracking_rms));
        row(&mut h, "tracking error max", format!("{:.3e} m", sa.tracking_max), format!("{:.3e} m", sb.tracking_max));
        row(&mut h, "tracking lost at", opt_t(sa.tracking_lost_at), opt_t(sb.tracking_lost_at));
        row(&mut h, "max |p|", fmt_val(sa.max_linear_momentum) + " kg m/s", fmt_val(sb.max_linear_momentum) + " kg m/s");
        row(&mut h, "max |L|", fmt_val(sa.max_angular_momentum) + " kg m²/s", fmt_val(sb.max_angular_momentum) + " kg m²/s");
        for (oa, ob) in sa.obstacles.iter().zip(&sb.obstacles) {
            row(&mut h, &format!("{}: pseudo &lt; 0 (joints)", oa.name), describe(&oa.pseudo), describe(&ob.pseudo));
            row(&mut h, &format!("{}: pseudo &lt; 0 (arm)", oa.name), describe(&oa.pseudo_arm), describe(&ob.pseudo_arm));
            row(&mut h, &format!("{}: clearance &lt; 0", oa.name), describe(&oa.clearance), describe(&ob.clearance));
            row(
                &mut h,
                &format!("{}: least clearance", oa.name),
                format!("{:.4} m", oa.min_clearance),
                format!("{:.4} m", ob.min_clearance),
            );
        }
        h.push_str("</table>");

        h.push_str("<h3>Exact collision audit</h3>");
        audit_table(&mut h, &r.bondgraph_audit, &r.rapier_audit);

        for p in figs {
            let _ = write!(h, "<figure>{}<figcaption>{}</figcaption></figure>", strip_xml_decl(&p.svg), xml_escape(&p.title));
        }
        let _ =
            write!(h, "<figure>{anim}<figcaption>Stage {}: animation of both arms (loops).</figcaption></figure>", xml_escape(&r.stage));
    }
    h.push_str("</body></html>\n");
    h
}

fn audit_table(h: &mut String, a: &AuditReport, b: &AuditReport) {
    h.push_str("<table><tr><th></th><th>bond graph</th><th>Rapier</th></tr>");
    let row = |h: &mut String, name: String, x: String, y: String| {
        let _ = write!(h, "<tr><th>{}</th><td>{x}</td><td>{y}</td></tr>", xml_escape(&name));
    };
    for (oa, ob) in a.obstacles.iter().zip(&b.obstacles) {
        row(h, format!("{}: contacts (exact, continuous)", oa.name), ivs(&oa.contacts), ivs(&ob.contacts));
        row(
            h,
            format!("{}: least clearance", oa.name),
            format!("{:.4} m at {:.2} s ({})", oa.min_clearance, oa.min_at, crate::audit::body_label(oa.closest_body)),
            format!("{:.4} m at {:.2} s ({})", ob.min_clearance, ob.min_at, crate::audit::body_label(ob.closest_body)),
        );
        row(h, format!("{}: barrier (arm) < 0", oa.name), ivs(&oa.barrier.barrier), ivs(&ob.barrier.barrier));
        row(h, format!("{}: barrier false alarms", oa.name), ivs(&oa.barrier.false_alarms), ivs(&ob.barrier.false_alarms));
        row(h, format!("{}: barrier misses", oa.name), ivs(&oa.barrier.misses), ivs(&ob.barrier.misses));
        let between = |o: &crate::audit::ObstacleAudit| o.bodies.iter().map(|b| b.between_samples.len()).sum::<usize>().to_string();
        row(h, format!("{}: contacts found only between samples", oa.name), between(oa), between(ob));
    }
    let self_min = |r: &AuditReport| {
        r.min_self_clearance.as_ref().map_or("—".into(), |(c, l, t)| xml_escape(&format!("{c:.4} m ({l}) at {t:.2} s")))
    };
    row(h, "self-collision (non-adjacent bodies)".into(), ivs(&a.self_contacts), ivs(&b.self_contacts));
    row(h, "least self-clearance".into(), self_min(a), self_min(b));
    let cs = |r: &AuditReport| {
        let c = &r.continuous;
        format!(
            "{} intervals, {} certified at once, {} casts ({} hits, {} confirmed), {} found, {} unresolved",
            c.intervals, c.certified_at_once, c.casts, c.cast_hits, c.cast_hits_confirmed, c.contacts_found, c.unresolved
        )
    };
    row(h, "between-sample check".into(), cs(a), cs(b));
    h.push_str("</table>");
}

/// An SVG document without its XML declaration, for inlining in HTML.
fn strip_xml_decl(svg: &str) -> &str {
    let s = svg.trim_start();
    if s.starts_with("<?xml") { s.find("?>").map_or(s, |i| &s[i + 2..]) } else { s }
}

/// A few lines per stage for a terminal: verdict, cutoff, failing criteria.
pub fn text_summary(results: &[StageResult]) -> String {
    let mut s = String::new();
    for r in results {
        let c = &r.comparison;
        let _ = write!(s, "stage {}: {}", r.stage, if c.agree { "agree" } else { "DISAGREE" });
        if let Some(t) = c.tracking_lost_at {
            let _ = write!(s, "; tracking lost at {t:.2} s ({}), judged up to then", c.tracking_lost_by.as_deref().unwrap_or(""));
        }
        if let Some(t) = c.parted_at {
            let _ = write!(s, "; models part from {t:.2} s");
        }
        s.push('\n');
        let _ = writeln!(
            s,
            "  {:<11} {:>10} {:>10} {:>10} {:>10}  collision intervals: pseudo (joints) / pseudo (arm) / exact",
            "model", "rms err m", "max err m", "max |P|", "max |L|"
        );
        for (label, sum) in [("bond graph", &r.bondgraph_summary), ("rapier", &r.rapier_summary)] {
            let f = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.2e}"));
            let iv: Vec<String> = sum
                .obstacles
                .iter()
                .map(|o| format!("{}: {} / {} / {}", o.name, describe(&o.pseudo), describe(&o.pseudo_arm), describe(&o.clearance)))
                .collect();
            let _ = writeln!(
                s,
                "  {:<11} {:>10} {:>10} {:>10} {:>10}  {}",
                label,
                format!("{:.2e}", sum.tracking_rms),
                format!("{:.2e}", sum.tracking_max),
                f(sum.max_linear_momentum),
                f(sum.max_angular_momentum),
                iv.join("; ")
            );
        }
        for k in &c.criteria {
            let v = k.value.map_or("—".to_string(), |v| format!("{v:.3e}"));
            let _ = writeln!(
                s,
                "  {} {:<55} {:>10} ≤ {:<8} {}  {}",
                if k.pass { "ok  " } else { "FAIL" },
                k.name,
                v,
                k.tolerance,
                k.unit,
                k.detail
            );
        }
    }
    s
}

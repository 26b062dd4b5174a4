//! An animated SVG of both arms moving (SMIL `<animate>`, no script), written by hand as a
//! string so the page stays self-contained: obstacles with their barrier circles, the
//! reference, the base and the arm of each model, the active joints ringed, and a time bar
//! with the schedule's switches. It plays at a quarter of real time, looping.

use std::fmt::Write as _;

use space_robot::Model;
use space_robot::math::{Real, Vec2};
use space_robot::robot::Kinematics;
use space_robot::trajectory::Row;

use crate::plots::{arm_points, decimate};
use judge::StageResult;

/// One frame of one arm: joint points (j1..jn, tip), base corners, active pair.
type Frame = (Vec<Vec2>, Vec<Vec2>, [usize; 2]);

/// Most frames per model.
const MAX_FRAMES: usize = 300;

fn pts(p: &[Vec2]) -> String {
    p.iter().map(|v| format!("{:.4},{:.4}", v.x, v.y)).collect::<Vec<_>>().join(" ")
}

/// The animated SVG of a stage.
pub fn animated_svg(model: &Model, r: &StageResult) -> String {
    let mut kin = Kinematics::new(model.robot.n);
    let runs: Vec<(&[Row], String, f64)> = r
        .runs
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let (c, w) = crate::palette::run_style(i);
            (m.output.trajectory.rows.as_slice(), format!("rgb({},{},{})", c.0, c.1, c.2), 1.5 * w as f64)
        })
        .collect();
    // Frames and bounds.
    let (mut x0, mut x1, mut y0, mut y1) = (Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY);
    let mut add = |p: &Vec2| {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y0 = y0.min(p.y);
        y1 = y1.max(p.y);
    };
    let mut frames: Vec<Vec<Frame>> = Vec::new();
    for (rows, _, _) in &runs {
        let f: Vec<_> = decimate(rows, MAX_FRAMES)
            .into_iter()
            .map(|row| {
                let (p, sq) = arm_points(model, &mut kin, row);
                (p, sq, row.active)
            })
            .collect();
        for (p, sq, _) in &f {
            p.iter().chain(sq).for_each(&mut add);
        }
        frames.push(f);
    }
    // The frame times, for the moving obstacles.
    let times: Vec<Real> = decimate(runs[0].0, MAX_FRAMES).iter().map(|r| r.t).collect();
    for o in &model.obstacles {
        for &t in if o.motion.is_static() { &times[..1] } else { &times[..] } {
            add(&(o.center_at(t) + Vec2::repeat(o.barrier_radius)));
            add(&(o.center_at(t) - Vec2::repeat(o.barrier_radius)));
        }
    }
    for row in decimate(runs[0].0, 200) {
        add(&row.reference);
    }
    let pad = 0.08 * (x1 - x0).max(y1 - y0);
    let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
    let (w_m, h_m) = (x1 - x0, y1 - y0);
    let width = 900.0;
    let scale = width / w_m;
    let height = h_m * scale;
    let bar = 50.0;
    let end = runs[0].0.last().map_or(0.0, |x| x.t);
    let dur = (end / 4.0).max(2.0);
    let n_frames = frames[0].len();

    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{:.0}" viewBox="0 0 {width:.0} {:.0}" font-family="DejaVu Sans, sans-serif">"#,
        height + bar,
        height + bar
    );
    let _ = write!(s, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    // World group: metres, y up.
    let _ = write!(s, r#"<g transform="translate({:.3},{:.3}) scale({scale:.3},{:.3})">"#, -x0 * scale, y1 * scale, -scale);
    let lw = 1.0 / scale; // one pixel in metres
    for (i, o) in model.obstacles.iter().enumerate() {
        let c = crate::palette::OBSTACLE_COLORS[i % crate::palette::OBSTACLE_COLORS.len()];
        let col = format!("rgb({},{},{})", c.0, c.1, c.2);
        let v: Vec<Vec2> = o.world_vertices().collect();
        if o.motion.is_static() {
            let _ = write!(s, r#"<polygon points="{}" fill="{col}" fill-opacity="0.5"/>"#, pts(&v));
        } else {
            // Moving: the shape's points and the barrier's centre animated frame by frame,
            // at the arm's frame times.
            let shapes = times.iter().map(|&t| pts(&o.world_vertices_at(t).collect::<Vec<_>>())).collect::<Vec<_>>().join(";");
            let _ = write!(
                s,
                r#"<polygon points="{}" fill="{col}" fill-opacity="0.5"><animate attributeName="points" dur="{dur:.3}s" repeatCount="indefinite" values="{shapes}"/></polygon>"#,
                pts(&v)
            );
        }
        let _ = write!(
            s,
            r#"<circle cx="{:.4}" cy="{:.4}" r="{:.4}" fill="none" stroke="{col}" stroke-width="{:.4}" stroke-dasharray="{:.4} {:.4}">"#,
            o.center.x,
            o.center.y,
            o.barrier_radius,
            2.0 * lw,
            6.0 * lw,
            4.0 * lw
        );
        if !o.motion.is_static() {
            for (attr, f) in [("cx", 0usize), ("cy", 1)] {
                let values = times.iter().map(|&t| format!("{:.4}", o.center_at(t)[f])).collect::<Vec<_>>().join(";");
                let _ = write!(s, r#"<animate attributeName="{attr}" dur="{dur:.3}s" repeatCount="indefinite" values="{values}"/>"#);
            }
        }
        let _ = write!(s, "</circle>");
    }
    let reference: Vec<Vec2> = decimate(runs[0].0, 400).iter().map(|r| r.reference).collect();
    let _ = write!(
        s,
        r##"<polyline points="{}" fill="none" stroke="#2ca02c" stroke-width="{:.4}" stroke-opacity="0.6"/>"##,
        pts(&reference),
        4.0 * lw
    );
    for ((rows, color, thick), f) in runs.iter().zip(&frames) {
        let tip: Vec<Vec2> = decimate(rows, 400).iter().map(|r| r.tip).collect();
        let _ =
            write!(s, r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="{:.4}" stroke-opacity="0.35"/>"#, pts(&tip), lw);
        let anim =
            |values: String| format!(r#"<animate attributeName="points" dur="{dur:.3}s" repeatCount="indefinite" values="{values}"/>"#);
        let sq_vals = f.iter().map(|(_, sq, _)| pts(sq)).collect::<Vec<_>>().join(";");
        let arm_vals = f.iter().map(|(p, _, _)| pts(p)).collect::<Vec<_>>().join(";");
        let (sq0, arm0) = (pts(&f[0].1), pts(&f[0].0));
        let _ = write!(
            s,
            r#"<polygon points="{sq0}" fill="{color}" fill-opacity="0.12" stroke="{color}" stroke-width="{:.4}">{}</polygon>"#,
            2.0 * lw,
            anim(sq_vals)
        );
        let _ = write!(
            s,
            r#"<polyline points="{arm0}" fill="none" stroke="{color}" stroke-opacity="0.8" stroke-linejoin="round" stroke-width="{:.4}">{}</polyline>"#,
            thick * lw,
            anim(arm_vals)
        );
        for slot in 0..2 {
            let xs = f.iter().map(|(p, _, a)| format!("{:.4}", p[a[slot] - 1].x)).collect::<Vec<_>>().join(";");
            let ys = f.iter().map(|(p, _, a)| format!("{:.4}", p[a[slot] - 1].y)).collect::<Vec<_>>().join(";");
            let p0 = f[0].0[f[0].2[slot] - 1];
            let _ = write!(
                s,
                r#"<circle cx="{:.4}" cy="{:.4}" r="{:.4}" fill="none" stroke="{color}" stroke-width="{:.4}"><animate attributeName="cx" dur="{dur:.3}s" repeatCount="indefinite" values="{xs}"/><animate attributeName="cy" dur="{dur:.3}s" repeatCount="indefinite" values="{ys}"/></circle>"#,
                p0.x,
                p0.y,
                9.0 * lw,
                2.0 * lw
            );
        }
    }
    s.push_str("</g>");
    // Time bar.
    let (bx0, bx1, by) = (40.0, width - 40.0, height + 25.0);
    let _ = write!(s, r##"<line x1="{bx0}" y1="{by:.1}" x2="{bx1}" y2="{by:.1}" stroke="#444" stroke-width="2"/>"##);
    let tx = |t: Real| bx0 + (bx1 - bx0) * if end > 0.0 { t / end } else { 0.0 };
    for &(t, pair) in &r.schedule {
        let _ = write!(
            s,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444"/><text x="{x:.1}" y="{:.1}" font-size="11">{{{}, {}}} @ {t} s</text>"##,
            by - 8.0,
            by + 8.0,
            by - 11.0,
            pair[0],
            pair[1],
            x = tx(t)
        );
    }
    let _ = write!(
        s,
        r##"<circle cx="{bx0}" cy="{by:.1}" r="6" fill="#000"><animate attributeName="cx" dur="{dur:.3}s" repeatCount="indefinite" values="{bx0};{bx1}"/></circle>"##
    );
    let _ = write!(
        s,
        r##"<text x="{bx0}" y="{:.1}" font-size="11">0 s</text><text x="{:.1}" y="{:.1}" font-size="11">{end:.0} s</text>"##,
        by + 20.0,
        bx1 - 20.0,
        by + 20.0
    );
    let _ = write!(
        s,
        r##"<text x="10" y="20" font-size="14">Stage {}: {} (thickest first), active joints ringed; {n_frames} frames, ×{:.0} speed</text>"##,
        xml_escape(&r.stage),
        xml_escape(&r.runs.iter().map(|m| m.id.as_str()).collect::<Vec<_>>().join(", ")),
        end / dur
    );
    s.push_str("</svg>");
    s
}

/// Escapes text for XML/HTML, in text and in quoted attributes.
///
/// ```
/// assert_eq!(report::animation::xml_escape("<a b='c'>&\""), "&lt;a b=&apos;c&apos;&gt;&amp;&quot;");
/// ```
pub fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}

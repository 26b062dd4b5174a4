//! An animated SVG of every arm moving (SMIL `<animate>`, no script), self-contained:
//! obstacles with their barrier circles, the reference, the base and the arm of each model,
//! the active joints ringed, and a time bar with the schedule's switches. It plays at a
//! quarter of real time, looping.

use space_robot::Model;
use space_robot::math::{Real, Vec2};
use space_robot::robot::Kinematics;
use space_robot::trajectory::Row;

use crate::palette::{OBSTACLE_COLORS, REF_COLOR, run_style};
use crate::plots::{arm_points, decimate};
use crate::svg::{Svg, points, rgb, values};
use judge::StageResult;

/// One frame of one arm: joint points (j1..jn, tip), base corners, active pair.
type Frame = (Vec<Vec2>, Vec<Vec2>, [usize; 2]);

/// Most frames per model.
const MAX_FRAMES: usize = 300;
/// Width of the picture, px; the time bar below the world is `BAR` px high.
const WIDTH: Real = 900.0;
const BAR: Real = 50.0;

/// One run drawn: its rows, colour, line width (px) and frames.
struct Arm<'r> {
    rows: &'r [Row],
    color: String,
    thick: Real,
    frames: Vec<Frame>,
}

/// What the picture shows and where: the arms, the frame times, the world's bounds in
/// metres, the scale, and the loop.
struct Scene<'r> {
    arms: Vec<Arm<'r>>,
    times: Vec<Real>,
    /// x0, x1, y0, y1, m.
    bounds: [Real; 4],
    /// px per m.
    scale: Real,
    /// Height of the world, px.
    height: Real,
    /// The stage's last time, s, and the loop's length, s.
    end: Real,
    dur: Real,
}

impl<'r> Scene<'r> {
    /// The frames of every run of `r` and the bounds that hold them, the obstacles (at every
    /// frame time when moving) and the reference, padded by 8 %.
    fn of(model: &Model, r: &'r StageResult) -> Self {
        let mut kin = Kinematics::new(model.robot.n);
        let mut arms: Vec<Arm> = r.runs.iter().enumerate().map(|(i, m)| arm(model, &mut kin, i, &m.output.trajectory.rows)).collect();
        let first = arms[0].rows;
        let times: Vec<Real> = decimate(first, MAX_FRAMES).iter().map(|r| r.t).collect();
        let mut seen: Vec<Vec2> =
            arms.iter_mut().flat_map(|a| a.frames.iter().flat_map(|(p, sq, _)| p.iter().chain(sq).copied())).collect();
        for o in &model.obstacles {
            for &t in if o.motion.is_static() { &times[..1] } else { &times[..] } {
                seen.push(o.center_at(t) + Vec2::repeat(o.barrier_radius));
                seen.push(o.center_at(t) - Vec2::repeat(o.barrier_radius));
            }
        }
        seen.extend(decimate(first, 200).iter().map(|row| row.reference));
        let fold = |f: fn(Real, Real) -> Real, start: Real, c: fn(&Vec2) -> Real| seen.iter().map(c).fold(start, f);
        let (x0, x1) = (fold(Real::min, Real::INFINITY, |p| p.x), fold(Real::max, Real::NEG_INFINITY, |p| p.x));
        let (y0, y1) = (fold(Real::min, Real::INFINITY, |p| p.y), fold(Real::max, Real::NEG_INFINITY, |p| p.y));
        let pad = 0.08 * (x1 - x0).max(y1 - y0);
        let bounds = [x0 - pad, x1 + pad, y0 - pad, y1 + pad];
        let scale = WIDTH / (bounds[1] - bounds[0]);
        let end = first.last().map_or(0.0, |x| x.t);
        Scene { arms, times, bounds, scale, height: (bounds[3] - bounds[2]) * scale, end, dur: (end / 4.0).max(2.0) }
    }

    /// One pixel, m.
    fn px(&self) -> Real {
        1.0 / self.scale
    }
}

/// Run `i`'s frames and style.
fn arm<'r>(model: &Model, kin: &mut Kinematics, i: usize, rows: &'r [Row]) -> Arm<'r> {
    let (c, w) = run_style(i);
    let frames = decimate(rows, MAX_FRAMES)
        .into_iter()
        .map(|row| {
            let (p, sq) = arm_points(model, kin, row);
            (p, sq, row.active)
        })
        .collect();
    Arm { rows, color: rgb(c), thick: 1.5 * w as Real, frames }
}

/// The animated SVG of a stage.
pub fn animated_svg(model: &Model, r: &StageResult) -> String {
    let sc = Scene::of(model, r);
    let mut svg = Svg::new(sc.dur);
    let (w, h) = (format!("{WIDTH:.0}"), format!("{:.0}", sc.height + BAR));
    let view = format!("0 0 {w} {h}");
    let xmlns = "http://www.w3.org/2000/svg";
    let font = "DejaVu Sans, sans-serif";
    svg.open("svg", &[("xmlns", &xmlns), ("width", &w), ("height", &h), ("viewBox", &view), ("font-family", &font)]);
    svg.leaf("rect", &[("width", &"100%"), ("height", &"100%"), ("fill", &"#ffffff")]);
    // The world: metres, y up.
    let [x0, _, _, y1] = sc.bounds;
    let world = format!("translate({:.3},{:.3}) scale({:.3},{:.3})", -x0 * sc.scale, y1 * sc.scale, sc.scale, -sc.scale);
    svg.open("g", &[("transform", &world)]);
    for (i, o) in model.obstacles.iter().enumerate() {
        obstacle(&mut svg, &sc, o, &rgb(OBSTACLE_COLORS[i % OBSTACLE_COLORS.len()]));
    }
    let reference: Vec<Vec2> = decimate(sc.arms[0].rows, 400).iter().map(|r| r.reference).collect();
    let (pts, width) = (points(&reference), format!("{:.4}", 4.0 * sc.px()));
    svg.leaf(
        "polyline",
        &[("points", &pts), ("fill", &"none"), ("stroke", &rgb(REF_COLOR)), ("stroke-width", &width), ("stroke-opacity", &"0.6")],
    );
    for a in &sc.arms {
        arm_moving(&mut svg, &sc, a);
    }
    svg.close("g");
    time_bar(&mut svg, &sc, r);
    let ids = r.runs.iter().map(|m| m.id.as_str()).collect::<Vec<_>>().join(", ");
    let n_frames = sc.arms[0].frames.len();
    let title =
        format!("Stage {}: {ids} (thickest first), active joints ringed; {n_frames} frames, ×{:.0} speed", r.stage, sc.end / sc.dur);
    svg.text("text", &[("x", &10), ("y", &20), ("font-size", &14)], &title);
    svg.close("svg");
    svg.finish()
}

/// An obstacle and its dashed barrier circle; a moving one animated at the frame times.
fn obstacle(svg: &mut Svg, sc: &Scene, o: &space_robot::obstacles::Obstacle, col: &str) {
    let v: Vec<Vec2> = o.world_vertices().collect();
    let pts = points(&v);
    let shape: [(&str, &dyn std::fmt::Display); 3] = [("points", &pts), ("fill", &col), ("fill-opacity", &"0.5")];
    let moving = !o.motion.is_static();
    if moving {
        let shapes = values(&sc.times, |&t| points(&o.world_vertices_at(t).collect::<Vec<_>>()));
        svg.animated("polygon", &shape, &[("points", shapes)]);
    } else {
        svg.leaf("polygon", &shape);
    }
    let lw = sc.px();
    let (cx, cy, r) = (format!("{:.4}", o.center.x), format!("{:.4}", o.center.y), format!("{:.4}", o.barrier_radius));
    let (width, dash) = (format!("{:.4}", 2.0 * lw), format!("{:.4} {:.4}", 6.0 * lw, 4.0 * lw));
    let circle: [(&str, &dyn std::fmt::Display); 7] =
        [("cx", &cx), ("cy", &cy), ("r", &r), ("fill", &"none"), ("stroke", &col), ("stroke-width", &width), ("stroke-dasharray", &dash)];
    let centre = |f: usize| values(&sc.times, |&t| format!("{:.4}", o.center_at(t)[f]));
    let animations = if moving { vec![("cx", centre(0)), ("cy", centre(1))] } else { Vec::new() };
    svg.animated("circle", &circle, &animations);
}

/// One run: its tip path, and its base, arm and active joints moving frame by frame.
fn arm_moving(svg: &mut Svg, sc: &Scene, a: &Arm) {
    let lw = sc.px();
    let (f, color) = (&a.frames, a.color.as_str());
    let tip: Vec<Vec2> = decimate(a.rows, 400).iter().map(|r| r.tip).collect();
    let (tip, one) = (points(&tip), format!("{lw:.4}"));
    svg.leaf("polyline", &[("points", &tip), ("fill", &"none"), ("stroke", &color), ("stroke-width", &one), ("stroke-opacity", &"0.35")]);
    let (sq0, arm0, two) = (points(&f[0].1), points(&f[0].0), format!("{:.4}", 2.0 * lw));
    let base = [("points", values(f, |(_, sq, _)| points(sq)))];
    svg.animated(
        "polygon",
        &[("points", &sq0), ("fill", &color), ("fill-opacity", &"0.12"), ("stroke", &color), ("stroke-width", &two)],
        &base,
    );
    let thick = format!("{:.4}", a.thick * lw);
    let joints = [("points", values(f, |(p, _, _)| points(p)))];
    let line: [(&str, &dyn std::fmt::Display); 6] = [
        ("points", &arm0),
        ("fill", &"none"),
        ("stroke", &color),
        ("stroke-opacity", &"0.8"),
        ("stroke-linejoin", &"round"),
        ("stroke-width", &thick),
    ];
    svg.animated("polyline", &line, &joints);
    for slot in 0..2 {
        let at = |c: usize| values(f, |(p, _, act)| format!("{:.4}", p[act[slot] - 1][c]));
        let p0 = f[0].0[f[0].2[slot] - 1];
        let (cx, cy, r) = (format!("{:.4}", p0.x), format!("{:.4}", p0.y), format!("{:.4}", 9.0 * lw));
        let ring: [(&str, &dyn std::fmt::Display); 6] =
            [("cx", &cx), ("cy", &cy), ("r", &r), ("fill", &"none"), ("stroke", &color), ("stroke-width", &two)];
        svg.animated("circle", &ring, &[("cx", at(0)), ("cy", at(1))]);
    }
}

/// The time bar under the world: the schedule's switches and a cursor that loops.
fn time_bar(svg: &mut Svg, sc: &Scene, r: &StageResult) {
    let (bx0, bx1) = (40.0, WIDTH - 40.0);
    let by = sc.height + 25.0;
    let y = |dy: Real| format!("{:.1}", by + dy);
    svg.leaf("line", &[("x1", &bx0), ("y1", &y(0.0)), ("x2", &bx1), ("y2", &y(0.0)), ("stroke", &"#444"), ("stroke-width", &2)]);
    let end = sc.end;
    let tx = |t: Real| format!("{:.1}", bx0 + (bx1 - bx0) * if end > 0.0 { t / end } else { 0.0 });
    for &(t, pair) in &r.schedule {
        let x = tx(t);
        svg.leaf("line", &[("x1", &x), ("y1", &y(-8.0)), ("x2", &x), ("y2", &y(8.0)), ("stroke", &"#444")]);
        svg.text("text", &[("x", &x), ("y", &y(-11.0)), ("font-size", &11)], &format!("{{{}, {}}} @ {t} s", pair[0], pair[1]));
    }
    svg.animated("circle", &[("cx", &bx0), ("cy", &y(0.0)), ("r", &6), ("fill", &"#000")], &[("cx", format!("{bx0};{bx1}"))]);
    svg.text("text", &[("x", &bx0), ("y", &y(20.0)), ("font-size", &11)], "0 s");
    svg.text("text", &[("x", &format!("{:.1}", bx1 - 20.0)), ("y", &y(20.0)), ("font-size", &11)], &format!("{end:.0} s"));
}

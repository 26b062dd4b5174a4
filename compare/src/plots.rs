//! The static plots of one stage, drawn with plotters to SVG (for the HTML page) and PNG:
//!
//! * `tip_path`: tip paths of both models and the reference, the obstacles, their barrier
//!   circles, the arm at a few instants; equal axis scales.
//! * `distances`: pseudo-distance along the arm and exact clearance vs time per obstacle.
//! * `joints`: joint angles vs time, the active pair of each schedule segment shaded.
//! * `drift`: tip difference between the models and both models' momentum drifts (log).
//!
//! Text is drawn with DejaVu Sans, shipped in `assets/` and registered on first use.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use space_robot::Model;
use space_robot::kinematics::Kinematics;
use space_robot::math::{Real, Vec2, rotate};
use space_robot::trajectory::Row;

use crate::error::CompareError;
use crate::harness::StageResult;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers the shipped font as `sans-serif` (idempotent).
pub fn register_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Colour of the bond-graph model in every plot.
pub const BG_COLOR: RGBColor = RGBColor(31, 119, 180);
/// Colour of the Rapier model.
pub const RP_COLOR: RGBColor = RGBColor(214, 39, 40);
/// Colour of the reference.
pub const REF_COLOR: RGBColor = RGBColor(44, 160, 44);
/// Obstacle colours, cycled.
pub const OBSTACLE_COLORS: [RGBColor; 4] =
    [RGBColor(148, 103, 189), RGBColor(140, 86, 75), RGBColor(227, 119, 194), RGBColor(127, 127, 127)];
/// Joint colours, cycled.
const JOINT_COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// A legend entry: a short line in `color`.
pub(crate) fn legend_line(color: RGBColor, width: u32) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(width))
}

/// Draws the legend of `chart` in a framed, nearly opaque box at `pos`.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    pos: SeriesLabelPosition,
    font_size: u32,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(pos)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", font_size))
        .draw()
        .s()
}

/// One rendered plot.
#[derive(Debug, Clone)]
pub struct Plot {
    /// File stem, e.g. `tip_path`.
    pub name: &'static str,
    /// Caption for the report.
    pub title: String,
    /// The SVG document.
    pub svg: String,
    /// The PNG file's bytes, when one was asked for.
    pub png: Option<Vec<u8>>,
}

pub(crate) type DrawResult = Result<(), String>;

pub(crate) trait Ctx<T> {
    fn s(self) -> Result<T, String>;
}
impl<T, E: std::fmt::Display> Ctx<T> for Result<T, E> {
    fn s(self) -> Result<T, String> {
        self.map_err(|e| e.to_string())
    }
}

/// A figure that can be drawn on any plotters backend.
pub(crate) trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

pub(crate) fn render<F: Figure>(fig: &F, name: &'static str, title: String, png: bool) -> Result<Plot, CompareError> {
    register_font();
    let err = |message: String| CompareError::Plot { name: name.into(), message };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, fig.size()).into_drawing_area();
        root.fill(&WHITE).s().map_err(err)?;
        fig.draw(&root).map_err(err)?;
        root.present().s().map_err(err)?;
    }
    let png = if png { Some(png_bytes(fig).map_err(err)?) } else { None };
    Ok(Plot { name, title, svg, png })
}

/// Draws `fig` into an RGB buffer in memory and encodes it as PNG.
fn png_bytes<F: Figure>(fig: &F) -> Result<Vec<u8>, String> {
    let (w, h) = fig.size();
    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).s()?;
        fig.draw(&root)?;
        root.present().s()?;
    }
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    // Per-row filters and best compression: stage I's distances plot takes 40 kB instead of
    // 904 kB with the defaults, for some tens of milliseconds more per plot.
    enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    enc.set_compression(png::Compression::Best);
    enc.write_header().and_then(|mut wr| wr.write_image_data(&rgb)).s()?;
    Ok(out)
}

/// Every static plot of a stage, each with its PNG bytes when `png` is set.
pub fn stage_plots(model: &Model, r: &StageResult, png: bool) -> Result<Vec<Plot>, CompareError> {
    Ok(vec![
        render(&TipPath { model, r }, "tip_path", format!("Stage {}: tip paths, obstacles and the arm", r.stage), png)?,
        render(&Distances { model, r }, "distances", format!("Stage {}: pseudo-distance and exact clearance", r.stage), png)?,
        render(&Joints { r }, "joints", format!("Stage {}: joint angles and the active pair", r.stage), png)?,
        render(&Drift { r }, "drift", format!("Stage {}: model difference and momentum drift", r.stage), png)?,
    ])
}

/// Every k-th row so that at most `max` remain (the last row always kept).
pub fn decimate(rows: &[Row], max: usize) -> Vec<&Row> {
    let step = rows.len().div_ceil(max.max(1)).max(1);
    let mut v: Vec<&Row> = rows.iter().step_by(step).collect();
    if let Some(last) = rows.last()
        && !std::ptr::eq(*v.last().unwrap_or(&last), last)
    {
        v.push(last);
    }
    v
}

/// Joint points (base CM first, then j1..jn and the tip) and the base square's corners.
pub fn arm_points(model: &Model, kin: &mut Kinematics, row: &Row) -> (Vec<Vec2>, Vec<Vec2>) {
    kin.update(&model.robot, row.base, row.phi, &row.q);
    let (w, h) = (model.robot.base_size[0] / 2.0, model.robot.base_size[1] / 2.0);
    let square = [(-w, -h), (w, -h), (w, h), (-w, h)].iter().map(|&(x, y)| row.base + rotate(Vec2::new(x, y), row.phi)).collect();
    (kin.points.clone(), square)
}

/// Times of the instants at which the arm is drawn: start, schedule switches, end.
fn instants(r: &StageResult) -> Vec<Real> {
    let end = r.bondgraph.trajectory.rows.last().map_or(0.0, |x| x.t);
    let mut t: Vec<Real> = vec![0.0];
    t.extend(r.schedule.iter().skip(1).map(|s| s.0).filter(|&s| s < end));
    t.push(end / 2.0);
    t.push(end);
    t.sort_by(|a, b| a.total_cmp(b));
    t.dedup_by(|a, b| (*a - *b).abs() < 1.0);
    t
}

/// The row nearest to time t.
fn row_at(rows: &[Row], t: Real) -> Option<&Row> {
    rows.iter().min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
}

struct TipPath<'a> {
    model: &'a Model,
    r: &'a StageResult,
}

impl TipPath<'_> {
    fn bounds(&self) -> (Real, Real, Real, Real) {
        let (mut x0, mut x1, mut y0, mut y1) = (Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY);
        let mut add = |p: Vec2| {
            x0 = x0.min(p.x);
            x1 = x1.max(p.x);
            y0 = y0.min(p.y);
            y1 = y1.max(p.y);
        };
        let mut kin = Kinematics::new(self.model.robot.n);
        for tr in [&self.r.bondgraph.trajectory, &self.r.rapier.trajectory] {
            for row in decimate(&tr.rows, 300) {
                add(row.tip);
                add(row.reference);
            }
            for t in instants(self.r) {
                if let Some(row) = row_at(&tr.rows, t) {
                    let (pts, sq) = arm_points(self.model, &mut kin, row);
                    pts.into_iter().chain(sq).for_each(&mut add);
                }
            }
        }
        for o in &self.model.obstacles {
            let a = o.barrier_radius;
            add(o.center + Vec2::new(a, a));
            add(o.center - Vec2::new(a, a));
        }
        (x0, x1, y0, y1)
    }
}

impl Figure for TipPath<'_> {
    fn size(&self) -> (u32, u32) {
        let (x0, x1, y0, y1) = self.bounds();
        let w = 1000u32;
        let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.3, 2.0);
        (w, (70.0 + (w as Real - 90.0) * aspect * 1.0) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let (mut x0, mut x1, mut y0, mut y1) = self.bounds();
        let pad = 0.05 * (x1 - x0).max(y1 - y0);
        x0 -= pad;
        x1 += pad;
        y0 -= pad;
        y1 += pad;
        // Equal scales: widen the short side to the plot area's aspect.
        let (w, h) = self.size();
        let (pw, ph) = ((w - 20 - 60) as Real, (h - 20 - 40 - 30) as Real);
        let (sx, sy) = ((x1 - x0) / pw, (y1 - y0) / ph);
        if sx > sy {
            let extra = sx * ph - (y1 - y0);
            y0 -= extra / 2.0;
            y1 += extra / 2.0;
        } else {
            let extra = sy * pw - (x1 - x0);
            x0 -= extra / 2.0;
            x1 += extra / 2.0;
        }
        let mut chart = ChartBuilder::on(root)
            .caption(format!("Stage {} — tip paths (equal axis scales)", self.r.stage), ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .s()?;
        chart.configure_mesh().x_desc("x, m").y_desc("y, m").light_line_style(WHITE.mix(0.0)).draw().s()?;
        for (i, o) in self.model.obstacles.iter().enumerate() {
            let c = OBSTACLE_COLORS[i % OBSTACLE_COLORS.len()];
            let poly: Vec<(Real, Real)> = o.world_vertices().map(|v| (v.x, v.y)).collect();
            chart.draw_series(std::iter::once(Polygon::new(poly, c.mix(0.5).filled()))).s()?;
            let circle: Vec<(Real, Real)> = (0..=120)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as Real / 120.0;
                    (o.center.x + o.barrier_radius * a.cos(), o.center.y + o.barrier_radius * a.sin())
                })
                .collect();
            chart
                .draw_series(DashedLineSeries::new(circle, 6, 4, c.stroke_width(2)))
                .s()?
                .label(format!("{} (barrier a = {} m)", o.name, o.barrier_radius))
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], c.mix(0.5).filled()));
        }
        let mut kin = Kinematics::new(self.model.robot.n);
        let inst = instants(self.r);
        for (tr, color, dashed) in [(&self.r.bondgraph.trajectory, BG_COLOR, false), (&self.r.rapier.trajectory, RP_COLOR, true)] {
            for (ii, &t) in inst.iter().enumerate() {
                let Some(row) = row_at(&tr.rows, t) else { continue };
                let (pts, sq) = arm_points(self.model, &mut kin, row);
                let alpha = 0.35 + 0.5 * (ii as f64 / inst.len().max(1) as f64);
                let style = color.mix(alpha).stroke_width(if dashed { 1 } else { 3 });
                let mut outline: Vec<(Real, Real)> = sq.iter().map(|p| (p.x, p.y)).collect();
                outline.push(outline[0]);
                chart.draw_series(std::iter::once(PathElement::new(outline, style))).s()?;
                let arm: Vec<(Real, Real)> = pts.iter().map(|p| (p.x, p.y)).collect();
                chart.draw_series(std::iter::once(PathElement::new(arm.clone(), style))).s()?;
                chart.draw_series(arm.iter().map(|&p| Circle::new(p, 3, color.mix(alpha).filled()))).s()?;
                for &j in &row.active {
                    let p = pts[j - 1];
                    chart.draw_series(std::iter::once(Circle::new((p.x, p.y), 7, BLACK.stroke_width(2)))).s()?;
                }
                if !dashed {
                    let tip = pts[pts.len() - 1];
                    chart.draw_series(std::iter::once(Text::new(format!("t = {t:.1} s"), (tip.x, tip.y), ("sans-serif", 13)))).s()?;
                }
            }
        }
        let reference: Vec<(Real, Real)> =
            decimate(&self.r.bondgraph.trajectory.rows, 1500).iter().map(|r| (r.reference.x, r.reference.y)).collect();
        chart.draw_series(LineSeries::new(reference, REF_COLOR.stroke_width(5))).s()?.label("reference").legend(legend_line(REF_COLOR, 4));
        for (tr, color, label) in
            [(&self.r.bondgraph.trajectory, BG_COLOR, "bond graph tip"), (&self.r.rapier.trajectory, RP_COLOR, "Rapier tip")]
        {
            let path: Vec<(Real, Real)> = decimate(&tr.rows, 1500).iter().map(|r| (r.tip.x, r.tip.y)).collect();
            chart
                .draw_series(LineSeries::new(path, color.stroke_width(2)))
                .s()?
                .label(format!("{label} (arm: {})", if color == BG_COLOR { "thick" } else { "thin" }))
                .legend(legend_line(color, 2));
        }
        chart
            .draw_series(std::iter::empty::<Circle<(Real, Real), i32>>())
            .s()?
            .label("active joints")
            .legend(|(x, y)| Circle::new((x + 9, y), 6, BLACK.stroke_width(2)));
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 13)?;
        Ok(())
    }
}

struct Distances<'a> {
    model: &'a Model,
    r: &'a StageResult,
}

/// Clamps a value into a plotting range (off-scale values sit on the edge).
fn clamp_to(v: Real, lo: Real, hi: Real) -> Real {
    v.clamp(lo, hi)
}

impl Figure for Distances<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 300 * self.model.obstacles.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let n_obs = self.model.obstacles.len().max(1);
        let rows_area = root.split_evenly((n_obs, 2));
        let end = self.r.bondgraph.trajectory.rows.last().map_or(1.0, |x| x.t).max(1e-9);
        for (k, o) in self.model.obstacles.iter().enumerate() {
            for (col, area) in rows_area[2 * k..2 * k + 2].iter().enumerate() {
                let get = |row: &Row| if col == 0 { row.obstacles[k].pseudo_arm } else { row.obstacles[k].clearance };
                let all = self.r.bondgraph.trajectory.rows.iter().chain(&self.r.rapier.trajectory.rows).map(get);
                let (lo, hi) = all.fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
                // Keep zero in view and the interesting part near it readable.
                let lo_plot = lo.min(0.0) - 0.05 * (hi - lo).abs().max(1e-3);
                let cap: Real = if col == 0 { 1.0 } else { 0.6 };
                let hi_plot = hi.min(cap.max(-3.0 * lo)).max(0.05);
                let (title, unit) = if col == 0 {
                    (format!("{}: pseudo-distance along the arm", o.name), "d, m²")
                } else {
                    (format!("{}: exact clearance (least over bodies)", o.name), "clearance, m")
                };
                let mut chart = ChartBuilder::on(area)
                    .caption(title, ("sans-serif", 15))
                    .margin(8)
                    .x_label_area_size(30)
                    .y_label_area_size(55)
                    .build_cartesian_2d(0.0..end, lo_plot..hi_plot)
                    .s()?;
                chart.configure_mesh().x_desc("t, s").y_desc(unit).label_style(("sans-serif", 11)).draw().s()?;
                // Shade where each model's quantity is negative.
                for (tr, color) in [(&self.r.bondgraph.trajectory, BG_COLOR), (&self.r.rapier.trajectory, RP_COLOR)] {
                    let t: Vec<Real> = tr.rows.iter().map(|r| r.t).collect();
                    let v: Vec<Real> = tr.rows.iter().map(get).collect();
                    for iv in space_robot::intervals::negative_intervals(&t, &v, 0.1) {
                        chart
                            .draw_series(std::iter::once(Rectangle::new(
                                [(iv.start, lo_plot), (iv.end.max(iv.start + end * 1e-3), hi_plot)],
                                color.mix(0.12).filled(),
                            )))
                            .s()?;
                    }
                }
                chart.draw_series(LineSeries::new(vec![(0.0, 0.0), (end, 0.0)], BLACK.stroke_width(1))).s()?;
                for (tr, color, label, width) in
                    [(&self.r.bondgraph.trajectory, BG_COLOR, "bond graph", 3), (&self.r.rapier.trajectory, RP_COLOR, "Rapier", 1)]
                {
                    let pts: Vec<(Real, Real)> =
                        decimate(&tr.rows, 1500).iter().map(|r| (r.t, clamp_to(get(r), lo_plot, hi_plot))).collect();
                    chart.draw_series(LineSeries::new(pts, color.stroke_width(width))).s()?.label(label).legend(legend_line(color, 2));
                }
                draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 11)?;
            }
        }
        Ok(())
    }
}

struct Joints<'a> {
    r: &'a StageResult,
}

impl Figure for Joints<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 450)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let bg = &self.r.bondgraph.trajectory.rows;
        let rp = &self.r.rapier.trajectory.rows;
        let end = bg.last().map_or(1.0, |x| x.t).max(1e-9);
        let (lo, hi) = bg
            .iter()
            .chain(rp)
            .flat_map(|r| r.q.iter().map(|q| q.to_degrees()))
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        let span = (hi - lo).max(1.0);
        let (lo, hi) = (lo - 0.08 * span, hi + 0.12 * span);
        let mut chart = ChartBuilder::on(root)
            .caption(format!("Stage {} — joint angles (bond graph thick, Rapier thin)", self.r.stage), ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..end, lo..hi)
            .s()?;
        chart.configure_mesh().x_desc("t, s").y_desc("θ, deg").draw().s()?;
        let shades = [RGBColor(255, 245, 200), RGBColor(215, 235, 255), RGBColor(225, 250, 220), RGBColor(245, 225, 245)];
        for (i, &(t0, pair)) in self.r.schedule.iter().enumerate() {
            let t1 = self.r.schedule.get(i + 1).map_or(end, |s| s.0).min(end);
            if t0 >= end {
                continue;
            }
            chart.draw_series(std::iter::once(Rectangle::new([(t0, lo), (t1, hi)], shades[i % shades.len()].filled()))).s()?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("active {{{}, {}}}", pair[0], pair[1]),
                    (t0 + 0.01 * end, hi - 0.02 * (hi - lo)),
                    ("sans-serif", 14),
                )))
                .s()?;
        }
        let n = bg.first().map_or(0, |r| r.q.len());
        for j in 0..n {
            let c = JOINT_COLORS[j % JOINT_COLORS.len()];
            let active_in = |r: &Row| r.active.contains(&(j + 1));
            let pts: Vec<(Real, Real)> = decimate(bg, 1500).iter().map(|r| (r.t, r.q[j].to_degrees())).collect();
            chart.draw_series(LineSeries::new(pts, c.stroke_width(3))).s()?.label(format!("q{}", j + 1)).legend(legend_line(c, 3));
            // Mark the stretches where this joint is active with dots on the curve.
            let act: Vec<(Real, Real)> = decimate(bg, 120).iter().filter(|r| active_in(r)).map(|r| (r.t, r.q[j].to_degrees())).collect();
            chart.draw_series(act.into_iter().map(|p| Circle::new(p, 3, c.filled()))).s()?;
            let pr: Vec<(Real, Real)> = decimate(rp, 1500).iter().map(|r| (r.t, r.q[j].to_degrees())).collect();
            chart.draw_series(LineSeries::new(pr, BLACK.mix(0.6).stroke_width(1))).s()?;
        }
        chart
            .draw_series(std::iter::empty::<Circle<(Real, Real), i32>>())
            .s()?
            .label("● joint active")
            .legend(|(x, y)| Circle::new((x + 9, y), 3, BLACK.filled()));
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 12)?;
        Ok(())
    }
}

struct Drift<'a> {
    r: &'a StageResult,
}

const FLOOR: Real = 1e-16;

impl Figure for Drift<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 640)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let bg = &self.r.bondgraph.trajectory.rows;
        let rp = &self.r.rapier.trajectory.rows;
        let end = bg.last().map_or(1.0, |x| x.t).max(1e-9);
        let (top, bottom) = root.split_vertically(300);
        let c = &self.r.comparison;
        // Tip difference.
        let n = bg.len().min(rp.len());
        let diff: Vec<(Real, Real)> =
            (0..n).step_by(n.div_ceil(1500).max(1)).map(|i| (bg[i].t, (bg[i].tip - rp[i].tip).norm().max(FLOOR))).collect();
        let track: Vec<(Real, Real)> = decimate(bg, 1500).iter().map(|r| (r.t, (r.tip - r.reference).norm().max(FLOOR))).collect();
        let track_rp: Vec<(Real, Real)> = decimate(rp, 1500).iter().map(|r| (r.t, (r.tip - r.reference).norm().max(FLOOR))).collect();
        let hi = diff.iter().chain(&track).chain(&track_rp).map(|p| p.1).fold(1e-2, Real::max) * 3.0;
        let lo = diff.iter().chain(&track).map(|p| p.1).fold(hi, Real::min).max(1e-12) / 3.0;
        let mut chart = ChartBuilder::on(&top)
            .caption(format!("Stage {} — tip difference between the models and tracking errors", self.r.stage), ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..end, (lo..hi).log_scale())
            .s()?;
        chart.configure_mesh().x_desc("t, s").y_desc("m").y_label_formatter(&|v| format!("{v:.0e}")).draw().s()?;
        if c.cut_short {
            chart.draw_series(std::iter::once(Rectangle::new([(c.judged_until, lo), (end, hi)], BLACK.mix(0.07).filled()))).s()?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("not judged: tracking lost at {:.2} s", c.judged_until),
                    (c.judged_until + 0.01 * end, hi / 2.0),
                    ("sans-serif", 12),
                )))
                .s()?;
        }
        let tol = c.tolerances.tip;
        chart
            .draw_series(DashedLineSeries::new(vec![(0.0, tol), (end, tol)], 6, 4, BLACK.stroke_width(1)))
            .s()?
            .label("tip tolerance 1 mm")
            .legend(legend_line(BLACK, 1));
        chart
            .draw_series(LineSeries::new(diff, RGBColor(0, 0, 0).stroke_width(2)))
            .s()?
            .label("|tip_bg − tip_rapier|")
            .legend(legend_line(BLACK, 2));
        chart
            .draw_series(LineSeries::new(track, BG_COLOR.stroke_width(1)))
            .s()?
            .label("tracking error, bond graph")
            .legend(legend_line(BG_COLOR, 2));
        chart
            .draw_series(LineSeries::new(track_rp, RP_COLOR.stroke_width(1)))
            .s()?
            .label("tracking error, Rapier")
            .legend(legend_line(RP_COLOR, 2));
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 11)?;

        // Momentum drift.
        let series = |rows: &[Row], angular: bool| -> Vec<(Real, Real)> {
            decimate(rows, 1500)
                .iter()
                .filter_map(|r| {
                    if angular { r.angular_momentum.map(Real::abs) } else { r.momentum.map(|p| p.norm()) }.map(|v| (r.t, v.max(FLOOR)))
                })
                .collect()
        };
        let all = [series(bg, false), series(bg, true), series(rp, false), series(rp, true)];
        let hi = all.iter().flatten().map(|p| p.1).fold(2e-3, Real::max) * 3.0;
        let lo = all.iter().flatten().map(|p| p.1).fold(hi, Real::min).max(1e-16) / 3.0;
        let mut chart = ChartBuilder::on(&bottom)
            .caption("momentum drift (should be zero)", ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..end, (lo..hi).log_scale())
            .s()?;
        chart.configure_mesh().x_desc("t, s").y_desc("kg m/s, kg m²/s").y_label_formatter(&|v| format!("{v:.0e}")).draw().s()?;
        for (v, label) in [(c.tolerances.momentum_bondgraph, "bond-graph tolerance"), (c.tolerances.momentum_rapier, "Rapier tolerance")] {
            chart.draw_series(DashedLineSeries::new(vec![(0.0, v), (end, v)], 6, 4, BLACK.stroke_width(1))).s()?;
            chart.draw_series(std::iter::once(Text::new(label.to_string(), (0.01 * end, v * 1.4), ("sans-serif", 11)))).s()?;
        }
        let styles = [
            ("|p| bond graph", BG_COLOR, 2),
            ("|L| bond graph", RGBColor(23, 190, 207), 2),
            ("|p| Rapier", RP_COLOR, 2),
            ("|L| Rapier", RGBColor(255, 127, 14), 2),
        ];
        for (pts, (label, color, w)) in all.into_iter().zip(styles) {
            chart.draw_series(LineSeries::new(pts, color.stroke_width(w))).s()?.label(label).legend(legend_line(color, 2));
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 11)?;
        Ok(())
    }
}

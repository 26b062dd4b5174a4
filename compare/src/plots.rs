//! The static plots of one stage, drawn with plotters to SVG (for the HTML page) and PNG:
//!
//! * `tip_path`: tip paths of both models and the reference, the obstacles, their barrier
//!   circles, the arm at a few instants; equal axis scales.
//! * `distances`: pseudo-distance along the arm and exact clearance vs time per obstacle.
//! * `joints`: joint angles vs time, the active pair of each schedule segment shaded.
//! * `drift`: tip difference between the models and both models' momentum drifts (log).
//!
//! Text is drawn with DejaVu Sans, shipped in `assets/` and registered on first use.
//!
//! Axis ranges come from the data ([`stage_plot_axes`] gives them): nothing is clipped
//! silently. A log axis spans at most [`LOG_DECADES`] decades; values below it (zeros, exact
//! agreement) are drawn on its bottom edge and the plot says how many.
//! Lines wider than a pixel are drawn with [`JoinedPath`], which joins the segments.

use std::sync::Once;

use plotters::backend::{PixelFormat, SVGBackend};
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};
use space_robot::Model;
use space_robot::math::{Real, Vec2, rotate};
use space_robot::robot::Kinematics;
use space_robot::trajectory::Row;

use crate::error::CompareError;
use crate::result::StageResult;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers the shipped font as `sans-serif` (idempotent).
pub fn register_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Colours of the runs, in run order (the reference first), cycled.
pub const RUN_COLORS: [RGBColor; 6] = [
    RGBColor(40, 40, 40),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Colour and line width of run `i`: the reference widest, then thinner.
pub fn run_style(i: usize) -> (RGBColor, u32) {
    (RUN_COLORS[i % RUN_COLORS.len()], [4, 2, 1][i.min(2)])
}

/// A lighter shade of run `i`'s colour (its angular momentum).
fn run_light(i: usize) -> RGBColor {
    let RGBColor(r, g, b) = run_style(i).0;
    let l = |c: u8| c + (255 - c) / 2;
    RGBColor(l(r), l(g), l(b))
}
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

/// Width of the strip right of a chart that holds its legend, px.
pub(crate) const LEGEND_W: u32 = 210;

/// How a legend entry is marked.
pub(crate) enum Mark {
    /// A line of this colour and width.
    Line(RGBColor, u32),
    /// A dashed black line.
    Dashed,
    /// A filled box, half transparent.
    Box(RGBColor),
    /// A filled box, opaque (a map's marker).
    Solid(RGBColor),
    /// A black ring (active joints).
    Ring,
    /// A black dot.
    Dot,
}

/// The chart's area and the legend strip right of it.
pub(crate) fn split_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let w = area.dim_in_pixel().0;
    area.split_horizontally(w.saturating_sub(LEGEND_W))
}

/// Draws `entries` top down in `strip` (from [`split_legend`]), where they hide no data.
pub(crate) fn draw_legend_beside<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    top: i32,
    entries: &[(String, Mark)],
    font: u32,
) -> DrawResult {
    let step = font as i32 + 7;
    for (i, (label, mark)) in entries.iter().enumerate() {
        let y = top + i as i32 * step + step / 2;
        match mark {
            Mark::Line(c, w) => strip.draw(&PathElement::new(vec![(6, y), (28, y)], c.stroke_width(*w))).s()?,
            Mark::Dashed => {
                for x in [6, 15, 24] {
                    strip.draw(&PathElement::new(vec![(x, y), (x + 5, y)], BLACK.stroke_width(1))).s()?;
                }
            }
            Mark::Box(c) => strip.draw(&Rectangle::new([(6, y - 5), (28, y + 5)], c.mix(0.5).filled())).s()?,
            Mark::Solid(c) => strip.draw(&Rectangle::new([(12, y - 5), (22, y + 5)], c.filled())).s()?,
            Mark::Ring => strip.draw(&Circle::new((17, y), 6, BLACK.stroke_width(2))).s()?,
            Mark::Dot => strip.draw(&Circle::new((17, y), 3, BLACK.filled())).s()?,
        }
        strip.draw(&Text::new(label.clone(), (34, y - font as i32 / 2), ("sans-serif", font))).s()?;
    }
    Ok(())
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

/// A figure that can be drawn on the SVG and the bitmap backend.
pub(crate) trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// A backend that strokes a polyline wider than a pixel without gaps at its vertices.
pub(crate) trait JoinedStroke: DrawingBackend {
    /// Strokes the polyline `pts` with `style`.
    fn stroke_joined(&mut self, pts: &[BackendCoord], style: &ShapeStyle) -> Result<(), DrawingErrorKind<Self::ErrorType>>;
}

impl JoinedStroke for SVGBackend<'_> {
    /// One `<polyline>`: the viewer joins its segments.
    fn stroke_joined(&mut self, pts: &[BackendCoord], style: &ShapeStyle) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.draw_path(pts.iter().copied(), style)
    }
}

impl<P: PixelFormat> JoinedStroke for BitMapBackend<'_, P> {
    /// plotters fills a wide path as one polygon of offset vertices; where segments are
    /// shorter than the width or turn sharply that polygon crosses itself and its fill
    /// leaves notches. Here each segment is its own quadrilateral and a disc of the line's
    /// width at each inner vertex makes a round join.
    fn stroke_joined(&mut self, pts: &[BackendCoord], style: &ShapeStyle) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if style.stroke_width <= 1 || pts.len() < 3 {
            return self.draw_path(pts.iter().copied(), style);
        }
        let mut kept: Vec<BackendCoord> = Vec::with_capacity(pts.len());
        for &p in pts {
            if kept.last() != Some(&p) {
                kept.push(p);
            }
        }
        for seg in kept.windows(2) {
            self.draw_path(seg.iter().copied(), style)?;
        }
        let radius = style.stroke_width / 2;
        for &p in kept.iter().skip(1).take(kept.len().saturating_sub(2)) {
            self.draw_circle(p, radius, &style.color, true)?;
        }
        Ok(())
    }
}

/// A polyline drawn by [`JoinedStroke`], as one series element:
/// `chart.draw_series(JoinedPath::series(points, BLUE.stroke_width(3)))`.
pub(crate) struct JoinedPath<C> {
    points: Vec<C>,
    style: ShapeStyle,
}

impl<C> JoinedPath<C> {
    /// The path as a one-element series.
    pub(crate) fn series(points: Vec<C>, style: impl Into<ShapeStyle>) -> std::iter::Once<Self> {
        std::iter::once(Self { points, style: style.into() })
    }
}

impl<'a, C> PointCollection<'a, C> for &'a JoinedPath<C> {
    type Point = &'a C;
    type IntoIter = &'a [C];
    fn point_iter(self) -> &'a [C] {
        &self.points
    }
}

impl<C, DB: JoinedStroke> Drawable<DB> for JoinedPath<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let pts: Vec<BackendCoord> = pos.collect();
        backend.stroke_joined(&pts, &self.style)
    }
}

/// Most decades a log axis spans below its top.
pub const LOG_DECADES: Real = 16.0;

/// A closed axis interval in data units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisRange {
    /// Lower end.
    pub lo: Real,
    /// Upper end.
    pub hi: Real,
}

impl AxisRange {
    /// The least range holding every finite value of `values` (and zero when `with_zero`);
    /// a single value gets a span of 1e-3 around it, no value gives 0..1.
    ///
    /// ```
    /// use compare::plots::AxisRange;
    /// let r = AxisRange::of_values([0.2, 0.85, f64::NAN], true);
    /// assert_eq!((r.lo, r.hi), (0.0, 0.85));
    /// ```
    pub fn of_values(values: impl IntoIterator<Item = Real>, with_zero: bool) -> Self {
        let start = if with_zero { (0.0, 0.0) } else { (Real::INFINITY, Real::NEG_INFINITY) };
        let (lo, hi) = values.into_iter().filter(|v| v.is_finite()).fold(start, |(a, b), v| (a.min(v), b.max(v)));
        if lo > hi {
            Self { lo: 0.0, hi: 1.0 }
        } else if hi - lo < 1e-12 {
            Self { lo: lo - 5e-4, hi: hi + 5e-4 }
        } else {
            Self { lo, hi }
        }
    }

    /// Widened by `below` and `above` times its span at the two ends.
    pub fn padded(self, below: Real, above: Real) -> Self {
        let span = self.hi - self.lo;
        Self { lo: self.lo - below * span, hi: self.hi + above * span }
    }

    /// Whether `v` lies in the range.
    pub fn contains(&self, v: Real) -> bool {
        self.lo <= v && v <= self.hi
    }
}

/// A logarithmic axis from the positive values: a factor of 3 beyond the extremes, at most
/// [`LOG_DECADES`] decades deep. Values below `range.lo` are drawn on the bottom edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogAxis {
    /// The axis's ends.
    pub range: AxisRange,
    /// How many of the values lie below `range.lo` (zeros included).
    pub below: usize,
}

impl LogAxis {
    /// The axis of `values`.
    ///
    /// ```
    /// use compare::plots::LogAxis;
    /// let a = LogAxis::of_values([0.0, 1e-4, 1e-2]);
    /// assert!((a.range.lo - 1e-4 / 3.0).abs() < 1e-18 && (a.range.hi - 3e-2).abs() < 1e-15);
    /// assert_eq!(a.below, 1); // the zero
    /// ```
    pub fn of_values(values: impl IntoIterator<Item = Real> + Clone) -> Self {
        let pos = values.clone().into_iter().filter(|v| v.is_finite() && *v > 0.0);
        let (lo, hi) = pos.fold((Real::INFINITY, 0.0), |(a, b): (Real, Real), v| (a.min(v), b.max(v)));
        let (lo, hi) = if hi > 0.0 { (lo / 3.0, hi * 3.0) } else { (1e-3, 1.0) };
        let lo = lo.max(hi * 10.0_f64.powf(-LOG_DECADES));
        let below = values.into_iter().filter(|v| v.is_nan() || *v < lo).count();
        Self { range: AxisRange { lo, hi }, below }
    }

    /// Where `v` is drawn: on the bottom edge when below it.
    pub fn place(&self, v: Real) -> Real {
        if v >= self.range.lo { v } else { self.range.lo }
    }

    /// A visible note when values sit on the bottom edge.
    fn note(&self) -> Option<String> {
        (self.below > 0).then(|| {
            let what = if self.below == 1 { "value" } else { "values" };
            format!("▼ {} {what} below {:.0e} drawn on the bottom edge", self.below, self.range.lo)
        })
    }
}

/// The axes of one panel of a stage's plot.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelAxes {
    /// The plot's file stem, e.g. `distances`.
    pub plot: &'static str,
    /// Which panel, e.g. `square: exact clearance`.
    pub panel: String,
    /// The x axis.
    pub x: AxisRange,
    /// The y axis (for a log axis its ends, not their logarithms).
    pub y: AxisRange,
    /// Values drawn on the bottom edge of a log axis (0 for linear axes).
    pub y_below: usize,
}

/// The axes of every panel of a stage's plots, as [`stage_plots`] draws them.
pub fn stage_plot_axes(model: &Model, r: &StageResult) -> Vec<PanelAxes> {
    let mut v = vec![TipPath { model, r }.axes()];
    v.extend(Distances { model, r }.axes());
    v.push(Joints { r }.axes());
    v.extend(Drift { r }.axes().map(|(p, _)| p));
    v
}

/// A number in plain decimal when ordinary, scientific otherwise, without trailing zeros:
/// `0.1`, `1e-6` (tested below).
pub(crate) fn fmt_num(x: Real) -> String {
    if x == 0.0 || (x.abs() >= 1e-3 && x.abs() < 1e5) {
        let s = format!("{x:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{x:e}")
    }
}

/// A length in m, cm, mm or µm, whichever reads best, e.g. `1 mm`.
pub(crate) fn fmt_length(m: Real) -> String {
    let a = m.abs();
    if a >= 1.0 || a == 0.0 {
        format!("{} m", fmt_num(m))
    } else if a >= 1e-2 {
        format!("{} cm", fmt_num(m * 1e2))
    } else if a >= 1e-3 {
        format!("{} mm", fmt_num(m * 1e3))
    } else if a >= 1e-6 {
        format!("{} µm", fmt_num(m * 1e6))
    } else {
        format!("{m:e} m")
    }
}

/// Last sample time over both runs, s (at least 1e-9).
fn end_time(r: &StageResult) -> Real {
    r.runs.iter().filter_map(|m| m.output.trajectory.rows.last()).map(|x| x.t).fold(1e-9, Real::max)
}

fn time_axis(r: &StageResult) -> AxisRange {
    AxisRange { lo: 0.0, hi: end_time(r) }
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
        render(&Drift { r }, "drift", drift_caption(r), png)?,
    ])
}

/// The drift plot's caption, saying which panel draws values on its bottom edge.
fn drift_caption(r: &StageResult) -> String {
    let mut s = format!("Stage {}: model difference and momentum drift", r.stage);
    for (ax, log) in (Drift { r }).axes() {
        if let Some(note) = log.note() {
            s += &format!("; {}: {}", ax.panel, note.trim_start_matches("▼ "));
        }
    }
    s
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
    let end = r.reference().output.trajectory.rows.last().map_or(0.0, |x| x.t);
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
    /// Least box holding the tip paths, the reference, the arm at the drawn instants and the
    /// obstacles' barrier circles.
    fn bounds(&self) -> (AxisRange, AxisRange) {
        let mut pts: Vec<Vec2> = Vec::new();
        let mut kin = Kinematics::new(self.model.robot.n);
        for tr in self.r.runs.iter().map(|m| &m.output.trajectory) {
            for row in decimate(&tr.rows, 1500) {
                pts.push(row.tip);
                pts.push(row.reference);
            }
            for t in instants(self.r) {
                if let Some(row) = row_at(&tr.rows, t) {
                    let (p, sq) = arm_points(self.model, &mut kin, row);
                    pts.extend(p);
                    pts.extend(sq);
                }
            }
        }
        for o in &self.model.obstacles {
            let a = o.barrier_radius;
            for c in obstacle_trace(self.model, o) {
                pts.push(c + Vec2::new(a, a));
                pts.push(c - Vec2::new(a, a));
            }
        }
        (AxisRange::of_values(pts.iter().map(|p| p.x), false), AxisRange::of_values(pts.iter().map(|p| p.y), false))
    }

    /// The drawn ranges: the bounds padded by 5 % of the longer side, the shorter side
    /// widened so that both axes have the same scale.
    fn axes(&self) -> PanelAxes {
        let (x, y) = self.bounds();
        let pad = 0.05 * (x.hi - x.lo).max(y.hi - y.lo);
        let (mut x0, mut x1, mut y0, mut y1) = (x.lo - pad, x.hi + pad, y.lo - pad, y.hi + pad);
        let (w, h) = self.size();
        let (pw, ph) = ((w - 20 - 60 - LEGEND_W) as Real, (h - 20 - 40 - 30) as Real);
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
        PanelAxes {
            plot: "tip_path",
            panel: "tip paths".into(),
            x: AxisRange { lo: x0, hi: x1 },
            y: AxisRange { lo: y0, hi: y1 },
            y_below: 0,
        }
    }
}

impl Figure for TipPath<'_> {
    fn size(&self) -> (u32, u32) {
        let (x, y) = self.bounds();
        let w = 1000u32;
        let aspect = ((y.hi - y.lo) / (x.hi - x.lo)).clamp(0.3, 2.0);
        (w, (70.0 + (w as Real - 90.0 - LEGEND_W as Real) * aspect) as u32)
    }

    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let ax = self.axes();
        let (plot, strip) = split_legend(root);
        let mut legend: Vec<(String, Mark)> = Vec::new();
        let mut chart = ChartBuilder::on(&plot)
            .caption(format!("Stage {} — tip paths (equal axis scales)", self.r.stage), ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(ax.x.lo..ax.x.hi, ax.y.lo..ax.y.hi)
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
            chart.draw_series(DashedLineSeries::new(circle, 6, 4, c.stroke_width(2))).s()?;
            if o.motion.is_static() {
                legend.push((format!("{} (barrier a = {} m)", o.name, o.barrier_radius), Mark::Box(c)));
                continue;
            }
            // A moving obstacle: the trace of its centre, and its shape at the arm's instants.
            let trace: Vec<(Real, Real)> = obstacle_trace(self.model, o).map(|p| (p.x, p.y)).collect();
            chart.draw_series(DashedLineSeries::new(trace, 3, 3, c.stroke_width(1))).s()?;
            for &t in &instants(self.r) {
                let poly: Vec<(Real, Real)> = o.world_vertices_at(t).map(|v| (v.x, v.y)).collect();
                chart.draw_series(std::iter::once(Polygon::new(poly, c.mix(0.3).filled()))).s()?;
                let at = o.center_at(t);
                chart.draw_series(std::iter::once(Text::new(format!("{t:.1} s"), (at.x, at.y), ("sans-serif", 11)))).s()?;
            }
            legend.push((format!("{} (moving, a = {} m)", o.name, o.barrier_radius), Mark::Box(c)));
        }
        let mut kin = Kinematics::new(self.model.robot.n);
        let inst = instants(self.r);
        for (i, m) in self.r.runs.iter().enumerate() {
            let (tr, (color, width)) = (&m.output.trajectory, run_style(i));
            for (ii, &t) in inst.iter().enumerate() {
                let Some(row) = row_at(&tr.rows, t) else { continue };
                let (pts, sq) = arm_points(self.model, &mut kin, row);
                let alpha = 0.35 + 0.5 * (ii as f64 / inst.len().max(1) as f64);
                let style = color.mix(alpha).stroke_width(width);
                let mut outline: Vec<(Real, Real)> = sq.iter().map(|p| (p.x, p.y)).collect();
                outline.push(outline[0]);
                chart.draw_series(JoinedPath::series(outline, style)).s()?;
                let arm: Vec<(Real, Real)> = pts.iter().map(|p| (p.x, p.y)).collect();
                chart.draw_series(JoinedPath::series(arm.clone(), style)).s()?;
                chart.draw_series(arm.iter().map(|&p| Circle::new(p, 3, color.mix(alpha).filled()))).s()?;
                for &j in &row.active {
                    let p = pts[j - 1];
                    chart.draw_series(std::iter::once(Circle::new((p.x, p.y), 7, BLACK.stroke_width(2)))).s()?;
                }
                if i == 0 {
                    let tip = pts[pts.len() - 1];
                    chart.draw_series(std::iter::once(Text::new(format!("t = {t:.1} s"), (tip.x, tip.y), ("sans-serif", 13)))).s()?;
                }
            }
        }
        let reference: Vec<(Real, Real)> =
            decimate(&self.r.reference().output.trajectory.rows, 1500).iter().map(|r| (r.reference.x, r.reference.y)).collect();
        chart.draw_series(JoinedPath::series(reference, REF_COLOR.stroke_width(5))).s()?;
        legend.push(("reference".into(), Mark::Line(REF_COLOR, 4)));
        for (i, m) in self.r.runs.iter().enumerate() {
            let (color, width) = run_style(i);
            let path: Vec<(Real, Real)> = decimate(&m.output.trajectory.rows, 1500).iter().map(|r| (r.tip.x, r.tip.y)).collect();
            chart.draw_series(JoinedPath::series(path, color.stroke_width(2))).s()?;
            legend.push((format!("{} tip (arm width {width})", m.id), Mark::Line(color, 2)));
        }
        legend.push(("active joints".into(), Mark::Ring));
        draw_legend_beside(&strip, 40, &legend, 13)
    }
}

/// The centre of obstacle `o` at 241 times over the stage (only t = 0 for a static one).
fn obstacle_trace<'a>(model: &'a Model, o: &'a space_robot::obstacles::Obstacle) -> impl Iterator<Item = Vec2> + 'a {
    let n = if o.motion.is_static() { 0 } else { 240 };
    (0..=n).map(move |k| o.center_at(model.scenario.duration * k as Real / n.max(1) as Real))
}

struct Distances<'a> {
    model: &'a Model,
    r: &'a StageResult,
}

impl Distances<'_> {
    /// Pseudo-distance along the arm (`col` 0) or exact clearance (1) of obstacle `k`.
    fn value(row: &Row, k: usize, col: usize) -> Real {
        if col == 0 { row.obstacles[k].pseudo_arm } else { row.obstacles[k].clearance }
    }

    /// Per obstacle, the pseudo-distance panel then the clearance panel: every sample of
    /// both runs and zero in view, 5 % padding below and 30 % above, where the legend sits.
    fn axes(&self) -> Vec<PanelAxes> {
        let mut v = Vec::new();
        for (k, o) in self.model.obstacles.iter().enumerate() {
            for (col, what) in [(0, "pseudo-distance along the arm"), (1, "exact clearance")] {
                let rows = self.r.runs.iter().flat_map(|m| &m.output.trajectory.rows);
                let y = AxisRange::of_values(rows.map(|row| Self::value(row, k, col)), true).padded(0.05, 0.3);
                v.push(PanelAxes { plot: "distances", panel: format!("{}: {what}", o.name), x: time_axis(self.r), y, y_below: 0 });
            }
        }
        v
    }
}

impl Figure for Distances<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 300 * self.model.obstacles.len().max(1) as u32)
    }

    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let n_obs = self.model.obstacles.len().max(1);
        let areas = root.split_evenly((n_obs, 2));
        for (i, (area, ax)) in areas.iter().zip(self.axes()).enumerate() {
            let (k, col) = (i / 2, i % 2);
            let get = |row: &Row| Self::value(row, k, col);
            let (x, y) = (ax.x, ax.y);
            let (title, unit) = if col == 0 {
                (format!("{}: pseudo-distance along the arm", self.model.obstacles[k].name), "d, m²")
            } else {
                (format!("{}: exact clearance (least over bodies)", self.model.obstacles[k].name), "clearance, m")
            };
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 15))
                .margin(8)
                .x_label_area_size(30)
                .y_label_area_size(55)
                .build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)
                .s()?;
            chart.configure_mesh().x_desc("t, s").y_desc(unit).label_style(("sans-serif", 11)).draw().s()?;
            // Shade where each model's quantity is negative.
            for (i, m) in self.r.runs.iter().enumerate() {
                let (tr, color) = (&m.output.trajectory, run_style(i).0);
                let t: Vec<Real> = tr.rows.iter().map(|r| r.t).collect();
                let v: Vec<Real> = tr.rows.iter().map(get).collect();
                for iv in space_robot::intervals::negative_intervals(&t, &v, 0.1) {
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(iv.start, y.lo), (iv.end.max(iv.start + x.hi * 1e-3), y.hi)],
                            color.mix(0.12).filled(),
                        )))
                        .s()?;
                }
            }
            chart.draw_series(LineSeries::new(vec![(x.lo, 0.0), (x.hi, 0.0)], BLACK.stroke_width(1))).s()?;
            for (i, m) in self.r.runs.iter().enumerate() {
                let ((color, width), tr, label) = (run_style(i), &m.output.trajectory, m.id.as_str());
                let pts: Vec<(Real, Real)> = decimate(&tr.rows, 1500).iter().map(|r| (r.t, get(r))).collect();
                chart.draw_series(JoinedPath::series(pts, color.stroke_width(width))).s()?.label(label).legend(legend_line(color, 2));
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 11)?;
        }
        Ok(())
    }
}

struct Joints<'a> {
    r: &'a StageResult,
}

impl Joints<'_> {
    /// Every joint angle of both runs, 8 % below and 12 % above (room for the labels).
    fn axes(&self) -> PanelAxes {
        let rows = self.r.runs.iter().flat_map(|m| &m.output.trajectory.rows);
        let y = AxisRange::of_values(rows.flat_map(|r| r.q.iter().map(|q| q.to_degrees())), false);
        let y = if y.hi - y.lo < 1.0 { AxisRange { lo: y.lo - 0.5, hi: y.hi + 0.5 } } else { y };
        PanelAxes { plot: "joints", panel: "joint angles".into(), x: time_axis(self.r), y: y.padded(0.08, 0.12), y_below: 0 }
    }
}

impl Figure for Joints<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 450)
    }

    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let reference = &self.r.reference().output.trajectory.rows;
        let ax = self.axes();
        let (end, lo, hi) = (ax.x.hi, ax.y.lo, ax.y.hi);
        let (plot, strip) = split_legend(root);
        let mut legend: Vec<(String, Mark)> = Vec::new();
        let mut chart = ChartBuilder::on(&plot)
            .caption(
                format!("Stage {} — joint angles ({} thick, every other model thin)", self.r.stage, self.r.reference().id),
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(ax.x.lo..end, lo..hi)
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
        let n = reference.first().map_or(0, |r| r.q.len());
        for j in 0..n {
            let c = JOINT_COLORS[j % JOINT_COLORS.len()];
            let active_in = |r: &Row| r.active.contains(&(j + 1));
            let pts: Vec<(Real, Real)> = decimate(reference, 1500).iter().map(|r| (r.t, r.q[j].to_degrees())).collect();
            chart.draw_series(JoinedPath::series(pts, c.stroke_width(3))).s()?;
            legend.push((format!("q{}", j + 1), Mark::Line(c, 3)));
            // Mark the stretches where this joint is active with dots on the curve.
            let act: Vec<(Real, Real)> =
                decimate(reference, 120).iter().filter(|r| active_in(r)).map(|r| (r.t, r.q[j].to_degrees())).collect();
            chart.draw_series(act.into_iter().map(|p| Circle::new(p, 3, c.filled()))).s()?;
            for (i, m) in self.r.runs.iter().enumerate().skip(1) {
                let pr: Vec<(Real, Real)> = decimate(&m.output.trajectory.rows, 1500).iter().map(|r| (r.t, r.q[j].to_degrees())).collect();
                chart.draw_series(LineSeries::new(pr, run_style(i).0.mix(0.7).stroke_width(1))).s()?;
            }
        }
        for (i, m) in self.r.runs.iter().enumerate().skip(1) {
            legend.push((format!("{} (each joint)", m.id), Mark::Line(run_style(i).0, 1)));
        }
        legend.push(("joint active".into(), Mark::Dot));
        draw_legend_beside(&strip, 40, &legend, 12)
    }
}

struct Drift<'a> {
    r: &'a StageResult,
}

/// One drawn line of a log panel: label, colour, width, (t, value) points.
type LogSeries = (String, RGBColor, u32, Vec<(Real, Real)>);

/// A horizontal tolerance line: value and label.
type Level = (Real, String);

impl Drift<'_> {
    /// Tip difference between the models and each model's tracking error.
    fn tip_series(&self) -> Vec<LogSeries> {
        let reference = self.r.reference();
        let a = &reference.output.trajectory.rows;
        let track = |rows: &[Row]| decimate(rows, 1500).iter().map(|r| (r.t, (r.tip - r.reference).norm())).collect();
        let mut v: Vec<LogSeries> = Vec::new();
        for (i, m) in self.r.runs.iter().enumerate().skip(1) {
            let b = &m.output.trajectory.rows;
            let n = a.len().min(b.len());
            let diff = (0..n).step_by(n.div_ceil(1500).max(1)).map(|k| (a[k].t, (a[k].tip - b[k].tip).norm())).collect();
            v.push((format!("|tip_{} − tip_{}|", m.id, reference.id), run_style(i).0, 3, diff));
        }
        for (i, m) in self.r.runs.iter().enumerate() {
            v.push((format!("tracking error, {}", m.id), run_light(i), 1, track(&m.output.trajectory.rows)));
        }
        v
    }

    /// |p| and |L| of each model (rows without momentum columns are left out).
    fn momentum_series(&self) -> Vec<LogSeries> {
        let series = |rows: &[Row], angular: bool| -> Vec<(Real, Real)> {
            decimate(rows, 1500)
                .iter()
                .filter_map(|r| if angular { r.angular_momentum.map(Real::abs) } else { r.momentum.map(|p| p.norm()) }.map(|v| (r.t, v)))
                .collect()
        };
        let mut v: Vec<LogSeries> = Vec::new();
        for (i, m) in self.r.runs.iter().enumerate() {
            let rows = &m.output.trajectory.rows;
            v.push((format!("|p| {}", m.id), run_style(i).0, 2, series(rows, false)));
            v.push((format!("|L| {}", m.id), run_light(i), 2, series(rows, true)));
        }
        v
    }

    /// The tolerance lines of the tip panel.
    fn tip_levels(&self) -> Vec<Level> {
        let mut tips: Vec<Real> = self.r.against_reference().map(|c| c.tip_tolerance).collect();
        tips.sort_by(|a, b| a.total_cmp(b));
        tips.dedup();
        let mut v: Vec<Level> = tips.into_iter().map(|t| (t, format!("tip tolerance {}", fmt_length(t)))).collect();
        if let Some(c) = self.r.pairs.first() {
            let lost = c.tolerances.lost_tracking;
            v.push((lost, format!("tracking lost above {}", fmt_length(lost))));
        }
        v
    }

    /// The tolerance lines of the momentum panel; one line where |p| and |L| share a value.
    fn momentum_levels(&self) -> Vec<Level> {
        let mut v = Vec::new();
        for m in &self.r.runs {
            let (model, p, l) = (m.id.as_str(), m.tolerances.momentum, m.tolerances.angular_momentum);
            if p == l {
                v.push((p, format!("{model} tolerance {}", fmt_num(p))));
            } else {
                v.push((p, format!("{model} |p| tolerance {}", fmt_num(p))));
                v.push((l, format!("{model} |L| tolerance {}", fmt_num(l))));
            }
        }
        v
    }

    /// The two panels' axes: every value and tolerance in view on a log axis.
    fn axes(&self) -> [(PanelAxes, LogAxis); 2] {
        let panel = |name: &str, series: Vec<LogSeries>, levels: Vec<Level>| {
            let values: Vec<Real> = series.iter().flat_map(|s| s.3.iter().map(|p| p.1)).chain(levels.iter().map(|l| l.0)).collect();
            let log = LogAxis::of_values(values.iter().copied());
            (PanelAxes { plot: "drift", panel: name.into(), x: time_axis(self.r), y: log.range, y_below: log.below }, log)
        };
        [
            panel("tip difference and tracking errors", self.tip_series(), self.tip_levels()),
            panel("momentum drift", self.momentum_series(), self.momentum_levels()),
        ]
    }

    /// One log panel (the tip panel when `top`): its lines, tolerance levels and a note for
    /// values on the bottom edge.
    fn draw_panel<DB: JoinedStroke>(&self, area: &DrawingArea<DB, Shift>, top: bool, (ax, log): (PanelAxes, LogAxis)) -> DrawResult {
        let (caption, y_desc, series, levels, legend_levels) = if top {
            let caption = format!("Stage {} — tip difference between the models and tracking errors", self.r.stage);
            (caption, "m", self.tip_series(), self.tip_levels(), true)
        } else {
            ("momentum drift (should be zero)".to_string(), "kg m/s, kg m²/s", self.momentum_series(), self.momentum_levels(), false)
        };
        // The window judged against the reference: the earliest cutoff of those pairs.
        let cut = self.r.against_reference().filter(|c| c.cut_short).map(|c| c.judged_until).reduce(Real::min);
        let (x, y) = (ax.x, ax.y);
        let (plot, strip) = split_legend(area);
        let mut legend: Vec<(String, Mark)> = Vec::new();
        let mut chart = ChartBuilder::on(&plot)
            .caption(caption, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(x.lo..x.hi, (y.lo..y.hi).log_scale())
            .s()?;
        chart.configure_mesh().x_desc("t, s").y_desc(y_desc).y_label_formatter(&|v| format!("{v:.0e}")).draw().s()?;
        if let Some(cut) = cut.filter(|_| legend_levels) {
            chart.draw_series(std::iter::once(Rectangle::new([(cut, y.lo), (x.hi, y.hi)], BLACK.mix(0.07).filled()))).s()?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("not judged: tracking lost at {cut:.2} s"),
                    (cut + 0.01 * x.hi, y.hi / 2.0),
                    ("sans-serif", 12),
                )))
                .s()?;
        }
        for (v, label) in levels {
            chart.draw_series(DashedLineSeries::new(vec![(x.lo, v), (x.hi, v)], 6, 4, BLACK.stroke_width(1))).s()?;
            if legend_levels {
                legend.push((label, Mark::Dashed));
            } else {
                chart.draw_series(std::iter::once(Text::new(label, (x.lo + 0.01 * (x.hi - x.lo), v * 1.4), ("sans-serif", 11)))).s()?;
            }
        }
        for (label, color, width, pts) in series {
            let pts: Vec<(Real, Real)> = pts.into_iter().map(|(t, v)| (t, log.place(v))).collect();
            chart.draw_series(JoinedPath::series(pts, color.stroke_width(width))).s()?;
            legend.push((label, Mark::Line(color, 2)));
        }
        if let Some(note) = log.note() {
            chart.draw_series(std::iter::once(Text::new(note, (x.lo + 0.01 * (x.hi - x.lo), y.lo * 2.5), ("sans-serif", 11)))).s()?;
        }
        draw_legend_beside(&strip, 30, &legend, 11)
    }
}

impl Figure for Drift<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 640)
    }

    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let (top, bottom) = root.split_vertically(300);
        let [tip_ax, mom_ax] = self.axes();
        self.draw_panel(&top, true, tip_ax)?;
        self.draw_panel(&bottom, false, mom_ax)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_lengths_read_plainly() {
        assert_eq!(fmt_num(0.1), "0.1");
        assert_eq!(fmt_num(1e-6), "1e-6");
        assert_eq!(fmt_num(0.001), "0.001");
        assert_eq!(fmt_length(1e-3), "1 mm");
        assert_eq!(fmt_length(0.01), "1 cm");
        assert_eq!(fmt_length(2.5e-4), "250 µm");
        assert_eq!(fmt_length(0.85), "85 cm");
    }

    /// (unfilled pixels within `width / 2 - 1` px of the polyline, butt ends aside; painted
    /// pixels farther than `width / 2 + 1.5` px) after stroking `pts` `width` wide with the
    /// joined stroke or plotters' own wide path.
    fn defects(pts: &[BackendCoord], width: u32, joined: bool) -> (usize, usize) {
        let (w, h) = (240u32, 160u32);
        let style = ShapeStyle { color: BLACK.to_rgba(), filled: false, stroke_width: width };
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let mut b = BitMapBackend::with_buffer(&mut buf, (w, h));
            if joined {
                b.stroke_joined(pts, &style).unwrap()
            } else {
                b.draw_path(pts.iter().copied(), &style).unwrap()
            }
            b.present().unwrap();
        }
        let last = pts.len() - 2;
        // Distance to the polyline; `inner` is false where the nearest point is a butt end.
        let dist = |x: f64, y: f64| {
            pts.windows(2).enumerate().fold((f64::INFINITY, true), |best, (i, s)| {
                let (ax, ay, bx, by) = (s[0].0 as f64, s[0].1 as f64, s[1].0 as f64, s[1].1 as f64);
                let (dx, dy) = (bx - ax, by - ay);
                let t = (((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy).max(1e-12)).clamp(0.0, 1.0);
                let d = ((x - ax - t * dx).powi(2) + (y - ay - t * dy).powi(2)).sqrt();
                let inner = !((i == 0 && t == 0.0) || (i == last && t == 1.0));
                if d < best.0 { (d, inner) } else { best }
            })
        };
        let (mut holes, mut stray) = (0, 0);
        let r = width as f64 / 2.0;
        for y in 0..h {
            for x in 0..w {
                let (d, inner) = dist(x as f64, y as f64);
                let painted = buf[((y * w + x) * 3) as usize] < 128;
                holes += usize::from(!painted && inner && d <= r - 1.0);
                stray += usize::from(painted && d > r + 1.5);
            }
        }
        (holes, stray)
    }

    /// A thick line doubling back on itself (the arm drawn at a sharp joint, a tip path
    /// reversing): plotters fills the whole wide path as one polygon, which spikes out at
    /// such a vertex; the joined stroke covers the line and nothing else.
    #[test]
    fn a_thick_bitmap_line_is_covered_without_spikes() {
        let hairpin: Vec<BackendCoord> = vec![(120, 20), (200, 60), (121, 24), (200, 100), (120, 140)];
        let circle: Vec<BackendCoord> = (0..=300)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 300.0;
                ((60.0 + 40.0 * a.cos()).round() as i32, (80.0 + 40.0 * a.sin()).round() as i32)
            })
            .collect();
        for (name, pts) in [("hairpin", &hairpin), ("circle of 1-px segments", &circle)] {
            for width in [2, 3, 5] {
                assert_eq!(defects(pts, width, true), (0, 0), "{name}, width {width}");
            }
        }
        let (_, stray) = defects(&hairpin, 5, false);
        assert!(stray > 20, "plotters' own wide path no longer spikes ({stray} px): the test guards nothing");
    }
}

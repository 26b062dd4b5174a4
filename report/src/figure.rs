//! The one figure type of every picture xcheck draws ([`Figure`]): drawn with plotters to
//! SVG and, when asked, PNG ([`render`]), with the shipped DejaVu Sans registered on first
//! use; legends beside the data ([`draw_legend_beside`]); lines wider than a pixel joined at
//! their vertices ([`JoinedPath`]). The stage plots, the studies' figures and the campaign's
//! maps are all `Figure`s.

use std::sync::Once;

use plotters::backend::{PixelFormat, SVGBackend};
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};

use judge::CompareError;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers the shipped font as `sans-serif` (idempotent).
pub fn register_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// A legend entry: a short line in `color`.
pub fn legend_line(color: RGBColor, width: u32) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(width))
}

/// Draws the legend of `chart` in a framed, nearly opaque box at `pos`.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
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
pub const LEGEND_W: u32 = 210;

/// How a legend entry is marked.
pub enum Mark {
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
pub fn split_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let w = area.dim_in_pixel().0;
    area.split_horizontally(w.saturating_sub(LEGEND_W))
}

/// Draws `entries` top down in `strip` (from [`split_legend`]), where they hide no data.
pub fn draw_legend_beside<DB: DrawingBackend>(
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
    pub name: String,
    /// Caption for the report.
    pub title: String,
    /// The SVG document.
    pub svg: String,
    /// The PNG file's bytes, when one was asked for.
    pub png: Option<Vec<u8>>,
}

pub type DrawResult = Result<(), String>;

pub trait Ctx<T> {
    fn s(self) -> Result<T, String>;
}
impl<T, E: std::fmt::Display> Ctx<T> for Result<T, E> {
    fn s(self) -> Result<T, String> {
        self.map_err(|e| e.to_string())
    }
}

/// A figure that can be drawn on the SVG and the bitmap backend.
pub trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// A backend that strokes a polyline wider than a pixel without gaps at its vertices.
pub trait JoinedStroke: DrawingBackend {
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
pub struct JoinedPath<C> {
    points: Vec<C>,
    style: ShapeStyle,
}

impl<C> JoinedPath<C> {
    /// The path as a one-element series.
    pub fn series(points: Vec<C>, style: impl Into<ShapeStyle>) -> std::iter::Once<Self> {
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

/// `fig` drawn as SVG and, when `png`, as PNG: the plot `name` captioned `title`. Every
/// picture of the report, the studies and the campaign is drawn here.
pub fn render<F: Figure>(fig: &F, name: impl Into<String>, title: String, png: bool) -> Result<Plot, CompareError> {
    register_font();
    let name = name.into();
    let err = |message: String| CompareError::Plot { name: name.clone(), message };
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

#[cfg(test)]
mod tests {
    use super::*;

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

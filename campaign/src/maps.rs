//! The sweep's pictures drawn: maps over two varied keys (a colour per category, or the
//! least clearance on a diverging colour scale with its zero contour) and histograms of the
//! models' differences. Every legend sits in a strip right of its chart, where it hides no
//! data; the base scenario's position is ringed on every map. Each picture is drawn once
//! by the report's renderer ([`report::figure::render`]) as SVG and as PNG, in the report's
//! palette.
//!
//! The zero contour is linear interpolation between neighbouring cases (marching squares):
//! it is drawn only where the cases fill a full grid of the two keys and is only as exact
//! as that grid; the clearance between grid points is not computed.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::file::SweepError;
use report::figure::{Ctx, DrawResult, Figure, JoinedStroke, Mark, Plot, draw_legend_beside};
pub(super) use report::palette::{BLUE, GREEN, GREY, ORANGE, PURPLE, RED};

/// How the points of a map are coloured.
pub(super) enum Fill {
    /// A category per point: its index into the legend of labels and colours.
    Categories { of: Vec<usize>, legend: Vec<(&'static str, RGBColor)> },
    /// A least clearance per point (m; None: not run or no obstacle).
    Clearance(Vec<Option<f64>>),
}

/// A map: one point per case at its values of the two keys.
pub(super) struct MapData {
    pub keys: [String; 2],
    pub points: Vec<(f64, f64)>,
    pub fill: Fill,
    /// The base scenario's position and its legend label.
    pub base: Option<((f64, f64), String)>,
}

/// A histogram of log10 values per series.
pub(super) struct HistData {
    pub label: String,
    pub series: Vec<(String, Vec<f64>)>,
}

/// Picture sizes, px: a map, a histogram, and the legend strip right of either chart.
pub(super) const MAP_SIZE: (u32, u32) = (820, 480);
pub(super) const HIST_SIZE: (u32, u32) = (760, 460);
const STRIP: u32 = 260;
const FONT: u32 = 13;

fn split<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let w = root.dim_in_pixel().0;
    root.split_horizontally(w.saturating_sub(STRIP))
}

fn span(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    v.fold(None, |r, x| Some(r.map_or((x, x), |(a, b): (f64, f64)| (a.min(x), b.max(x)))))
}

/// The least clearance's colour: reds below 0 (darker deeper), blues above (darker farther).
fn clearance_colour(v: Option<f64>, (lo, hi): (f64, f64)) -> RGBColor {
    let mix = |a: RGBColor, b: RGBColor, t: f64| {
        let t = t.clamp(0.0, 1.0);
        let c = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
        RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
    };
    match v {
        None => GREY,
        Some(v) if v < 0.0 => mix(RGBColor(252, 187, 161), RGBColor(165, 15, 21), if lo < 0.0 { v / lo } else { 1.0 }),
        Some(v) => mix(RGBColor(198, 219, 239), RGBColor(8, 48, 107), if hi > 0.0 { v / hi } else { 0.0 }),
    }
}

/// The segments where `values` cross zero between grid neighbours (marching squares,
/// linear along each edge), or None when the points are not a full grid of their distinct
/// x and y with a value at each.
pub(super) fn zero_contour(points: &[(f64, f64)], values: &[Option<f64>]) -> Option<Vec<[(f64, f64); 2]>> {
    let distinct = |f: fn(&(f64, f64)) -> f64| {
        let mut v: Vec<f64> = points.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (xs, ys) = (distinct(|p| p.0), distinct(|p| p.1));
    let nx = xs.len();
    if nx < 2 || ys.len() < 2 || nx * ys.len() != points.len() {
        return None;
    }
    let mut grid: Vec<Option<f64>> = vec![None; points.len()];
    for (p, v) in points.iter().zip(values) {
        let i = xs.binary_search_by(|x| x.total_cmp(&p.0)).ok()?;
        let j = ys.binary_search_by(|y| y.total_cmp(&p.1)).ok()?;
        if grid[j * nx + i].replace((*v)?).is_some() {
            return None;
        }
    }
    let at = |i: usize, j: usize| grid[j * nx + i].expect("every grid point holds a value");
    let mut segments = Vec::new();
    for j in 0..ys.len() - 1 {
        for i in 0..nx - 1 {
            // The cell's corners counter-clockwise; edge k joins corner k to corner k + 1.
            let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let (v, p) = (c.map(|(a, b)| at(a, b)), c.map(|(a, b)| (xs[a], ys[b])));
            let mut cross = Vec::new();
            for k in 0..4 {
                let (a, b) = (k, (k + 1) % 4);
                if (v[a] < 0.0) != (v[b] < 0.0) {
                    let t = v[a] / (v[a] - v[b]);
                    cross.push((p[a].0 + t * (p[b].0 - p[a].0), p[a].1 + t * (p[b].1 - p[a].1)));
                }
            }
            match cross.len() {
                2 => segments.push([cross[0], cross[1]]),
                // A saddle: the cell's mean decides whether corners 0 and 2 join through it.
                4 if (v.iter().sum::<f64>() < 0.0) == (v[0] < 0.0) => {
                    segments.extend([[cross[0], cross[1]], [cross[2], cross[3]]]);
                }
                4 => segments.extend([[cross[3], cross[0]], [cross[1], cross[2]]]),
                _ => {}
            }
        }
    }
    Some(segments)
}

/// The colour bar of a clearance map, top down from `top`; returns the y below it.
fn colour_bar<DB: DrawingBackend>(strip: &DrawingArea<DB, Shift>, top: i32, range: (f64, f64)) -> Result<i32, String> {
    let (lo, hi) = range;
    let (x0, w, h) = (12, 20, 160);
    strip.draw(&Text::new("least clearance (mm)", (6, top), ("sans-serif", FONT))).s()?;
    let y0 = top + 22;
    let y_of = |v: f64| y0 + if hi > lo { ((hi - v) / (hi - lo) * h as f64).round() as i32 } else { 0 };
    for k in 0..h {
        let v = hi - (hi - lo) * k as f64 / h as f64;
        strip.draw(&Rectangle::new([(x0, y0 + k), (x0 + w, y0 + k + 1)], clearance_colour(Some(v), range).filled())).s()?;
    }
    strip.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], BLACK.stroke_width(1))).s()?;
    let mut ticks = vec![hi, lo];
    if lo < 0.0 && hi > 0.0 {
        ticks.push(0.0);
    }
    for v in ticks {
        let y = y_of(v);
        strip.draw(&PathElement::new(vec![(x0 + w, y), (x0 + w + 5, y)], BLACK.stroke_width(1))).s()?;
        strip.draw(&Text::new(format!("{:+.1}", v * 1e3), (x0 + w + 9, y - FONT as i32 / 2), ("sans-serif", FONT))).s()?;
    }
    Ok(y0 + h + 12)
}

/// Draws a map: the points, the zero contour of a clearance map, the base position, and
/// the legend beside the chart.
pub(super) fn draw_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, m: &MapData, title: &str) -> DrawResult {
    let (area, strip) = split(root);
    let base = m.base.as_ref().map(|b| b.0);
    let (xr, yr) = (span(m.points.iter().chain(&base).map(|p| p.0)), span(m.points.iter().chain(&base).map(|p| p.1)));
    let pad = |(a, b): (f64, f64)| if b > a { (b - a) * 0.05 } else { a.abs().max(1.0) * 0.05 };
    let padded = |r: Option<(f64, f64)>| r.map_or(0.0..1.0, |r| r.0 - pad(r)..r.1 + pad(r));
    let mut chart = ChartBuilder::on(&area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(padded(xr), padded(yr))
        .s()?;
    chart.configure_mesh().x_desc(m.keys[0].as_str()).y_desc(m.keys[1].as_str()).light_line_style(WHITE.mix(0.0)).draw().s()?;
    // Half-width of a marker: neighbours on a 20 × 20 grid just touch.
    let size = (110.0 / (m.points.len().max(1) as f64).sqrt()).clamp(2.0, 9.0) as i32;
    let range = match &m.fill {
        Fill::Clearance(v) => span(v.iter().flatten().copied()).unwrap_or((0.0, 0.0)),
        Fill::Categories { .. } => (0.0, 0.0),
    };
    let colour = |k: usize| match &m.fill {
        Fill::Categories { of, legend } => legend[of[k]].1,
        Fill::Clearance(v) => clearance_colour(v[k], range),
    };
    let square =
        |k: usize, &(x, y): &(f64, f64)| EmptyElement::at((x, y)) + Rectangle::new([(-size, -size), (size, size)], colour(k).filled());
    chart.draw_series(m.points.iter().enumerate().map(|(k, p)| square(k, p))).s()?;
    let mut entries: Vec<(String, Mark)> = Vec::new();
    let mut top = 40;
    match &m.fill {
        Fill::Categories { of, legend } => {
            for (k, (label, c)) in legend.iter().enumerate() {
                entries.push((format!("{label} ({})", of.iter().filter(|&&x| x == k).count()), Mark::Solid(*c)));
            }
        }
        Fill::Clearance(values) => {
            if let Some(segments) = zero_contour(&m.points, values) {
                chart.draw_series(segments.iter().map(|s| PathElement::new(s.to_vec(), BLACK.stroke_width(2)))).s()?;
                entries.push(("zero clearance (between cases)".into(), Mark::Line(BLACK, 2)));
            }
            let none = values.iter().filter(|v| v.is_none()).count();
            if none > 0 {
                entries.push((format!("not run ({none})"), Mark::Solid(GREY)));
            }
            if !values.iter().all(Option::is_none) {
                top = colour_bar(&strip, top, range)?;
            }
        }
    }
    if let Some(((x, y), label)) = &m.base {
        chart.draw_series(std::iter::once(EmptyElement::at((*x, *y)) + Circle::new((0, 0), size + 4, BLACK.stroke_width(2)))).s()?;
        entries.push((label.clone(), Mark::Ring));
    }
    draw_legend_beside(&strip, top, &entries, FONT)?;
    root.present().s()
}

/// Draws a histogram of each series, the legend beside it.
pub(super) fn draw_hist<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, h: &HistData, title: &str) -> DrawResult {
    let (area, strip) = split(root);
    let (lo, hi) = match span(h.series.iter().flat_map(|s| s.1.iter().copied())) {
        Some((lo, hi)) => ((lo - 0.25).floor(), (hi + 0.25).ceil()),
        None => (-6.0, 0.0),
    };
    let bins = 40usize;
    let w = (hi - lo) / bins as f64;
    let counts: Vec<Vec<usize>> = h
        .series
        .iter()
        .map(|(_, v)| {
            let mut c = vec![0usize; bins];
            for &x in v {
                c[(((x - lo) / w) as usize).min(bins - 1)] += 1;
            }
            c
        })
        .collect();
    let top = counts.iter().flatten().copied().max().unwrap_or(1).max(1);
    let mut chart = ChartBuilder::on(&area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(lo..hi, 0usize..top + top / 10 + 1)
        .s()?;
    chart.configure_mesh().x_desc(h.label.as_str()).y_desc("rows").draw().s()?;
    let mut entries = Vec::new();
    for (k, ((name, _), c)) in h.series.iter().zip(&counts).enumerate() {
        let colour = report::palette::RUN_COLORS[(k + 1) % report::palette::RUN_COLORS.len()];
        chart
            .draw_series(c.iter().enumerate().filter(|(_, n)| **n > 0).map(|(i, &n)| {
                let x0 = lo + w * i as f64;
                Rectangle::new([(x0 + w * 0.1, 0), (x0 + w * 0.9, n)], colour.mix(0.55).filled())
            }))
            .s()?;
        entries.push((name.clone(), Mark::Box(colour)));
    }
    draw_legend_beside(&strip, 40, &entries, FONT)?;
    root.present().s()
}

/// A map as the report's [`Figure`].
pub(super) struct MapFigure {
    pub data: MapData,
    pub title: String,
}

impl Figure for MapFigure {
    fn size(&self) -> (u32, u32) {
        MAP_SIZE
    }
    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        draw_map(root, &self.data, &self.title)
    }
}

/// A histogram as the report's [`Figure`].
pub(super) struct HistFigure {
    pub data: HistData,
    pub title: String,
}

impl Figure for HistFigure {
    fn size(&self) -> (u32, u32) {
        HIST_SIZE
    }
    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        draw_hist(root, &self.data, &self.title)
    }
}

/// `fig` drawn by the report ([`report::figure::render`]) as the picture `name`, SVG and PNG.
pub(super) fn picture(fig: &impl Figure, name: String, caption: String) -> Result<Plot, SweepError> {
    report::figure::render(fig, name, caption, true).map_err(|e| match e {
        judge::CompareError::Plot { name, message } => SweepError::Plot { name, message },
        e => SweepError::Plot { name: "picture".into(), message: e.to_string() },
    })
}

#[cfg(test)]
mod tests {
    use super::zero_contour;

    #[test]
    fn the_zero_contour_of_a_plane_lies_where_it_vanishes() {
        // v = x - 0.25 on a 3 × 2 grid: zero on the line x = 0.25, crossed in one cell.
        let pts: Vec<(f64, f64)> = [0.0, 0.5, 1.0].iter().flat_map(|&x| [0.0, 1.0].map(|y| (x, y))).collect();
        let v: Vec<Option<f64>> = pts.iter().map(|p| Some(p.0 - 0.25)).collect();
        let segs = zero_contour(&pts, &v).unwrap();
        assert_eq!(segs.len(), 1);
        for (x, _) in segs[0] {
            assert!((x - 0.25).abs() < 1e-12, "{segs:?}");
        }
        // Not a full grid, or a case without a value: no contour.
        assert!(zero_contour(&pts[1..], &v[1..]).is_none());
        let mut holes = v.clone();
        holes[2] = None;
        assert!(zero_contour(&pts, &holes).is_none());
    }
}

//! The scaling study's files: its figure (time per simulated second against n, log-log,
//! one line per model with its fitted exponent) and the writer of all five.

use plotters::coord::Shift;
use plotters::prelude::*;
use report::axes::LogAxis;
use report::figure::{Ctx, DrawResult, Figure, JoinedPath, JoinedStroke, Mark, draw_legend_beside};
use report::palette::RUN_COLORS;
use space_robot::math::Real;

use std::path::{Path, PathBuf};

use judge::CompareError;
use report::figure::render;

use crate::scale::{Fit, LARGE_FROM, Study, exponent_text};

/// One model's line: its fit, colour and (n, time per simulated s) points.
type Line<'a> = (&'a Fit, RGBColor, Vec<(Real, Real)>);

/// Width of the legend strip, px: wider than the stage plots' for the exponents.
const LEGEND_W: u32 = 260;

/// Time per simulated second against n, log-log: one line per model with markers at the
/// points, and a dashed slope-1 guide (time ∝ n) half a step below the lowest first point.
struct ScalePlot<'a> {
    /// The study drawn.
    pub study: &'a Study,
}

impl ScalePlot<'_> {
    /// Each model's (n, time per simulated s) and colour (its place among the fits).
    fn lines(&self) -> Vec<Line<'_>> {
        self.study
            .fits
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let pts: Vec<(Real, Real)> = self
                    .study
                    .points
                    .iter()
                    .filter(|p| p.model == f.model)
                    .map(|p| (p.links as Real, p.time_per_simulated_second))
                    .collect();
                (f, RUN_COLORS[i % RUN_COLORS.len()], pts)
            })
            .filter(|l| !l.2.is_empty())
            .collect()
    }

    /// The slope-1 guide over the sizes: through half the least time at the smallest n.
    fn guide(&self) -> Vec<(Real, Real)> {
        let pts = &self.study.points;
        let n0 = pts.iter().map(|p| p.links).min().unwrap_or(6) as Real;
        let n1 = pts.iter().map(|p| p.links).max().unwrap_or(6) as Real;
        let t0 = pts.iter().filter(|p| p.links as Real == n0).map(|p| p.time_per_simulated_second).fold(Real::INFINITY, Real::min);
        vec![(n0, t0 / 2.0), (n1, t0 / 2.0 * n1 / n0)]
    }
}

impl Figure for ScalePlot<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 600)
    }

    fn draw<DB: JoinedStroke>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let (lines, guide) = (self.lines(), self.guide());
        let y = LogAxis::of_values(lines.iter().flat_map(|l| l.2.iter().map(|p| p.1)).chain(guide.iter().map(|p| p.1)));
        let mut sizes: Vec<Real> = self.study.points.iter().map(|p| p.links as Real).collect();
        sizes.sort_by(Real::total_cmp);
        sizes.dedup();
        let (n0, n1) = (sizes[0], sizes[sizes.len() - 1]);
        let (plot, strip) = root.split_horizontally(root.dim_in_pixel().0.saturating_sub(LEGEND_W));
        let mut chart = ChartBuilder::on(&plot)
            .caption(
                format!("Scaling with the number of links, stage {} ({} s simulated)", self.study.stage, self.study.duration),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d((n0 / 1.3..n1 * 1.3).log_scale().with_key_points(sizes.clone()), (y.range.lo..y.range.hi).log_scale())
            .s()?;
        chart
            .configure_mesh()
            .x_desc("links n")
            .y_desc("time per simulated second, s")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .s()?;
        let mut legend: Vec<(String, Mark)> = Vec::new();
        chart.draw_series(DashedLineSeries::new(guide, 6, 4, BLACK.stroke_width(1))).s()?;
        for (f, color, pts) in lines {
            chart.draw_series(JoinedPath::series(pts.clone(), color.stroke_width(2))).s()?;
            chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, color.filled()))).s()?;
            let large = f.exponent_large.map_or(String::new(), |p| format!(" (n ≥ {LARGE_FROM}: {p:.2})"));
            legend.push((format!("{}: p = {}{large}", f.model, exponent_text(f.exponent)), Mark::Line(color, 2)));
        }
        legend.push(("slope 1 (time ∝ n)".into(), Mark::Dashed));
        draw_legend_beside(&strip, 40, &legend, 12)
    }
}

impl Study {
    /// Writes `scale.csv`, `scale.md`, `scale.json` (with `provenance`), `scale.png` and
    /// `scale.svg` into `dir`, all or nothing.
    pub fn write(&self, dir: &Path, provenance: &space_robot::provenance::Provenance) -> Result<Vec<PathBuf>, CompareError> {
        let json = report::json::Document::new(provenance, self).to_json();
        let plot = render(&ScalePlot { study: self }, "scale", "Scaling with the number of links".into(), true)?;
        crate::study::write_study_files(dir, "scale", Some(self.to_csv()), self.to_markdown(), json, plot)
    }
}

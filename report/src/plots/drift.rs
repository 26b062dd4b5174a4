//! `drift`: tip difference to the reference and every model's momentum drift, on log axes.

use plotters::coord::Shift;
use plotters::prelude::*;
use space_robot::math::Real;
use space_robot::trajectory::Row;

use judge::StageResult;

use super::samples::*;
use crate::axes::{LogAxis, PanelAxes};
use crate::figure::{Ctx, DrawResult, Figure, JoinedPath, JoinedStroke, Mark, draw_legend_beside, split_legend};
use crate::format::{fmt_length, fmt_num};
use crate::palette::*;

pub(super) struct Drift<'a> {
    pub(super) r: &'a StageResult,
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
    pub(super) fn axes(&self) -> [(PanelAxes, LogAxis); 2] {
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

//! `distances`: pseudo-distance along the arm and exact clearance vs time, per obstacle.

use plotters::coord::Shift;
use plotters::prelude::*;
use space_robot::Model;
use space_robot::math::Real;
use space_robot::trajectory::Row;

use judge::StageResult;

use super::samples::*;
use crate::axes::{AxisRange, PanelAxes};
use crate::figure::{Ctx, DrawResult, Figure, JoinedPath, JoinedStroke, draw_legend, legend_line};
use crate::palette::*;

pub(super) struct Distances<'a> {
    pub(super) model: &'a Model,
    pub(super) r: &'a StageResult,
}

impl Distances<'_> {
    /// Pseudo-distance along the arm (`col` 0) or exact clearance (1) of obstacle `k`.
    fn value(row: &Row, k: usize, col: usize) -> Real {
        if col == 0 { row.obstacles[k].pseudo_arm } else { row.obstacles[k].clearance }
    }

    /// Per obstacle, the pseudo-distance panel then the clearance panel: every sample of
    /// both runs and zero in view, 5 % padding below and 30 % above, where the legend sits.
    pub(super) fn axes(&self) -> Vec<PanelAxes> {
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

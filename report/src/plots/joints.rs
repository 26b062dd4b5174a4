//! `joints`: joint angles vs time, the active pair of each schedule segment shaded.

use plotters::coord::Shift;
use plotters::prelude::*;
use space_robot::math::Real;
use space_robot::trajectory::Row;

use judge::StageResult;

use super::samples::*;
use crate::axes::{AxisRange, PanelAxes};
use crate::figure::{Ctx, DrawResult, Figure, JoinedPath, JoinedStroke, Mark, draw_legend_beside, split_legend};
use crate::palette::*;

pub(super) struct Joints<'a> {
    pub(super) r: &'a StageResult,
}

impl Joints<'_> {
    /// Every joint angle of both runs, 8 % below and 12 % above (room for the labels).
    pub(super) fn axes(&self) -> PanelAxes {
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

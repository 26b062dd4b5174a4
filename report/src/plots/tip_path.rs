//! `tip_path`: every run's tip path and the reference, the obstacles with their barrier
//! circles and traces, the arm at a few instants; equal axis scales.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use space_robot::Model;
use space_robot::math::{Real, Vec2};
use space_robot::obstacles::Obstacle;
use space_robot::robot::Kinematics;

use judge::StageResult;

use super::samples::*;
use crate::axes::{AxisRange, PanelAxes};
use crate::figure::{Ctx, DrawResult, Figure, JoinedPath, JoinedStroke, LEGEND_W, Mark, draw_legend_beside, split_legend};
use crate::palette::*;

pub(super) struct TipPath<'a> {
    pub(super) model: &'a Model,
    pub(super) r: &'a StageResult,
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
    pub(super) fn axes(&self) -> PanelAxes {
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

/// The tip-path chart: x and y in metres.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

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
            self.draw_obstacle(&mut chart, o, OBSTACLE_COLORS[i % OBSTACLE_COLORS.len()], &mut legend)?;
        }
        self.draw_arms(&mut chart)?;
        self.draw_paths(&mut chart, &mut legend)?;
        legend.push(("active joints".into(), Mark::Ring));
        draw_legend_beside(&strip, 40, &legend, 13)
    }
}

impl TipPath<'_> {
    /// Draws obstacle `o` in colour `c` with its barrier circle (and, moving, its trace and
    /// its shape at the arm's instants), and adds its legend entry.
    fn draw_obstacle<DB: JoinedStroke>(
        &self,
        chart: &mut Chart<'_, DB>,
        o: &Obstacle,
        c: RGBColor,
        legend: &mut Vec<(String, Mark)>,
    ) -> DrawResult {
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
            return Ok(());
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
        Ok(())
    }

    /// Draws every run's arm at the drawn instants, later instants darker.
    fn draw_arms<DB: JoinedStroke>(&self, chart: &mut Chart<'_, DB>) -> DrawResult {
        let mut kin = Kinematics::new(self.model.robot.n);
        let inst = instants(self.r);
        for (i, m) in self.r.runs.iter().enumerate() {
            let (tr, (color, width)) = (&m.output.trajectory, run_style(i));
            for (ii, &t) in inst.iter().enumerate() {
                let Some(row) = row_at(&tr.rows, t) else { continue };
                let alpha = 0.35 + 0.5 * (ii as f64 / inst.len().max(1) as f64);
                // The reference run's arm is labelled with its instant.
                let label = (i == 0).then_some(t);
                self.draw_arm(chart, &mut kin, row, color.mix(alpha), width, label)?;
            }
        }
        Ok(())
    }

    /// Draws the arm of `row` in `color`: the base's outline, the links, the joints, the
    /// active joints ringed, and the time `label` at the tip when given.
    fn draw_arm<DB: JoinedStroke>(
        &self,
        chart: &mut Chart<'_, DB>,
        kin: &mut Kinematics,
        row: &space_robot::trajectory::Row,
        color: RGBAColor,
        width: u32,
        label: Option<Real>,
    ) -> DrawResult {
        let (pts, sq) = arm_points(self.model, kin, row);
        let style = color.stroke_width(width);
        let mut outline: Vec<(Real, Real)> = sq.iter().map(|p| (p.x, p.y)).collect();
        outline.push(outline[0]);
        chart.draw_series(JoinedPath::series(outline, style)).s()?;
        let arm: Vec<(Real, Real)> = pts.iter().map(|p| (p.x, p.y)).collect();
        chart.draw_series(JoinedPath::series(arm.clone(), style)).s()?;
        chart.draw_series(arm.iter().map(|&p| Circle::new(p, 3, color.filled()))).s()?;
        for &j in &row.active {
            let p = pts[j - 1];
            chart.draw_series(std::iter::once(Circle::new((p.x, p.y), 7, BLACK.stroke_width(2)))).s()?;
        }
        if let Some(t) = label {
            let tip = pts[pts.len() - 1];
            chart.draw_series(std::iter::once(Text::new(format!("t = {t:.1} s"), (tip.x, tip.y), ("sans-serif", 13)))).s()?;
        }
        Ok(())
    }

    /// Draws the reference path and every run's tip path, with their legend entries.
    fn draw_paths<DB: JoinedStroke>(&self, chart: &mut Chart<'_, DB>, legend: &mut Vec<(String, Mark)>) -> DrawResult {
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
        Ok(())
    }
}

/// The centre of obstacle `o` at 241 times over the stage (only t = 0 for a static one).
fn obstacle_trace<'a>(model: &'a Model, o: &'a Obstacle) -> impl Iterator<Item = Vec2> + 'a {
    let n = if o.motion.is_static() { 0 } else { 240 };
    (0..=n).map(move |k| o.center_at(model.scenario.duration * k as Real / n.max(1) as Real))
}

//! Convergence to the rigid reference, the heart of the validation: the bond graph's soft
//! pads approach rigid joints as their stiffness grows (pad damping scaled with it, so the
//! pads' relaxation time R/K stays the paper's 0.2 s), and Rapier approaches the rigid
//! model as its step falls. Each family's measured order is the slope of log(tip
//! difference) against log(parameter).
//!
//! ```no_run
//! let s = space_robot::Scenario::paper();
//! let study = studies::convergence::run(&s, "III", 2.0, &Default::default()).unwrap();
//! assert!((study.pad_order - 1.0).abs() < 0.1);
//! ```

use std::path::{Path, PathBuf};

use judge::{ModelSettings, Registry};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use space_robot::math::Real;
use space_robot::run::NoProgress;
use space_robot::{Limits, Scenario};

use crate::study::{first_seconds, log_log_slope, max_tip_distance};
use judge::CompareError;
use report::figure::{Ctx, DrawResult, Figure, draw_legend, legend_line, render};

/// Pad stiffnesses of the study, N/m (the paper's 5e4 first).
pub const PAD_STIFFNESSES: [Real; 3] = [5e4, 5e5, 5e6];
/// Rapier steps of the study, s.
pub const RAPIER_STEPS: [Real; 3] = [1e-3, 5e-4, 2.5e-4];

/// One point: the parameter and the largest tip difference from the rigid run, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Point {
    /// Pad stiffness, N/m, or Rapier step, s.
    pub parameter: Real,
    /// Max |tip − tip_rigid| over the run, m.
    pub tip_difference: Real,
}

/// The convergence study of one stage.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Study {
    /// The stage.
    pub stage: String,
    /// Simulated time, s.
    pub duration: Real,
    /// The bond graph at [`PAD_STIFFNESSES`].
    pub pads: Vec<Point>,
    /// Rapier at [`RAPIER_STEPS`].
    pub rapier: Vec<Point>,
    /// Fitted order in 1/K (least squares on the logs).
    pub pad_order: Real,
    /// Fitted order in dt.
    pub rapier_order: Real,
}

fn model_error(e: space_robot::run::SimulationError, model: &str, stage: &str) -> CompareError {
    CompareError::Simulation { model: model.into(), stage: stage.into(), source: e }
}

/// Runs the study on the first `duration` s of `stage` (the value of `--convergence`, and
/// blamed on it: a whole number of sample intervals within the scenario's duration),
/// validated within `limits`.
pub fn run(s: &Scenario, stage: &str, duration: Real, limits: &Limits) -> Result<Study, CompareError> {
    let s = first_seconds(s, stage, "--convergence", duration, limits)?;
    let st = s.stages[0].clone();
    let registry = Registry::builtin();
    let run = |id: &str, settings: &ModelSettings, s: &Scenario| {
        registry.build(id, settings).expect("a built-in model").run(s, &st, &NoProgress).map_err(|e| model_error(e, id, stage))
    };
    let rigid = run("rigid", &ModelSettings::default(), &s)?;
    let mut pads = Vec::new();
    for k in PAD_STIFFNESSES {
        let mut sk = s.clone();
        sk.pads.damping = s.pads.damping * k / s.pads.stiffness;
        sk.pads.stiffness = k;
        let out = run("bondgraph", &ModelSettings::default(), &sk)?;
        pads.push(Point { parameter: k, tip_difference: max_tip_distance(&out.trajectory, &rigid.trajectory) });
    }
    let mut rapier = Vec::new();
    for dt in RAPIER_STEPS {
        let out = run("rapier", &ModelSettings { step: Some(dt), ..Default::default() }, &s)?;
        rapier.push(Point { parameter: dt, tip_difference: max_tip_distance(&out.trajectory, &rigid.trajectory) });
    }
    let pad_order = -log_log_slope(&pads.iter().map(|p| (p.parameter, p.tip_difference)).collect::<Vec<_>>());
    let rapier_order = log_log_slope(&rapier.iter().map(|p| (p.parameter, p.tip_difference)).collect::<Vec<_>>());
    Ok(Study { stage: stage.into(), duration, pads, rapier, pad_order, rapier_order })
}

impl Study {
    /// The study as a markdown table.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "Convergence to the rigid model, stage {} ({} s): bond graph order {:.2} in 1/K, Rapier order {:.2} in dt.\n\n| model | parameter | max tip difference from rigid (m) |\n| --- | ---: | ---: |\n",
            self.stage, self.duration, self.pad_order, self.rapier_order
        );
        for p in &self.pads {
            s += &format!("| bond graph | K = {:.0e} N/m | {:.3e} |\n", p.parameter, p.tip_difference);
        }
        for p in &self.rapier {
            s += &format!("| rapier | dt = {:.2e} s | {:.3e} |\n", p.parameter, p.tip_difference);
        }
        s
    }

    /// The study as a figure of the HTML report, its caption stating the measured orders.
    pub fn figure(&self) -> Result<report::page::ExtraFigure, CompareError> {
        let plot = render(&Convergence { study: self }, "convergence", "Convergence".into(), false)?;
        let caption = format!(
            "Convergence to the rigid reference, stage {} (first {} s): the bond graph's largest tip difference falls with order {:.2} in 1/K (pad stiffness {}), Rapier's with order {:.2} in dt ({}).",
            self.stage,
            self.duration,
            self.pad_order,
            self.pads.iter().map(|p| format!("{:.0e} N/m", p.parameter)).collect::<Vec<_>>().join(", "),
            self.rapier_order,
            self.rapier.iter().map(|p| format!("{:.2e} s", p.parameter)).collect::<Vec<_>>().join(", "),
        );
        Ok(report::page::ExtraFigure { svg: plot.svg, caption })
    }

    /// Writes `convergence.{md,json,svg,png}` into `dir`; the JSON carries `provenance`.
    pub fn write(&self, dir: &Path, provenance: &space_robot::provenance::Provenance) -> Result<Vec<PathBuf>, CompareError> {
        let plot = render(&Convergence { study: self }, "convergence", "Convergence".into(), true)?;
        let json = report::json::Document::new(provenance, self).to_json();
        crate::study::write_study_files(dir, "convergence", None, self.to_markdown(), json, plot)
    }
}

/// Two log-log panels: tip difference against 1/K and against dt.
struct Convergence<'a> {
    study: &'a Study,
}

impl Figure for Convergence<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 420)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let areas = root.split_evenly((1, 2));
        let panels = [
            ("bond graph: pad compliance 1/K, m/N", &self.study.pads, true, RGBColor(31, 119, 180), self.study.pad_order),
            ("Rapier: time step dt, s", &self.study.rapier, false, RGBColor(214, 39, 40), self.study.rapier_order),
        ];
        for (area, (xdesc, pts, invert, color, order)) in areas.iter().zip(panels) {
            let xy: Vec<(Real, Real)> =
                pts.iter().map(|p| (if invert { 1.0 / p.parameter } else { p.parameter }, p.tip_difference.max(1e-16))).collect();
            let (x0, x1) = xy.iter().fold((Real::INFINITY, 0.0 as Real), |(a, b), p| (a.min(p.0), b.max(p.0)));
            let (y0, y1) = xy.iter().fold((Real::INFINITY, 0.0 as Real), |(a, b), p| (a.min(p.1), b.max(p.1)));
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{} (order {order:.2})", if invert { "bond graph → rigid" } else { "Rapier → rigid" }), ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d((x0 / 2.0..x1 * 2.0).log_scale(), (y0 / 4.0..y1 * 3.0).log_scale())
                .s()?;
            chart
                .configure_mesh()
                .x_desc(xdesc)
                .y_desc("max |tip − tip_rigid|, m")
                .x_label_formatter(&|v| format!("{v:.0e}"))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .x_labels(5)
                .y_labels(5)
                .draw()
                .s()?;
            // A first-order slope for the eye, at half the first point so that it stays
            // visible beside a measured order of 1.
            let first = xy[0];
            let guide: Vec<(Real, Real)> = xy.iter().map(|p| (p.0, 0.5 * first.1 * p.0 / first.0)).collect();
            chart
                .draw_series(DashedLineSeries::new(guide, 6, 4, BLACK.stroke_width(1)))
                .s()?
                .label("order 1 (slope)")
                .legend(legend_line(BLACK, 1));
            chart.draw_series(LineSeries::new(xy.clone(), color.stroke_width(2))).s()?.label("measured").legend(legend_line(color, 2));
            chart.draw_series(xy.into_iter().map(|p| Circle::new(p, 4, color.filled()))).s()?;
            draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 12)?;
        }
        Ok(())
    }
}

//! Work-precision study: every bond-graph integrator over a range of tolerances or steps,
//! and the Rapier model over a range of steps and substeps, each against one reference
//! solution; wall time (median of repeats), steps, RHS evaluations, max tip error and max
//! momentum drift. Written as CSV, a markdown table and a log-log plot.
//!
//! The reference is BDF at a very tight tolerance, checked against another method family (RK4 at
//! a small step, or ESDIRK34 in the quick study); their difference is reported with the study. Rapier's error against it includes the
//! difference of the two models (the pads' deflection, about 1.8e-4 m at the start), which
//! no step size removes. The rigid model's integrators (families `rigid …`) are measured
//! against the rigid model's own reference: BDF at the same tight tolerance.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use engine::integrate::{Method, Tolerances};
use judge::{ModelSettings, Registry};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use space_robot::Scenario;
use space_robot::math::Real;
use space_robot::run::{NoProgress, RunOutput};

use crate::study::max_tip_distance;
use judge::CompareError;
use report::figure::{Ctx, DrawResult, Figure, draw_legend, legend_line, render};

/// A stepping model's step: `dt` s with `substeps` solver substeps, at most `max_steps`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Time step, s; default 1 ms.
    pub dt: Real,
    /// Solver substeps per step; default 1.
    pub substeps: usize,
    /// Most steps × substeps of one run; default the `steps` limit (5e7).
    pub max_steps: u64,
}

impl Default for Step {
    fn default() -> Self {
        Self { dt: 1e-3, substeps: 1, max_steps: space_robot::Limits::default().max_steps }
    }
}

/// One method setting to measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setting {
    /// A bond-graph integrator.
    BondGraph(Method),
    /// The Rapier model.
    Rapier(Step),
    /// A rigid-model integrator (judged against the rigid reference).
    Rigid(Method),
}

impl Setting {
    /// The method family: one line in the plot.
    pub fn family(&self) -> &'static str {
        match self {
            Setting::BondGraph(Method::Bdf(_)) => "bdf",
            Setting::BondGraph(Method::Esdirk34(_)) => "esdirk34",
            Setting::BondGraph(Method::Tsit45(_)) => "tsit45",
            Setting::BondGraph(Method::Rk4 { .. }) => "rk4",
            Setting::Rapier(s) if s.substeps == 1 => "rapier",
            Setting::Rapier(_) => "rapier (substeps)",
            Setting::Rigid(Method::Bdf(_)) => "rigid bdf",
            Setting::Rigid(Method::Esdirk34(_)) => "rigid esdirk34",
            Setting::Rigid(Method::Tsit45(_)) => "rigid tsit45",
            Setting::Rigid(Method::Rk4 { .. }) => "rigid rk4",
        }
    }

    /// The family's parameter: tolerance, step or substeps.
    pub fn label(&self) -> String {
        match self {
            Setting::BondGraph(m) => m.label(),
            Setting::Rapier(s) => format!("rapier dt={} substeps={}", engine::integrate::sci(s.dt), s.substeps),
            Setting::Rigid(m) => format!("rigid {}", m.label()),
        }
    }
}

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyPlan {
    /// Stage to run.
    pub stage: String,
    /// Runs per setting; the wall time is their median.
    pub repeats: usize,
    /// The reference: BDF at this tolerance.
    pub reference: Tolerances,
    /// The check of the reference: a method of another family (RK4 at a small step in the
    /// full study; ESDIRK34 at a tight tolerance in the quick one).
    pub reference_check: Method,
    /// The settings measured.
    pub settings: Vec<Setting>,
}

impl StudyPlan {
    /// This plan within the work budgets of `limits` (`--limit rhs`, `--limit steps`).
    pub fn within(mut self, limits: &space_robot::Limits) -> Self {
        self.reference = self.reference.within(limits);
        self.reference_check = self.reference_check.within(limits);
        for s in &mut self.settings {
            match s {
                Setting::BondGraph(m) | Setting::Rigid(m) => *m = m.within(limits),
                Setting::Rapier(st) => st.max_steps = limits.max_steps,
            }
        }
        self
    }

    /// The full study of BENCHMARKS.md on stage `stage`.
    pub fn full(stage: &str) -> Self {
        let tol = |rtol: Real| Tolerances::new(rtol, rtol * 1e-2);
        let mut settings: Vec<Setting> =
            [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10].iter().map(|&r| Setting::BondGraph(Method::Bdf(tol(r)))).collect();
        settings.extend([1e-4, 1e-5, 1e-6, 1e-7, 1e-8].iter().map(|&r| Setting::BondGraph(Method::Esdirk34(tol(r)))));
        settings.extend([1e-4, 1e-7].iter().map(|&r| Setting::BondGraph(Method::Tsit45(tol(r)))));
        settings.extend([5e-6, 2.5e-6].iter().map(|&dt| Setting::BondGraph(Method::Rk4 { dt })));
        settings.extend([1e-3, 5e-4, 2.5e-4, 1e-4].iter().map(|&dt| Setting::Rapier(Step { dt, ..Step::default() })));
        settings.extend([2, 4].iter().map(|&substeps| Setting::Rapier(Step { dt: 1e-3, substeps, ..Step::default() })));
        settings.extend([1e-4, 1e-6, 1e-8, 1e-10].iter().map(|&r| Setting::Rigid(Method::Bdf(tol(r)))));
        settings.extend([1e-4, 1e-6, 1e-8].iter().map(|&r| Setting::Rigid(Method::Esdirk34(tol(r)))));
        settings.extend([1e-4, 1e-6, 1e-8].iter().map(|&r| Setting::Rigid(Method::Tsit45(tol(r)))));
        settings.extend([5e-6, 2.5e-6].iter().map(|&dt| Setting::Rigid(Method::Rk4 { dt })));
        Self { stage: stage.into(), repeats: 3, reference: tol(1e-12), reference_check: Method::Rk4 { dt: 2.5e-6 }, settings }
    }

    /// A small study for tests and quick looks (seconds): the stiff methods and Rapier. The
    /// explicit methods, held to about 5e-6 s steps by stability, take half a minute each
    /// (the rigid model's RK4 at 5e-6 s: 39 s) and are left to the full study; the reference
    /// is checked by ESDIRK34 instead of RK4.
    pub fn quick(stage: &str) -> Self {
        let tol = |rtol: Real| Tolerances::new(rtol, rtol * 1e-2);
        Self {
            stage: stage.into(),
            repeats: 1,
            reference: tol(1e-11),
            reference_check: Method::Esdirk34(tol(1e-11)),
            settings: vec![
                Setting::BondGraph(Method::Bdf(tol(1e-5))),
                Setting::BondGraph(Method::Bdf(tol(1e-8))),
                Setting::BondGraph(Method::Esdirk34(tol(1e-6))),
                Setting::Rapier(Step { dt: 1e-3, ..Step::default() }),
                Setting::Rapier(Step { dt: 5e-4, ..Step::default() }),
                Setting::Rigid(Method::Bdf(tol(1e-6))),
                Setting::Rigid(Method::Esdirk34(tol(1e-6))),
            ],
        }
    }
}

/// One measured setting.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct StudyPoint {
    /// Method family.
    pub family: String,
    /// Full label.
    pub method: String,
    /// The run its error is measured against: `reference` or `rigid_reference` of the study.
    pub against: String,
    /// Median wall time of the whole run, s.
    pub wall_time: f64,
    /// Median time of the integration alone (wall time less the output rows), s.
    pub integration_time: f64,
    /// Simulated time per wall time.
    pub real_time_factor: f64,
    /// Accepted steps.
    pub steps: u64,
    /// RHS evaluations (0 for Rapier).
    pub rhs_evals: u64,
    /// Max |tip − reference tip| over the samples, m.
    pub max_tip_error: Real,
    /// Max |P|, kg m/s.
    pub max_linear_momentum: Real,
    /// Max |L|, kg m²/s.
    pub max_angular_momentum: Real,
}

impl StudyPoint {
    /// Method, times, factor, counts, errors and drifts, in table order: rounded for
    /// reading (`rounded`) or in full for the CSV.
    fn cells(&self, rounded: bool) -> Vec<String> {
        let f = |v: f64, prec: usize, sci: bool| match (rounded, sci) {
            (false, _) => v.to_string(),
            (true, false) => format!("{v:.prec$}"),
            (true, true) => format!("{v:.prec$e}"),
        };
        vec![
            self.method.clone(),
            f(self.wall_time, 4, false),
            f(self.integration_time, 4, false),
            f(self.real_time_factor, 0, false),
            self.steps.to_string(),
            self.rhs_evals.to_string(),
            f(self.max_tip_error, 2, true),
            f(self.max_linear_momentum, 2, true),
            f(self.max_angular_momentum, 2, true),
        ]
    }
}

/// The whole study.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Study {
    /// Scenario name.
    pub scenario: String,
    /// Stage run.
    pub stage: String,
    /// Simulated duration, s.
    pub duration: Real,
    /// Label of the reference.
    pub reference: String,
    /// Wall time of the reference, s.
    pub reference_wall_time: f64,
    /// Max tip difference between the reference and its check, m.
    pub reference_check_difference: Real,
    /// Label of the check.
    pub reference_check: String,
    /// Label of the rigid model's own reference (BDF at the reference tolerance), when the
    /// plan has rigid settings.
    pub rigid_reference: Option<String>,
    /// Every measured setting, in plan order.
    pub points: Vec<StudyPoint>,
}

fn run_setting(s: &Scenario, stage: &str, setting: Setting) -> Result<RunOutput, CompareError> {
    let st = s.stage(stage)?;
    let err = |model: &str| {
        let (model, stage) = (model.to_string(), stage.to_string());
        move |source| CompareError::Simulation { model, stage, source }
    };
    // Each model from the registry, at the setting's method or step.
    let (id, shown, settings) = match setting {
        Setting::BondGraph(method) => ("bondgraph", "bond graph", ModelSettings { method, ..Default::default() }),
        Setting::Rapier(step) => {
            let settings =
                ModelSettings { step: Some(step.dt), substeps: Some(step.substeps), max_steps: Some(step.max_steps), ..Default::default() };
            ("rapier", "rapier", settings)
        }
        Setting::Rigid(method) => ("rigid", "rigid", ModelSettings { method, ..Default::default() }),
    };
    let model = Registry::builtin().build(id, &settings).expect("a built-in model");
    model.run(s, st, &NoProgress).map_err(err(shown))
}

/// Runs the study; `progress` is told each setting's label before it runs.
pub fn run_study(s: &Scenario, plan: &StudyPlan, progress: &dyn Fn(usize, &str)) -> Result<Study, CompareError> {
    progress(0, "reference");
    let reference = run_setting(s, &plan.stage, Setting::BondGraph(Method::Bdf(plan.reference)))?;
    let check = Setting::BondGraph(plan.reference_check);
    let check_run = run_setting(s, &plan.stage, check)?;
    let rigid_reference = if plan.settings.iter().any(|x| matches!(x, Setting::Rigid(_))) {
        Some(run_setting(s, &plan.stage, Setting::Rigid(Method::Bdf(plan.reference)))?)
    } else {
        None
    };
    let mut points = Vec::with_capacity(plan.settings.len());
    for (i, &setting) in plan.settings.iter().enumerate() {
        progress(i + 1, &setting.label());
        let mut runs = Vec::with_capacity(plan.repeats.max(1));
        for _ in 0..plan.repeats.max(1) {
            runs.push(run_setting(s, &plan.stage, setting)?);
        }
        let median = |f: &dyn Fn(&RunOutput) -> f64| {
            let mut v: Vec<f64> = runs.iter().map(f).collect();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let wall = median(&|r| r.stats.wall_time);
        let integration = median(&|r| r.stats.wall_time - r.stats.output_time);
        let out = &runs[0];
        let rows = &out.trajectory.rows;
        let (against, against_label) = match (&setting, &rigid_reference) {
            (Setting::Rigid(_), Some(r)) => (r, "rigid_reference"),
            _ => (&reference, "reference"),
        };
        points.push(StudyPoint {
            family: setting.family().into(),
            method: setting.label(),
            against: against_label.into(),
            wall_time: wall,
            integration_time: integration,
            real_time_factor: s.duration / wall,
            steps: out.stats.steps,
            rhs_evals: out.stats.rhs_evals,
            max_tip_error: max_tip_distance(&out.trajectory, &against.trajectory),
            max_linear_momentum: rows.iter().filter_map(|r| r.momentum.map(|p| p.norm())).fold(0.0, Real::max),
            max_angular_momentum: rows.iter().filter_map(|r| r.angular_momentum.map(Real::abs)).fold(0.0, Real::max),
        });
    }
    Ok(Study {
        scenario: s.name.clone(),
        stage: plan.stage.clone(),
        duration: s.duration,
        reference: reference.method.clone(),
        reference_wall_time: reference.stats.wall_time,
        reference_check_difference: max_tip_distance(&check_run.trajectory, &reference.trajectory),
        reference_check: check.label(),
        rigid_reference: rigid_reference.map(|r| format!("rigid {}", r.method)),
        points,
    })
}

impl Study {
    /// The points as CSV.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "family,method,wall_time_s,integration_time_s,real_time_factor,steps,rhs_evals,max_tip_error_m,max_linear_momentum,max_angular_momentum\n",
        );
        for p in &self.points {
            let _ = writeln!(s, "{},{}", p.family, p.cells(false).join(","));
        }
        s
    }

    /// The points as a markdown table.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "Stage {} of scenario `{}`, {} s simulated. Reference: {} ({:.3} s); its check, {}, differs from it by {:.2e} m at most. Wall time includes the output rows (kinematics, pseudo-distances, exact clearances at every 0.01 s sample), the same work for every method; integration time is the rest.\n\n",
            self.stage,
            self.scenario,
            self.duration,
            self.reference,
            self.reference_wall_time,
            self.reference_check,
            self.reference_check_difference
        );
        if let Some(r) = &self.rigid_reference {
            let _ = write!(s, "The rigid model's integrators are measured against its own reference, {r}.\n\n");
        }
        s.push_str("| method | wall time (s) | integration (s) | real-time factor | steps | RHS evals | max tip error (m) | max \\|P\\| (kg m/s) | max \\|L\\| (kg m²/s) |\n");
        s.push_str("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
        for p in &self.points {
            let _ = writeln!(s, "| {} |", p.cells(true).join(" | "));
        }
        s
    }

    /// Writes `study.csv`, `study.md`, `study.json` (with `provenance`),
    /// `work_precision.png` and `.svg` into `dir`.
    pub fn write(&self, dir: &Path, provenance: &space_robot::provenance::Provenance) -> Result<Vec<PathBuf>, CompareError> {
        let json = report::json::Document::new(provenance, self).to_json();
        let plot = render(&WorkPrecision { study: self }, "work_precision", "Work-precision".into(), true)?;
        crate::study::write_study_files(dir, "study", Some(self.to_csv()), self.to_markdown(), json, plot)
    }
}

/// Max tip error against integration time (wall time less the output rows, which cost
/// the same for every method), log-log, one line per family.
struct WorkPrecision<'a> {
    study: &'a Study,
}

const FAMILY_COLORS: [(&str, RGBColor); 10] = [
    ("bdf", RGBColor(31, 119, 180)),
    ("esdirk34", RGBColor(255, 127, 14)),
    ("tsit45", RGBColor(44, 160, 44)),
    ("rk4", RGBColor(148, 103, 189)),
    ("rapier", RGBColor(214, 39, 40)),
    ("rapier (substeps)", RGBColor(140, 86, 75)),
    ("rigid bdf", RGBColor(23, 190, 207)),
    ("rigid esdirk34", RGBColor(188, 189, 34)),
    ("rigid tsit45", RGBColor(127, 127, 127)),
    ("rigid rk4", RGBColor(227, 119, 194)),
];

impl Figure for WorkPrecision<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 600)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let pts = &self.study.points;
        let floor = 1e-14;
        let (tmin, tmax) =
            pts.iter().fold((Real::INFINITY, 0.0 as Real), |(a, b), p| (a.min(p.integration_time), b.max(p.integration_time)));
        let (emin, emax) = pts
            .iter()
            .fold((Real::INFINITY, 0.0 as Real), |(a, b), p| (a.min(p.max_tip_error.max(floor)), b.max(p.max_tip_error.max(floor))));
        let mut chart = ChartBuilder::on(root)
            .caption(format!("Work-precision, stage {} ({} s simulated)", self.study.stage, self.study.duration), ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d((tmin / 2.0..tmax * 2.0).log_scale(), (emin / 3.0..emax * 3.0).log_scale())
            .s()?;
        chart
            .configure_mesh()
            .x_desc("integration time (wall time less output), s")
            .y_desc("max tip error vs reference, m")
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .s()?;
        for (family, color) in FAMILY_COLORS {
            let line: Vec<(Real, Real)> =
                pts.iter().filter(|p| p.family == family).map(|p| (p.integration_time, p.max_tip_error.max(floor))).collect();
            if line.is_empty() {
                continue;
            }
            chart.draw_series(LineSeries::new(line.clone(), color.stroke_width(2))).s()?.label(family).legend(legend_line(color, 2));
            chart.draw_series(line.into_iter().map(|p| Circle::new(p, 4, color.filled()))).s()?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 12)?;
        Ok(())
    }
}

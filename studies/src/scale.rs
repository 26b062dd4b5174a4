//! Scaling with the number of links (`xcheck bench --scale`): the paper scenario with its
//! arm cut into n equal links ([`Scenario::paper_links`], `xcheck scenario --links N`: 3 m
//! and 6 kg in all, the same obstacles, path and stages) for n = 6, 12, 24, 48, 96, every
//! model on one stage; time per simulated second against n, the fitted exponent p of
//! time ∝ n^p, and each run's integration error.
//!
//! **What is timed** ([`TIMED`]): the wall-clock time ([`std::time::Instant`]) in this
//! process of one model's whole [`Simulator::run`] (building the model, integrating,
//! sampling every output row) plus writing its trajectory CSV text in memory — what
//! `xcheck simulate` does less process start-up, scenario parsing and writing the file.
//! Each (n, model) runs [`ScalePlan::repeats`] times and the least time is kept.
//!
//! **The error** of a run is its largest tip distance from a tight run (BDF at
//! [`ScalePlan::reference`]) of the same n: of the same model for the models whose method
//! takes the tolerances (the ODE models, rigid and bond graph), of the registry's reference
//! model (its first, the rigid one) for the others (Rapier), whose error is then the
//! model difference and its time discretisation together.
//!
//! **Rapier** runs only up to [`RAPIER_MAX_LINKS`] links by default: its multibody mass
//! matrix is built densely every step, O(n³), so one run at 96 links takes minutes.
//!
//! ```no_run
//! use studies::scale::{ScalePlan, run};
//! let plan = ScalePlan { links: vec![6, 12], models: vec!["rigid".into()], repeats: 1, ..ScalePlan::default() };
//! let study = run(&plan, &|_, _| {}).unwrap();
//! assert_eq!(study.points.len(), 2);
//! ```

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;

use engine::integrate::{Method, Tolerances};
use engine::simulator::Simulator;
use serde::Serialize;
use space_robot::math::Real;
use space_robot::run::NoProgress;
use space_robot::trajectory::Trajectory;
use space_robot::{Limits, Scenario, ScenarioError};

use crate::study::{first_seconds, log_log_slope, max_tip_distance};
use judge::CompareError;
use judge::{ModelSettings, Registry};

/// The link counts of the study by default.
pub const DEFAULT_LINKS: [usize; 5] = [6, 12, 24, 48, 96];
/// Rapier's largest link count by default (minutes a run at 96).
pub const RAPIER_MAX_LINKS: usize = 48;
/// The second fit takes the sizes from this many links on, where the fixed costs (model
/// set-up, output rows) no longer dominate.
pub const LARGE_FROM: usize = 24;
/// What each time is, said in the outputs.
pub const TIMED: &str = "wall-clock time in process (std::time::Instant) of one model's whole simulate call (building the model, integrating, sampling every output row) plus writing its CSV text in memory; no process start-up, scenario parsing or file writing";

/// What to measure. [`Default`] is the study of BENCHMARKS.md.
#[derive(Debug, Clone)]
pub struct ScalePlan {
    /// Link counts n, each a positive multiple of 6 within `limits.max_links`, each once;
    /// default [`DEFAULT_LINKS`] (6, 12, 24, 48, 96).
    pub links: Vec<usize>,
    /// Ids of the models timed, from `registry`, each once; default all of them.
    pub models: Vec<String>,
    /// The stage run; default `III` (every switch of the paper).
    pub stage: String,
    /// Simulated time, s: the first `duration` s of the stage, its later switches dropped;
    /// `None` (default): the scenario's whole 60 s.
    pub duration: Option<Real>,
    /// BDF tolerances of the timed ODE runs; default rtol 5e-7, atol 5e-9: at rtol 1e-6 the
    /// rigid model's tip error passes 1e-6 m from 48 links on (1.09e-6 m at 48, 1.43e-6 m at
    /// 96), at 5e-7 every model stays under it up to 96 links (largest 7.6e-7 m) at about
    /// the same cost. Rapier runs at its default step.
    pub tolerances: Tolerances,
    /// BDF tolerances of the tight runs the errors are measured against; default rtol
    /// 1e-12, atol 1e-14.
    pub reference: Tolerances,
    /// Timed runs per (n, model), 1 to 100; the least time is kept. Default 3.
    pub repeats: usize,
    /// Largest n Rapier runs at; default [`RAPIER_MAX_LINKS`] (48).
    pub rapier_max_links: usize,
    /// The budgets the n-link scenarios are validated within (`links`), and Rapier's most
    /// steps; default [`Limits::default`].
    pub limits: Limits,
    /// The models it may time; default [`Registry::builtin`].
    pub registry: Registry,
}

impl Default for ScalePlan {
    fn default() -> Self {
        Self {
            links: DEFAULT_LINKS.to_vec(),
            models: Registry::builtin().ids().iter().map(|s| s.to_string()).collect(),
            stage: "III".into(),
            duration: None,
            tolerances: Tolerances::new(5e-7, 5e-9),
            reference: Tolerances::new(1e-12, 1e-14),
            repeats: 3,
            rapier_max_links: RAPIER_MAX_LINKS,
            limits: Limits::default(),
            registry: Registry::builtin(),
        }
    }
}

/// One size's scenario and the models run on it.
struct Size {
    links: usize,
    scenario: Scenario,
    /// (model, the model its error is measured against), in plan order.
    models: Vec<(String, String)>,
    /// The models of the tight runs, in registry order.
    references: Vec<String>,
}

impl ScalePlan {
    /// The model settings of the timed runs (`tight`: of the reference runs).
    fn settings(&self, tight: bool) -> ModelSettings {
        let method = Method::Bdf(if tight { self.reference } else { self.tolerances }).within(&self.limits);
        ModelSettings { method, max_steps: Some(self.limits.max_steps), ..Default::default() }
    }

    /// The base scenario: the paper's, cut to [`ScalePlan::duration`] and to the one stage.
    pub fn base_scenario(&self) -> Result<Scenario, ScenarioError> {
        let paper = Scenario::paper();
        let st = paper.stage(&self.stage)?;
        if st.is_auto() {
            return Err(ScenarioError::invalid("--stage", &self.stage, "an automatic stage; the study needs a given schedule"));
        }
        let d = self.duration.unwrap_or(paper.duration);
        if !(d > 0.0 && d <= paper.duration) {
            return Err(ScenarioError::invalid("--duration", d, format!("must be > 0 and at most the scenario's {} s", paper.duration)));
        }
        first_seconds(&paper, &self.stage, "--duration", d, &self.limits)
    }

    /// Checks every setting and builds every size's scenario, before anything runs. Each
    /// error names the flag of `xcheck bench --scale` and the value.
    fn sizes(&self) -> Result<Vec<Size>, ScenarioError> {
        use space_robot::scenario::{ATOL_RANGE, RTOL_RANGE};
        for (key, v, (lo, hi)) in [("--rtol", self.tolerances.rtol, RTOL_RANGE), ("--atol", self.tolerances.atol, ATOL_RANGE)] {
            if !(v >= lo && v <= hi) {
                return Err(ScenarioError::invalid(key, v, format!("must lie in [{lo:e}, {hi:e}] (model.md §9)")));
            }
        }
        if !(1..=100).contains(&self.repeats) {
            return Err(ScenarioError::invalid("--repeats", self.repeats, "must lie in 1..=100 (the least time is kept)"));
        }
        if self.links.is_empty() {
            return Err(ScenarioError::invalid("--links", "", "no link count given"));
        }
        if let Some((_, n)) = self.links.iter().enumerate().find(|(i, n)| self.links[..*i].contains(n)) {
            return Err(ScenarioError::invalid("--links", n, "named twice"));
        }
        if self.models.is_empty() {
            return Err(ScenarioError::invalid("--models", "", "no model given"));
        }
        if let Some(m) = self.models.iter().enumerate().find(|(i, m)| self.models[..*i].contains(m)).map(|x| x.1) {
            return Err(ScenarioError::invalid("--models", m, "named twice"));
        }
        if let Some(m) = self.models.iter().find(|m| !self.registry.contains(m)) {
            return Err(ScenarioError::invalid("--models", m, format!("unknown model; the models are {}", self.registry.ids().join(", "))));
        }
        let cuts = self.links.iter().map(|&n| Scenario::paper_links_with(n, &self.limits)).collect::<Result<Vec<_>, _>>()?;
        let base = self.base_scenario()?;
        let (timed, tight) = (self.settings(false), self.settings(true));
        let against = |id: &str| {
            let own = |s: &ModelSettings| self.registry.build(id, s).map(|m| m.method());
            if own(&timed) != own(&tight) { id.to_string() } else { self.registry.ids()[0].to_string() }
        };
        let mut sizes = Vec::new();
        for (&n, cut) in self.links.iter().zip(&cuts) {
            let scenario = first_seconds(cut, &self.stage, "--duration", base.duration, &self.limits)?;
            let models: Vec<(String, String)> = self
                .models
                .iter()
                .filter(|m| m.as_str() != "rapier" || n <= self.rapier_max_links)
                .map(|m| (m.clone(), against(m)))
                .collect();
            let used: BTreeSet<&str> = models.iter().map(|m| m.1.as_str()).collect();
            let references = self.registry.ids().into_iter().filter(|id| used.contains(id)).map(|s| s.to_string()).collect();
            sizes.push(Size { links: n, scenario, models, references });
        }
        if sizes.iter().all(|s| s.models.is_empty()) {
            return Err(ScenarioError::invalid(
                "--rapier-max-links",
                self.rapier_max_links,
                "below every --links value: nothing is left to run",
            ));
        }
        Ok(sizes)
    }

    /// Checks the plan as [`run`] does first: every setting, every n-link scenario.
    pub fn check(&self) -> Result<(), ScenarioError> {
        self.sizes().map(|_| ())
    }

    /// How many runs [`run`] makes (tight references and timed runs): its progress's end.
    pub fn run_count(&self) -> usize {
        self.sizes().map_or(0, |v| v.iter().map(|s| s.references.len() + s.models.len() * self.repeats).sum())
    }
}

/// One timed (n, model).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Point {
    /// Links n.
    pub links: usize,
    /// The model's id.
    pub model: String,
    /// Its method, e.g. `bdf rtol=1e-6 atol=1e-8`.
    pub method: String,
    /// The least time of the repeats, s ([`TIMED`]).
    pub time: f64,
    /// `time` per simulated second, s/s.
    pub time_per_simulated_second: f64,
    /// Accepted steps.
    pub steps: u64,
    /// Right-hand-side evaluations (0 for Rapier).
    pub rhs_evals: u64,
    /// Largest tip distance from `reference`, m.
    pub error: Real,
    /// The run `error` is measured against: a model and its method, e.g. `rigid bdf
    /// rtol=1e-12 atol=1e-14`.
    pub reference: String,
}

/// The fitted exponent of one model.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Fit {
    /// The model's id.
    pub model: String,
    /// p of time ∝ n^p, least squares on the logs over every size run; `None` for fewer
    /// than two sizes.
    pub exponent: Option<Real>,
    /// The sizes of that fit.
    pub sizes: Vec<usize>,
    /// p over the sizes from [`LARGE_FROM`] (24) links on; `None` for fewer than two.
    pub exponent_large: Option<Real>,
    /// The sizes of that fit.
    pub sizes_large: Vec<usize>,
}

/// The whole study.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Study {
    /// The base scenario's name (each size is its `paper_links(n)`).
    pub scenario: String,
    /// The stage.
    pub stage: String,
    /// Simulated time, s.
    pub duration: Real,
    /// What each time is.
    pub timed: String,
    /// Timed runs per point; the least time is kept.
    pub repeats: usize,
    /// The method of the timed ODE runs.
    pub method: String,
    /// The method of the tight reference runs.
    pub reference_method: String,
    /// The link counts of the plan.
    pub links: Vec<usize>,
    /// Rapier's largest link count.
    pub rapier_max_links: usize,
    /// Every point, by n, then in plan order of the models.
    pub points: Vec<Point>,
    /// One per model, in plan order.
    pub fits: Vec<Fit>,
}

fn simulation_error(model: &str, stage: &str, n: usize) -> impl FnOnce(space_robot::run::SimulationError) -> CompareError {
    let (model, stage) = (format!("{model} ({n} links)"), stage.to_string());
    move |source| CompareError::Simulation { model, stage, source }
}

/// One run of `sim`: its output and the time of the run plus its CSV text, s.
fn timed_run(sim: &Arc<dyn Simulator>, size: &Size, stage: &str) -> Result<(space_robot::run::RunOutput, f64), CompareError> {
    let st = &size.scenario.stages[0];
    let start = Instant::now();
    let out = sim.run(&size.scenario, st, &NoProgress).map_err(simulation_error(&sim.id(), stage, size.links))?;
    let csv = out.trajectory.to_csv()?;
    let time = start.elapsed().as_secs_f64();
    std::hint::black_box(csv);
    Ok((out, time))
}

/// Runs the study; `progress(done, label)` is told the runs done and the label of the next.
pub fn run(plan: &ScalePlan, progress: &dyn Fn(usize, &str)) -> Result<Study, CompareError> {
    let sizes = plan.sizes()?;
    let (timed, tight) = (plan.settings(false), plan.settings(true));
    let model = |id: &str, s: &ModelSettings| plan.registry.build(id, s).expect("the plan's models are checked");
    let mut done = 0;
    let mut points = Vec::new();
    for size in &sizes {
        let n = size.links;
        let mut references: Vec<(&str, Trajectory, String)> = Vec::new();
        for id in &size.references {
            progress(done, &format!("n = {n}, {id} reference"));
            let (out, _) = timed_run(&model(id, &tight), size, &plan.stage)?;
            references.push((id, out.trajectory, format!("{id} {}", out.method)));
            done += 1;
        }
        for (id, against) in &size.models {
            let sim = model(id, &timed);
            let mut best: Option<(space_robot::run::RunOutput, f64)> = None;
            for k in 0..plan.repeats {
                progress(done, &format!("n = {n}, {id}, run {}/{}", k + 1, plan.repeats));
                let (out, time) = timed_run(&sim, size, &plan.stage)?;
                best = match best {
                    Some((first, t)) => Some((first, t.min(time))),
                    None => Some((out, time)),
                };
                done += 1;
            }
            let (out, time) = best.expect("at least one repeat");
            let (_, trajectory, label) = references.iter().find(|r| r.0 == against).expect("its reference was run");
            points.push(Point {
                links: n,
                model: id.clone(),
                method: out.method.clone(),
                time,
                time_per_simulated_second: time / size.scenario.duration,
                steps: out.stats.steps,
                rhs_evals: out.stats.rhs_evals,
                error: max_tip_distance(&out.trajectory, trajectory),
                reference: label.clone(),
            });
        }
    }
    progress(done, "done");
    let fits = plan.models.iter().map(|m| fit(m, &points)).collect();
    let base = plan.base_scenario()?;
    Ok(Study {
        scenario: base.name.clone(),
        stage: plan.stage.clone(),
        duration: base.duration,
        timed: TIMED.into(),
        repeats: plan.repeats,
        method: Method::Bdf(plan.tolerances).label(),
        reference_method: Method::Bdf(plan.reference).label(),
        links: plan.links.clone(),
        rapier_max_links: plan.rapier_max_links,
        points,
        fits,
    })
}

/// The exponents of `model` over its points: every size, and the sizes from [`LARGE_FROM`].
pub fn fit(model: &str, points: &[Point]) -> Fit {
    let of = |min: usize| {
        let pts: Vec<(Real, Real)> =
            points.iter().filter(|p| p.model == model && p.links >= min).map(|p| (p.links as Real, p.time_per_simulated_second)).collect();
        let sizes: Vec<usize> = points.iter().filter(|p| p.model == model && p.links >= min).map(|p| p.links).collect();
        ((sizes.len() >= 2).then(|| log_log_slope(&pts)).filter(|p| p.is_finite()), sizes)
    };
    let ((exponent, sizes), (exponent_large, sizes_large)) = (of(0), of(LARGE_FROM));
    Fit { model: model.into(), exponent, sizes, exponent_large, sizes_large }
}

/// `p` to two decimals, or a dash.
pub(crate) fn exponent_text(p: Option<Real>) -> String {
    p.map_or_else(|| "—".into(), |p| format!("{p:.2}"))
}

/// Sizes as `6, 12, 24`, or a dash.
fn sizes_text(v: &[usize]) -> String {
    if v.is_empty() { "—".into() } else { v.iter().map(usize::to_string).collect::<Vec<_>>().join(", ") }
}

impl Study {
    /// The points as CSV: every column but `time_s` and `time_per_simulated_s` is the same
    /// for the same plan.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("n,model,method,time_s,time_per_simulated_s,steps,rhs_evals,error_m,reference\n");
        for p in &self.points {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{}",
                p.links, p.model, p.method, p.time, p.time_per_simulated_second, p.steps, p.rhs_evals, p.error, p.reference
            );
        }
        s
    }

    /// The points and the exponents as markdown, ready for BENCHMARKS.md.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "Stage {} of `xcheck scenario --links N` (the paper's 3 m, 6 kg arm cut into N equal links), {} s simulated. \
             Time: {}, the {TIMED}. The ODE models at {}; Rapier at its default step. \
             Tip error: the largest tip distance from the tight run named in the last column ({}).\n\n",
            self.stage,
            self.duration,
            if self.repeats == 1 { "one run".to_string() } else { format!("the least of {} runs", self.repeats) },
            self.method,
            self.reference_method
        );
        s.push_str("| n | model | method | time (s) | per simulated s (ms) | steps | tip error (m) | against |\n");
        s.push_str("| ---: | --- | --- | ---: | ---: | ---: | ---: | --- |\n");
        for p in &self.points {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.4} | {:.3} | {} | {:.2e} | {} |",
                p.links,
                p.model,
                p.method,
                p.time,
                p.time_per_simulated_second * 1e3,
                p.steps,
                p.error,
                p.reference
            );
        }
        if self.fits.iter().any(|f| f.model == "rapier") && self.links.iter().any(|&n| n > self.rapier_max_links) {
            let _ = write!(
                s,
                "\nRapier is not run above {} links (`--rapier-max-links`): its multibody mass matrix is built densely every step, O(n³), so one run at 96 links takes minutes.\n",
                self.rapier_max_links
            );
        }
        let _ = write!(s, "\nFitted exponent p of time ∝ n^p (least squares on log-log):\n\n");
        let _ = writeln!(s, "| model | p, all sizes | over n = | p, n ≥ {LARGE_FROM} | over n = |");
        s.push_str("| --- | ---: | --- | ---: | --- |\n");
        for f in &self.fits {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} |",
                f.model,
                exponent_text(f.exponent),
                sizes_text(&f.sizes),
                exponent_text(f.exponent_large),
                sizes_text(&f.sizes_large)
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(links: usize, model: &str, t: f64) -> Point {
        Point {
            links,
            model: model.into(),
            method: "m".into(),
            time: 60.0 * t,
            time_per_simulated_second: t,
            steps: 1,
            rhs_evals: 1,
            error: 0.0,
            reference: "r".into(),
        }
    }

    #[test]
    fn an_exact_power_law_gives_its_exponent_back_over_both_ranges() {
        let pts: Vec<Point> = DEFAULT_LINKS.iter().map(|&n| point(n, "rigid", 1e-4 * (n as f64).powf(1.5))).collect();
        let f = fit("rigid", &pts);
        assert!((f.exponent.unwrap() - 1.5).abs() < 1e-12 && (f.exponent_large.unwrap() - 1.5).abs() < 1e-12, "{f:?}");
        assert_eq!((f.sizes.len(), f.sizes_large), (5, vec![24, 48, 96]));
    }

    #[test]
    fn a_model_with_one_size_has_no_exponent() {
        let pts = vec![point(6, "rapier", 1e-2), point(12, "rapier", 3e-2), point(6, "rigid", 1e-3)];
        assert_eq!(fit("rigid", &pts).exponent, None);
        assert!((fit("rapier", &pts).exponent.unwrap() - 3f64.log2()).abs() < 1e-12);
        assert_eq!(fit("rapier", &pts).exponent_large, None);
    }

    #[test]
    fn bad_plans_are_refused_naming_the_flag() {
        let refused = |p: ScalePlan, key: &str| {
            let e = p.check().expect_err(key).to_string();
            assert!(e.starts_with(key), "{key}: {e}");
        };
        refused(ScalePlan { links: vec![6, 7], ..Default::default() }, "--links = 7");
        refused(ScalePlan { links: vec![0], ..Default::default() }, "--links = 0");
        refused(ScalePlan { links: vec![192], ..Default::default() }, "--links = 192");
        refused(ScalePlan { links: vec![12, 12], ..Default::default() }, "--links = 12");
        refused(ScalePlan { links: vec![], ..Default::default() }, "--links");
        refused(ScalePlan { models: vec!["mujoco".into()], ..Default::default() }, "--models = \"mujoco\"");
        refused(ScalePlan { models: vec![], ..Default::default() }, "--models");
        refused(ScalePlan { tolerances: Tolerances::new(f64::NAN, 1e-8), ..Default::default() }, "--rtol = NaN");
        refused(ScalePlan { tolerances: Tolerances::new(1e-6, f64::INFINITY), ..Default::default() }, "--atol = inf");
        refused(ScalePlan { tolerances: Tolerances::new(1e300, 1e-8), ..Default::default() }, "--rtol = 1e300");
        refused(ScalePlan { repeats: 0, ..Default::default() }, "--repeats = 0");
        refused(ScalePlan { duration: Some(0.0), ..Default::default() }, "--duration = 0.0");
        refused(ScalePlan { stage: "IV".into(), ..Default::default() }, "--stage");
        refused(ScalePlan { models: vec!["rapier".into()], links: vec![96], ..Default::default() }, "--rapier-max-links = 48");
        assert!(ScalePlan::default().check().is_ok());
        assert_eq!(ScalePlan::default().run_count(), 5 * 2 + 5 * 2 * 3 + 4 * 3);
    }
}

//! Runs both models on a stage in parallel, compares them, audits each run, and writes the
//! outputs: `DIR/<stage>/{bondgraph,rapier}.csv`, the plots (PNG and SVG) beside them,
//! `DIR/report.json` and `DIR/report.html`.
//!
//! Writing goes through one [`OutputSet`]: every file is rendered in memory and staged as a
//! temporary file, then all are put in place; on any error before that the temporary files
//! are removed and no final name is touched.

use std::path::{Path, PathBuf};

use bondgraph_model::{BondGraphModel, Method};
use rapier_model::{RapierModel, StepSettings};
use serde::Serialize;
use space_robot::run::{Progress, RunOutput};
use space_robot::schedule::Schedule;
use space_robot::summary::RunSummary;
use space_robot::{Model, OutputSet, Scenario};

use crate::audit::{AuditReport, AuditSettings, audit_model};
use crate::criteria::{StageComparison, Tolerances, compare_trajectories};
use crate::error::CompareError;

/// Everything that can be set for a comparison; [`Default`] is BDF at its default
/// tolerances, Rapier at 1 ms, SPEC §7's tolerances and the full audit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CompareOptions {
    /// The bond graph's integrator.
    pub method: Method,
    /// Rapier's step.
    pub step: StepSettings,
    /// The criteria's tolerances.
    pub tolerances: Tolerances,
    /// The collision audit's settings.
    pub audit: AuditSettings,
}

/// Both runs of one stage, their summaries, their comparison and their audits.
#[derive(Debug, Clone)]
pub struct StageResult {
    /// The stage's name.
    pub stage: String,
    /// The stage's schedule: (switch time s, active pair).
    pub schedule: Vec<(f64, [usize; 2])>,
    /// The bond graph's run.
    pub bondgraph: RunOutput,
    /// Rapier's run.
    pub rapier: RunOutput,
    /// Summary of the bond graph's run.
    pub bondgraph_summary: RunSummary,
    /// Summary of Rapier's run.
    pub rapier_summary: RunSummary,
    /// The criteria of SPEC §7.
    pub comparison: StageComparison,
    /// Exact collision audit of the bond graph's run.
    pub bondgraph_audit: AuditReport,
    /// Exact collision audit of Rapier's run.
    pub rapier_audit: AuditReport,
}

impl StageResult {
    /// Whether the two models agree on this stage (within the judged window).
    pub fn agree(&self) -> bool {
        self.comparison.agree
    }
}

/// Runs stage `stage` of `scenario` on both models in parallel with default tolerances
/// and audit settings, compares and audits. `bg_progress` / `rp_progress` receive each
/// model's simulated time.
pub fn compare_stage(
    scenario: &Scenario,
    stage: &str,
    method: Method,
    step: StepSettings,
    bg_progress: &dyn Progress,
    rp_progress: &dyn Progress,
) -> Result<StageResult, CompareError> {
    let opts = CompareOptions { method, step, ..CompareOptions::default() };
    compare_stage_with(scenario, stage, &opts, bg_progress, rp_progress)
}

/// [`compare_stage`] with every option.
pub fn compare_stage_with(
    scenario: &Scenario,
    stage: &str,
    opts: &CompareOptions,
    bg_progress: &dyn Progress,
    rp_progress: &dyn Progress,
) -> Result<StageResult, CompareError> {
    scenario.validate()?;
    let params = scenario.stage(stage)?.clone();
    let bgm = BondGraphModel::new(scenario);
    let rpm = RapierModel::new(scenario);
    let (bg, rp) = rayon::join(
        || bondgraph_model::simulate(&bgm, &params, opts.method, bg_progress),
        || rapier_model::simulate(&rpm, &params, opts.step, rp_progress),
    );
    let sim_err = |model: &str| {
        let stage = stage.to_string();
        let model = model.to_string();
        move |source| CompareError::Simulation { model, stage, source }
    };
    let bondgraph = bg.map_err(sim_err("bond graph"))?;
    let rapier = rp.map_err(sim_err("rapier"))?;
    let model: &Model = &bgm.model;
    let names: Vec<String> = model.obstacles.iter().map(|o| o.name.clone()).collect();
    let (bga, rpa) =
        rayon::join(|| audit_model(model, &bondgraph.trajectory, &opts.audit), || audit_model(model, &rapier.trajectory, &opts.audit));
    Ok(StageResult {
        stage: stage.to_string(),
        schedule: Schedule::from_stage(&params).map(|s| s.switches).unwrap_or_default(),
        bondgraph_summary: RunSummary::of(&bondgraph.trajectory, &names),
        rapier_summary: RunSummary::of(&rapier.trajectory, &names),
        comparison: compare_trajectories(stage, &bondgraph.trajectory, &rapier.trajectory, &names, &opts.tolerances),
        bondgraph_audit: bga?,
        rapier_audit: rpa?,
        bondgraph,
        rapier,
    })
}

/// Runs several stages one after the other (`None`: every stage of the scenario).
/// `progress` receives (stage name, model name, simulated time).
pub fn compare_all(
    scenario: &Scenario,
    stages: Option<&[String]>,
    opts: &CompareOptions,
    progress: &(dyn Fn(&str, &str, f64) + Sync),
) -> Result<Vec<StageResult>, CompareError> {
    let names: Vec<String> = match stages {
        Some(s) => s.to_vec(),
        None => scenario.stages.iter().map(|s| s.name.clone()).collect(),
    };
    for n in &names {
        scenario.stage(n)?;
    }
    names
        .iter()
        .map(|name| {
            let bgp = |t: f64| progress(name, "bond graph", t);
            let rpp = |t: f64| progress(name, "rapier", t);
            compare_stage_with(scenario, name, opts, &bgp, &rpp)
        })
        .collect()
}

/// Process exit code of a comparison: 0 when every stage agrees, 1 otherwise.
pub fn exit_code(results: &[StageResult]) -> i32 {
    if !results.is_empty() && results.iter().all(StageResult::agree) { 0 } else { 1 }
}

/// The serialisable form of a run's counters.
#[derive(Debug, Clone, Serialize)]
pub struct RunInfo<'a> {
    /// The method's label.
    pub method: &'a str,
    /// Accepted steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Jacobian evaluations.
    pub jacobian_evals: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Wall-clock time, s.
    pub wall_time: f64,
    /// Summary of the run.
    pub summary: &'a RunSummary,
    /// Its collision audit.
    pub audit: &'a AuditReport,
}

impl<'a> RunInfo<'a> {
    fn of(run: &'a RunOutput, summary: &'a RunSummary, audit: &'a AuditReport) -> Self {
        let s = &run.stats;
        Self {
            method: &run.method,
            steps: s.steps,
            rhs_evals: s.rhs_evals,
            jacobian_evals: s.jacobian_evals,
            rejected_steps: s.rejected_steps,
            wall_time: s.wall_time,
            summary,
            audit,
        }
    }
}

/// One stage in `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct StageReport<'a> {
    /// The stage's name.
    pub stage: &'a str,
    /// The schedule.
    pub schedule: &'a [(f64, [usize; 2])],
    /// Whether the models agree.
    pub agree: bool,
    /// The comparison.
    pub comparison: &'a StageComparison,
    /// The bond graph's run.
    pub bondgraph: RunInfo<'a>,
    /// Rapier's run.
    pub rapier: RunInfo<'a>,
}

/// `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Report<'a> {
    /// The scenario's name.
    pub scenario: &'a str,
    /// Every stage agrees.
    pub agree: bool,
    /// Per stage.
    pub stages: Vec<StageReport<'a>>,
}

/// The JSON report of a set of results.
pub fn report<'a>(scenario: &'a Scenario, results: &'a [StageResult]) -> Report<'a> {
    Report {
        scenario: &scenario.name,
        agree: exit_code(results) == 0,
        stages: results
            .iter()
            .map(|r| StageReport {
                stage: &r.stage,
                schedule: &r.schedule,
                agree: r.agree(),
                comparison: &r.comparison,
                bondgraph: RunInfo::of(&r.bondgraph, &r.bondgraph_summary, &r.bondgraph_audit),
                rapier: RunInfo::of(&r.rapier, &r.rapier_summary, &r.rapier_audit),
            })
            .collect(),
    }
}

/// Writes every output of `results` under `dir`, all or nothing, and returns the paths
/// written.
pub fn write_outputs(dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<Vec<PathBuf>, CompareError> {
    let mut set = OutputSet::new();
    stage_outputs(&mut set, dir, scenario, results)?;
    Ok(set.commit()?)
}

/// Renders every output of `results` (in memory) and stages each in `set` under `dir`;
/// nothing is in place until the set is committed.
pub fn stage_outputs(set: &mut OutputSet, dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<(), CompareError> {
    let model = Model::new(scenario);
    let mut stage_plots = Vec::new();
    for r in results {
        let sdir = dir.join(scenario.stage(&r.stage).map_or_else(|_| "stage".into(), |s| s.folder_name()));
        set.add(&sdir.join("bondgraph.csv"), r.bondgraph.trajectory.to_csv()?.into_bytes())?;
        set.add(&sdir.join("rapier.csv"), r.rapier.trajectory.to_csv()?.into_bytes())?;
        let plots = crate::plots::stage_plots(&model, r, true)?;
        for p in &plots {
            set.add(&sdir.join(format!("{}.svg", p.name)), p.svg.clone().into_bytes())?;
            if let Some(png) = &p.png {
                set.add(&sdir.join(format!("{}.png", p.name)), png.clone())?;
            }
        }
        let anim = crate::animation::animated_svg(&model, r);
        set.add(&sdir.join("animation.svg"), anim.clone().into_bytes())?;
        stage_plots.push((plots, anim));
    }
    let json = serde_json::to_string_pretty(&report(scenario, results)).expect("the report serialises");
    set.add(&dir.join("report.json"), json.into_bytes())?;
    let html = crate::report::html(scenario, results, &stage_plots);
    set.add(&dir.join("report.html"), html.into_bytes())?;
    Ok(())
}

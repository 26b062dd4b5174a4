//! Runs both models on a stage in parallel, compares them, audits each run, and writes the
//! outputs: `DIR/<stage>/{bondgraph,rapier}.csv`, the plots (PNG and SVG) beside them,
//! `DIR/report.json` and `DIR/report.html`.
//!
//! Writing is all-or-nothing per file and nearly so per call: every file is rendered
//! first (in memory, PNGs to hidden temporary files), then all are renamed into place;
//! on any error the temporary files are removed and no final name is touched.

use std::path::{Path, PathBuf};

use bondgraph_model::{BondGraphModel, Method};
use rapier_model::{RapierModel, StepSettings};
use serde::Serialize;
use space_robot::run::{Progress, RunOutput};
use space_robot::schedule::Schedule;
use space_robot::summary::RunSummary;
use space_robot::{Model, Scenario};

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

/// A file ready to be put in place: its final path and either its contents or the
/// temporary file that already holds them.
enum Pending {
    Text(PathBuf, String),
    Temp(PathBuf, PathBuf),
}

/// Writes every output of `results` under `dir` and returns the paths written.
pub fn write_outputs(dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<Vec<PathBuf>, CompareError> {
    let model = Model::new(scenario);
    let mut pending: Vec<Pending> = Vec::new();
    let mut temps: Vec<PathBuf> = Vec::new();
    let outcome = (|| -> Result<(), CompareError> {
        let mut stage_plots = Vec::new();
        for r in results {
            let sdir = dir.join(scenario.stage(&r.stage).map_or_else(|_| "stage".into(), |s| s.folder_name()));
            std::fs::create_dir_all(&sdir).map_err(|e| CompareError::io(&sdir, e))?;
            pending.push(Pending::Text(sdir.join("bondgraph.csv"), r.bondgraph.trajectory.to_csv()?));
            pending.push(Pending::Text(sdir.join("rapier.csv"), r.rapier.trajectory.to_csv()?));
            let plots = crate::plots::stage_plots(&model, r, Some(&sdir), &mut temps)?;
            for p in &plots {
                pending.push(Pending::Text(sdir.join(format!("{}.svg", p.name)), p.svg.clone()));
                if let Some((tmp, fin)) = &p.png {
                    pending.push(Pending::Temp(fin.clone(), tmp.clone()));
                }
            }
            let anim = crate::animation::animated_svg(&model, r);
            pending.push(Pending::Text(sdir.join("animation.svg"), anim.clone()));
            stage_plots.push((plots, anim));
        }
        let json = serde_json::to_string_pretty(&report(scenario, results)).expect("the report serialises");
        pending.push(Pending::Text(dir.join("report.json"), json));
        let html = crate::report::html(scenario, results, &stage_plots);
        pending.push(Pending::Text(dir.join("report.html"), html));
        // Text files to temporaries.
        for p in &mut pending {
            if let Pending::Text(fin, text) = p {
                let tmp = temp_name(fin);
                std::fs::write(&tmp, text.as_bytes()).map_err(|e| CompareError::io(&tmp, e))?;
                temps.push(tmp.clone());
                *p = Pending::Temp(fin.clone(), tmp);
            }
        }
        Ok(())
    })();
    if let Err(e) = outcome {
        for t in &temps {
            let _ = std::fs::remove_file(t);
        }
        return Err(e);
    }
    let mut written = Vec::new();
    for p in pending {
        if let Pending::Temp(fin, tmp) = p {
            std::fs::rename(&tmp, &fin).map_err(|e| CompareError::io(&fin, e))?;
            written.push(fin);
        }
    }
    Ok(written)
}

/// A hidden temporary name beside `path` keeping its extension (the PNG encoder needs it).
pub(crate) fn temp_name(path: &Path) -> PathBuf {
    let name = path.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".partial-{}-{name}", std::process::id()))
}

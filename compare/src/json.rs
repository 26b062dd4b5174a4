//! `report.json`: the serialisable view of a comparison.

use serde::Serialize;
use space_robot::Scenario;
use space_robot::simulator::AgreementTolerances;
use space_robot::summary::RunSummary;

use crate::audit::AuditReport;
use crate::criteria::{Criterion, StageComparison};
use crate::result::{ModelRun, StageResult, exit_code};

/// One model's run in `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunInfo<'a> {
    /// The model's id.
    pub model: &'a str,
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
    /// Its agreement and conservation tolerances.
    pub tolerances: &'a AgreementTolerances,
    /// Its momentum criteria.
    pub conservation: &'a [Criterion],
    /// Summary of the run.
    pub summary: &'a RunSummary,
    /// Its collision audit.
    pub audit: &'a AuditReport,
}

impl<'a> RunInfo<'a> {
    fn of(r: &'a ModelRun) -> Self {
        let s = &r.output.stats;
        Self {
            model: &r.id,
            method: &r.method,
            steps: s.steps,
            rhs_evals: s.rhs_evals,
            jacobian_evals: s.jacobian_evals,
            rejected_steps: s.rejected_steps,
            wall_time: s.wall_time,
            tolerances: &r.tolerances,
            conservation: &r.conservation,
            summary: &r.summary,
            audit: &r.audit,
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
    /// Whether every pair agrees and every model conserves momentum.
    pub agree: bool,
    /// The reference model's id.
    pub reference: &'a str,
    /// Every model's run, the reference first.
    pub runs: Vec<RunInfo<'a>>,
    /// Every pair's comparison.
    pub pairs: &'a [StageComparison],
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
                reference: &r.reference().id,
                runs: r.runs.iter().map(RunInfo::of).collect(),
                pairs: &r.pairs,
            })
            .collect(),
    }
}

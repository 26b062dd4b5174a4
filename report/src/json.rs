//! The JSON documents xcheck writes, each with its [`Provenance`] first: the generic
//! envelope [`Document`] (the audit, the plans, and the studies' and campaign's documents in
//! their crates), `report.json` ([`Report`]) and a run's summary ([`SimulateDocument`]);
//! [`schemas`] gives the JSON Schema of each of this crate's documents.

use engine::planner::Plan;
use engine::simulator::AgreementTolerances;
use schemars::JsonSchema;
use serde::Serialize;
use space_robot::Scenario;
use space_robot::provenance::Provenance;
use space_robot::run::{RunOutput, RunStats};
use space_robot::summary::RunSummary;

use judge::audit::AuditReport;
use judge::{Criterion, StageComparison};
use judge::{ModelRun, StageResult, exit_code};

/// One model's run in `report.json`.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct StageReport<'a> {
    /// The stage's name.
    pub stage: &'a str,
    /// The schedule.
    pub schedule: &'a [(f64, [usize; 2])],
    /// Whether every pair agrees and every model conserves momentum.
    pub agree: bool,
    /// Whether every model's run is certified clear by the exact audit.
    pub certified_clear: bool,
    /// The reference model's id.
    pub reference: &'a str,
    /// Every model's run, the reference first.
    pub runs: Vec<RunInfo<'a>>,
    /// Every pair's comparison.
    pub pairs: &'a [StageComparison],
}

/// `report.json`.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Report<'a> {
    /// Where it came from.
    pub provenance: &'a Provenance,
    /// The scenario's name.
    pub scenario: &'a str,
    /// Every stage agrees: every pair within its criteria, every model conserving momentum.
    pub agree: bool,
    /// Every model's run of every stage is certified clear by the exact audit (no contact,
    /// nothing unresolved).
    pub certified_clear: bool,
    /// Some model's run of some stage has a contact (obstacle or self).
    pub contact: bool,
    /// The command's exit code for these results: 0 only when `agree` and `certified_clear`.
    pub exit_code: i32,
    /// Per stage.
    pub stages: Vec<StageReport<'a>>,
}

/// The JSON report of a set of results.
pub fn report<'a>(scenario: &'a Scenario, results: &'a [StageResult], provenance: &'a Provenance) -> Report<'a> {
    Report {
        provenance,
        scenario: &scenario.name,
        agree: !results.is_empty() && results.iter().all(StageResult::agree),
        certified_clear: results.iter().all(StageResult::certified_clear),
        contact: results.iter().any(|r| r.runs.iter().any(|m| m.audit.any_contact)),
        exit_code: exit_code(results),
        stages: results
            .iter()
            .map(|r| StageReport {
                stage: &r.stage,
                schedule: &r.schedule,
                agree: r.agree(),
                certified_clear: r.certified_clear(),
                reference: &r.reference().id,
                runs: r.runs.iter().map(RunInfo::of).collect(),
                pairs: &r.pairs,
            })
            .collect(),
    }
}

/// A JSON document: where it came from, then its body's fields (flattened), so that
/// every document xcheck writes has the same envelope.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[schemars(rename = "{B}Document")]
pub struct Document<'a, B> {
    /// Where it came from.
    pub provenance: &'a Provenance,
    /// The document's own fields.
    #[serde(flatten)]
    pub body: B,
}

impl<'a, B: Serialize> Document<'a, B> {
    /// `body` with its provenance.
    pub fn new(provenance: &'a Provenance, body: B) -> Self {
        Self { provenance, body }
    }

    /// Pretty JSON, ending in a newline.
    pub fn to_json(&self) -> String {
        to_json(self)
    }
}

/// The JSON Schema of `Document<B>`, by file stem.
pub fn schema_of<B: JsonSchema>(stem: &'static str) -> (&'static str, schemars::Schema) {
    (stem, schemars::schema_for!(Document<'static, B>))
}

/// `xcheck audit --json`: the audit's fields.
pub type AuditDocument<'a> = Document<'a, &'a AuditReport>;

/// `xcheck plan --json` and `plans.json`: one plan per automatic stage, in scenario order.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Plans<'a> {
    /// One per automatic stage, in scenario order.
    pub plans: &'a [Plan],
}

/// `xcheck simulate --json`: one run's summary.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SimulateDocument<'a> {
    /// Where it came from.
    pub provenance: &'a Provenance,
    /// The model run, e.g. `rigid`.
    pub model: &'a str,
    /// The stage.
    pub stage: &'a str,
    /// The method's label.
    pub method: &'a str,
    /// Work counters.
    pub stats: &'a RunStats,
    /// Tracking, momentum and collision intervals.
    pub summary: &'a RunSummary,
}

impl<'a> SimulateDocument<'a> {
    /// The document of `run` of `stage` by `model`.
    pub fn of(provenance: &'a Provenance, model: &'a str, stage: &'a str, run: &'a RunOutput, summary: &'a RunSummary) -> Self {
        Self { provenance, model, stage, method: &run.method, stats: &run.stats, summary }
    }
}

/// Pretty JSON of any document, ending in a newline.
pub fn to_json<T: Serialize>(doc: &T) -> String {
    let mut s = serde_json::to_string_pretty(doc).expect("an xcheck document serialises");
    s.push('\n');
    s
}

/// The JSON Schema of each document this crate writes, by file stem: `report`, `audit`,
/// `plans`, `simulate` (the studies and the campaign list theirs).
///
/// ```
/// let names: Vec<&str> = report::json::schemas().iter().map(|(n, _)| *n).collect();
/// assert!(names.contains(&"report") && names.contains(&"audit"));
/// ```
pub fn schemas() -> Vec<(&'static str, schemars::Schema)> {
    vec![
        ("report", schemars::schema_for!(Report<'static>)),
        schema_of::<&'static AuditReport>("audit"),
        schema_of::<Plans<'static>>("plans"),
        ("simulate", schemars::schema_for!(SimulateDocument<'static>)),
    ]
}

/// Schemas as pretty JSON text, by file name (`report.schema.json`, …).
pub fn schema_files(schemas: Vec<(&'static str, schemars::Schema)>) -> Vec<(String, String)> {
    schemas.into_iter().map(|(name, schema)| (format!("{name}.schema.json"), to_json(&schema))).collect()
}

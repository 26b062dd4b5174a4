//! What a comparison produces: each model's run with its summary, audit and conservation
//! criteria, and the comparison of every pair of models.

use engine::simulator::AgreementTolerances;
use space_robot::run::RunOutput;
use space_robot::summary::RunSummary;

use crate::audit::AuditReport;
use crate::criteria::{Criterion, StageComparison};

/// One model's run of one stage.
#[derive(Debug, Clone)]
pub struct ModelRun {
    /// The model's identity, e.g. `rigid`.
    pub id: String,
    /// Its method and settings.
    pub method: String,
    /// The run.
    pub output: RunOutput,
    /// Its summary.
    pub summary: RunSummary,
    /// Its exact collision audit.
    pub audit: AuditReport,
    /// Its expected agreement and conservation.
    pub tolerances: AgreementTolerances,
    /// Its momentum criteria.
    pub conservation: Vec<Criterion>,
}

impl ModelRun {
    /// Whether its momentum criteria hold (those it could be judged on).
    pub fn conserves(&self) -> bool {
        self.conservation.iter().all(|c| c.pass || c.not_judged)
    }
}

/// Every model's run of one stage and every pair's comparison.
#[derive(Debug, Clone)]
pub struct StageResult {
    /// The stage's name.
    pub stage: String,
    /// The stage's schedule: (switch time s, active pair).
    pub schedule: Vec<(f64, [usize; 2])>,
    /// The runs, the reference first.
    pub runs: Vec<ModelRun>,
    /// Every pair of runs, those with the reference first.
    pub pairs: Vec<StageComparison>,
}

impl StageResult {
    /// Whether every pair agrees and every model conserves momentum.
    pub fn agree(&self) -> bool {
        !self.pairs.is_empty() && self.pairs.iter().all(|p| p.agree) && self.runs.iter().all(ModelRun::conserves)
    }

    /// Whether every model's run is certified clear by the exact audit.
    pub fn certified_clear(&self) -> bool {
        self.runs.iter().all(|m| m.audit.certified_clear)
    }

    /// What the exact audit says of the stage, for a verdict line: empty when every run is
    /// certified clear, else `; CONTACT (rigid, rapier)` or `; NOT CERTIFIED clear (…)`.
    pub fn audit_note(&self) -> String {
        let with = |f: fn(&ModelRun) -> bool| self.runs.iter().filter(|m| f(m)).map(|m| m.id.as_str()).collect::<Vec<_>>().join(", ");
        let contact = with(|m| m.audit.any_contact);
        let uncertified = with(|m| !m.audit.any_contact && !m.audit.certified_clear);
        let mut s = String::new();
        if !contact.is_empty() {
            s += &format!("; CONTACT in the exact audit ({contact})");
        }
        if !uncertified.is_empty() {
            s += &format!("; NOT CERTIFIED clear by the exact audit ({uncertified}: unresolved spans)");
        }
        s
    }

    /// The reference model's run.
    pub fn reference(&self) -> &ModelRun {
        &self.runs[0]
    }

    /// The run of model `id`.
    pub fn run(&self, id: &str) -> Option<&ModelRun> {
        self.runs.iter().find(|r| r.id == id)
    }

    /// The comparisons against the reference.
    pub fn against_reference(&self) -> impl Iterator<Item = &StageComparison> {
        let reference = self.reference().id.clone();
        self.pairs.iter().filter(move |p| p.models[0] == reference)
    }

    /// Names of every failing criterion, prefixed by its pair or model.
    pub fn failing(&self) -> Vec<String> {
        let pairs = self.pairs.iter().flat_map(|p| p.failing().into_iter().map(move |c| format!("{}: {c}", p.label())));
        let runs = self.runs.iter().flat_map(|r| r.conservation.iter().filter(|c| !c.pass && !c.not_judged).map(|c| c.name.clone()));
        pairs.chain(runs).collect()
    }
}

/// Process exit code of a comparison (model.md, exit codes): 0 when every stage agrees and
/// every model's run is certified clear by the exact audit, 1 for either negative finding
/// (a disagreement, a contact, or a span the audit could not certify).
pub fn exit_code(results: &[StageResult]) -> i32 {
    let clear = results.iter().all(StageResult::certified_clear);
    if !results.is_empty() && results.iter().all(StageResult::agree) && clear { 0 } else { 1 }
}

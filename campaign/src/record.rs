//! What one case leaves behind: `DIR/cases/<id>.json`, one [`StageRecord`] per stage. The
//! summary is rebuilt from these records in case order, so how the cases were run (threads,
//! shards, resumes) cannot change it.

use serde::{Deserialize, Serialize};
use space_robot::provenance::Provenance;

/// A case's record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CaseRecord {
    /// The run that wrote it: the build, the sweep's base scenario (the case is it with
    /// `values` set), the command line, the time.
    pub provenance: Provenance,
    /// Position in the sweep, from 0.
    pub index: usize,
    /// The case id (the record's file name).
    pub id: String,
    /// The varied values, in the sweep file's order.
    pub values: Vec<VariedValue>,
    /// One record per stage, in the sweep's stage order.
    pub stages: Vec<StageRecord>,
}

/// One varied key's value in a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct VariedValue {
    /// The dotted key.
    pub key: String,
    /// Its value as text (numbers in shortest round-trip form).
    pub value: String,
    /// Its value as a number, when it is one.
    pub number: Option<f64>,
}

/// How a case's stage ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Every model ran; judged and audited.
    Ok,
    /// The case's scenario or settings are invalid (the message names key and value).
    Invalid,
    /// The automatic stage has no clear plan.
    Unplanned,
    /// A model's run failed (diverged, a step budget, a bad setting).
    Failed,
}

impl Status {
    /// The status as written in the summary.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Invalid => "invalid",
            Status::Unplanned => "unplanned",
            Status::Failed => "failed",
        }
    }
}

/// One stage of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct StageRecord {
    /// The stage's name.
    pub stage: String,
    /// How it ended.
    pub status: Status,
    /// Why it did not run, empty when it did.
    pub message: String,
    /// Every pair agrees and every model conserves momentum (None: not run).
    pub agree: Option<bool>,
    /// Any model's exact audit found a contact, obstacle or self (None: not run).
    pub contact: Option<bool>,
    /// For a `schedule = "auto"` stage, whether the planner found a clear plan.
    pub planned: Option<bool>,
    /// The schedule run, `t:a-b` entries joined by spaces.
    pub schedule: String,
    /// Every criterion's verdict, pairs first, then each model's conservation.
    pub criteria: Vec<Verdict>,
    /// Per model, the reference first.
    pub models: Vec<ModelRecord>,
    /// Per pair of models.
    pub pairs: Vec<PairRecord>,
}

/// One criterion's verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Verdict {
    /// `a vs b` for a pair's criterion, the model's id for its conservation.
    pub of: String,
    /// The criterion's name.
    pub name: String,
    /// Whether it holds.
    pub pass: bool,
    /// Its measured value, when measurable.
    pub value: Option<f64>,
}

/// One model's numbers in one stage of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ModelRecord {
    /// The model's id.
    pub id: String,
    /// The exact audit found a contact (obstacle or self).
    pub contact: bool,
    /// Least exact clearance per obstacle (name, m), in scenario order.
    pub least_clearance: Vec<(String, Option<f64>)>,
    /// Least pseudo-distance of the joints and the tip per obstacle (name, m²): the
    /// paper's barrier; below 0 it reports a collision.
    #[serde(default)]
    pub least_pseudo_distance: Vec<(String, Option<f64>)>,
    /// Largest tip tracking error, m.
    pub tracking_max: Option<f64>,
    /// Largest |linear momentum| over the run, kg m/s (it starts at 0).
    pub linear_momentum_drift: Option<f64>,
    /// Largest |angular momentum| over the run, kg m²/s.
    pub angular_momentum_drift: Option<f64>,
    /// Wall time of the run, s (not in the summary: it differs from run to run); of a
    /// reused run, the time this case spent waiting for it and restating its rows.
    pub wall_time: f64,
    /// The id of the case whose run of this model this case reused (a campaign shares runs
    /// between cases whose model inputs are equal); absent for the case's own run. Not in
    /// the summary: which case runs first differs from run to run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run_of: Option<String>,
}

/// One pair's numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PairRecord {
    /// `a vs b`.
    pub of: String,
    /// Every criterion of the pair holds.
    pub agree: bool,
    /// Largest tip distance between the two over the whole run, m.
    pub max_tip_difference: Option<f64>,
    /// First time the tips part by more than the tip tolerance, s.
    pub parted_at: Option<f64>,
}

/// `Some(x)` for a finite `x`: JSON has no NaN or infinity, and the summary writes none.
pub fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// An error message on one line: its lines joined by "; " (a summary row is one line).
fn one_line(message: &str) -> String {
    message.lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join("; ")
}

impl StageRecord {
    /// A stage that did not run. A message that advises raising a `--limit` says how to run
    /// the case again once raised.
    pub fn not_run(stage: &str, status: Status, message: String) -> Self {
        let mut message = one_line(&message);
        if matches!(status, Status::Invalid | Status::Failed) && message.contains("--limit") {
            message.push_str("; then run the sweep again with --retry-failed");
        }
        Self {
            stage: stage.into(),
            status,
            message,
            agree: None,
            contact: None,
            planned: None,
            schedule: String::new(),
            criteria: Vec::new(),
            models: Vec::new(),
            pairs: Vec::new(),
        }
    }

    /// Whether this stage is a negative finding: not run, no plan, disagreement or contact.
    pub fn negative(&self) -> bool {
        self.status != Status::Ok || self.agree != Some(true) || self.contact != Some(false)
    }

    /// Whether `--retry-failed` runs it again: its scenario was invalid (e.g. over a
    /// `--limit`) or a run failed. No plan is a finding, not retried.
    pub fn retryable(&self) -> bool {
        matches!(self.status, Status::Invalid | Status::Failed)
    }
}

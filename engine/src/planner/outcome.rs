//! What the planner returns: candidates, decisions, the plan, and why none was found.

use serde::Serialize;

use crate::math::Real;
use crate::scenario::{StageParams, StageSchedule, SwitchParams};

/// A pair judged over the look-ahead horizon.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Candidate {
    /// The pair (a < b).
    pub pair: [usize; 2],
    /// Least exact clearance over every body and obstacle over the horizon, m.
    pub least_clearance: Real,
    /// Index of the obstacle of that least clearance.
    pub obstacle: usize,
    /// Largest tracking error over the horizon, m.
    pub max_tracking_error: Real,
    /// |det J_ab| at the start, m².
    pub manipulability: Real,
    /// Clear (> 0) and tracking within the strategy's limit.
    pub admissible: bool,
}

/// One reconfiguration the planner made.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Decision {
    /// s.
    pub t: Real,
    /// Why the current pair was reconsidered.
    pub reason: String,
    /// The pair before.
    pub from: [usize; 2],
    /// The pair chosen.
    pub to: [usize; 2],
    /// Every candidate, best first.
    pub candidates: Vec<Candidate>,
}

/// Which planner produced a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum FoundBy {
    /// The greedy look-ahead alone.
    Greedy,
    /// The bounded search, after the greedy look-ahead found no admissible pair.
    Search,
    /// Neither: the least-bad schedule (see [`PlanError::NoAdmissiblePair`]).
    LeastBad,
}

/// A planned schedule and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Plan {
    /// The stage's name.
    pub stage: String,
    /// The schedule, as a scenario file would give it.
    pub schedule: Vec<(Real, [usize; 2])>,
    /// The switches and their reasons.
    pub decisions: Vec<Decision>,
    /// Look-aheads run (a kept pair's look-ahead slid by one check interval counts as one).
    pub simulations: usize,
    /// Wall time of the planning, s.
    pub wall_time: f64,
    /// Which planner produced it.
    pub found_by: FoundBy,
    /// Where the schedule, run over the whole stage, touches an obstacle or itself: empty
    /// for a certified plan; the contacts of a least-bad or uncertified one.
    pub contacts: Vec<PlanContact>,
}

impl Plan {
    /// The planned stage as ordinary scenario data.
    pub fn stage(&self) -> StageParams {
        StageParams {
            name: self.stage.clone(),
            schedule: StageSchedule::Given(self.schedule.iter().map(|&(time, active)| SwitchParams { time, active }).collect()),
        }
    }

    /// The schedule as a line to paste into a scenario file.
    pub fn toml_line(&self) -> String {
        let entries: Vec<String> =
            self.schedule.iter().map(|(t, p)| format!("{{ time = {t:?}, active = [{}, {}] }}", p[0], p[1])).collect();
        format!("schedule = [{}]", entries.join(", "))
    }
}

/// A contact of a least-bad schedule, found by running it over the whole stage.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PlanContact {
    /// The obstacle's name.
    pub obstacle: String,
    /// Start of the interval of negative exact clearance, s.
    pub start: Real,
    /// Its end, s.
    pub end: Real,
    /// Least clearance inside, m.
    pub least_clearance: Real,
}

/// Why planning stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Neither the greedy look-ahead nor the search found a clear, tracking schedule.
    #[error(
        "at t = {t:.2} s no pair keeps the arm clear and tracking: best is {best_pair:?} with least clearance {best_clearance:.4} m to obstacle '{obstacle}' and tracking error {best_tracking:.2e} m; the search found nothing better within its budget; the least-bad schedule {}{}",
        least_bad.toml_line(),
        describe(&least_bad.contacts)
    )]
    NoAdmissiblePair {
        /// The greedy look-ahead's first failure, s.
        t: Real,
        /// The obstacle nearest under the best candidate.
        obstacle: String,
        /// The best candidate.
        best_pair: [usize; 2],
        /// Its least clearance, m.
        best_clearance: Real,
        /// Its largest tracking error, m.
        best_tracking: Real,
        /// The schedule that got farthest before failing, completed by taking the best pair
        /// at every check (`found_by` = least-bad), with its contacts over the whole stage.
        least_bad: Box<Plan>,
    },
    /// The plan passed the planner's checks at the samples, but the exact audit of its run
    /// over the whole stage finds contact, or cannot certify every sample interval.
    #[error("the plan `{}` passes the planner's checks at the samples, but the exact audit between samples{}", plan.toml_line(), audit_finding(plan, unresolved))]
    NotCertified {
        /// The plan, with the audit's contacts.
        plan: Box<Plan>,
        /// Where the audit could not decide (start, end), s.
        unresolved: Vec<(Real, Real)>,
    },
    /// A look-ahead simulation failed.
    #[error("look-ahead simulation: {0}")]
    Simulation(#[from] crate::run::SimulationError),
}

fn audit_finding(plan: &Plan, unresolved: &[(Real, Real)]) -> String {
    let mut s = if plan.contacts.is_empty() { String::new() } else { describe(&plan.contacts) };
    if let Some((a, b)) = unresolved.first() {
        let and = if s.is_empty() { "" } else { ";" };
        s += &format!("{and} cannot certify {} span(s), the first {a:.4}–{b:.4} s", unresolved.len());
    }
    s
}

impl PlanError {
    /// The schedule that stands in for a plan when there is no clear one: the least-bad
    /// schedule, or the uncertified plan, with its contacts.
    pub fn fallback(&self) -> Option<&Plan> {
        match self {
            PlanError::NoAdmissiblePair { least_bad, .. } => Some(least_bad),
            PlanError::NotCertified { plan, .. } => Some(plan),
            PlanError::Simulation(_) => None,
        }
    }
}

fn describe(contacts: &[PlanContact]) -> String {
    if contacts.is_empty() {
        return " loses tracking but stays clear".into();
    }
    let list: Vec<String> = contacts
        .iter()
        .map(|c| format!("{:.2}–{:.2} s with '{}' (least clearance {:.4} m)", c.start, c.end, c.obstacle, c.least_clearance))
        .collect();
    format!(" has contact {}", list.join(", "))
}

//! Running one case: its scenario built and validated, every automatic stage planned, every
//! stage compared, judged and audited through [`judge::compare_stage`] (no plots). Whatever goes
//! wrong is the case's row, never the campaign's end.

use std::sync::Arc;

use engine::integrate::{Method, Tolerances as OdeTolerances};
use engine::simulator::Simulator;
use space_robot::error::chain;
use space_robot::{Limits, Scenario};

use crate::cases::{Case, as_number, format_value};
use crate::file::ModelKnobs;
use crate::record::{CaseRecord, ModelRecord, PairRecord, StageRecord, Status, VariedValue, Verdict, finite};
use crate::resolve::Sweep;
use crate::share::{CaseRuns, RunCache};
use judge::StageResult;
use judge::{CompareOptions, compare_stage_with};
use judge::{ModelSettings, Registry};

/// The models of a case, the reference first, with its settings; Rapier's fixed steps
/// within `limits`.
pub fn case_models(registry: &Registry, names: &[String], knobs: &ModelKnobs, limits: &Limits) -> Vec<Arc<dyn Simulator>> {
    let defaults = OdeTolerances::default();
    let tol = OdeTolerances::new(knobs.ode.rtol.unwrap_or(defaults.rtol), knobs.ode.atol.unwrap_or(defaults.atol)).within(limits);
    let settings = ModelSettings {
        method: Method::Bdf(tol),
        step: knobs.rapier.dt,
        substeps: knobs.rapier.substeps,
        max_steps: Some(limits.max_steps),
    };
    names.iter().filter_map(|n| registry.build(n, &settings)).collect()
}

/// Plans stage `name` of `s` if it is automatic, with the registry's planner (the
/// default planner's, as `xcheck compare` does): `Ok(None)` for a given schedule,
/// `Err((status, message))` when there is no plan.
pub fn plan_stage(s: &Scenario, name: &str, registry: &Registry, limits: &Limits) -> Result<Option<Scenario>, (Status, String)> {
    let st = s.stage(name).map_err(|e| (Status::Invalid, e.to_string()))?;
    let Some(strategy) = st.strategy() else { return Ok(None) };
    let planner = registry.planner(None, s, limits).map_err(|e| (Status::Invalid, format!("stage {name} is automatic: {e}")))?;
    let audit = judge::audit::AuditSettings::within(limits);
    match judge::plan::plan_certified(&*planner, name, strategy, &audit, &space_robot::run::NoProgress) {
        Ok(p) => Ok(Some(judge::plan::splice(s, &p))),
        Err(e @ engine::planner::PlanError::Simulation(_)) => Err((Status::Failed, format!("planning: {}", chain(&e)))),
        Err(e) => Err((Status::Unplanned, format!("no clear plan: {}", chain(&e)))),
    }
}

/// Runs every stage of `case`, every model's run its own.
pub fn run_case(sweep: &Sweep, case: &Case) -> CaseRecord {
    run_case_with(sweep, case, None)
}

/// Runs every stage of `case`, taking the runs it shares with other cases from `cache`
/// (see [`RunCache`]); the record is the same as [`run_case`]'s but for its wall times
/// and the runs it names as reused.
pub fn run_case_with(sweep: &Sweep, case: &Case, cache: Option<&RunCache>) -> CaseRecord {
    let values = case
        .values
        .iter()
        .map(|(key, v)| VariedValue { key: key.clone(), value: format_value(v), number: as_number(v).and_then(finite) })
        .collect();
    let stages = match sweep.scenario_of(case) {
        Err(message) => sweep.stages.iter().map(|st| StageRecord::not_run(st, Status::Invalid, message.clone())).collect(),
        Ok((scenario, knobs)) => {
            let opts = CompareOptions {
                models: case_models(&sweep.registry, &sweep.models, &knobs, &sweep.limits),
                tolerances: sweep.file.tolerances.tolerances(),
                limits: sweep.limits,
                ..Default::default()
            };
            let runs = CaseRuns::of_case(cache, sweep, case, &knobs);
            sweep.stages.iter().map(|st| run_stage(&scenario, st, &opts, &sweep.registry, &runs)).collect()
        }
    };
    CaseRecord { provenance: sweep.provenance(), index: case.index, id: case.id.clone(), values, stages }
}

fn run_stage(scenario: &Scenario, stage: &str, opts: &CompareOptions, registry: &Registry, runs: &CaseRuns) -> StageRecord {
    let planned = match plan_stage(scenario, stage, registry, &opts.limits) {
        Err((status, message)) => {
            let mut r = StageRecord::not_run(stage, status, message);
            r.planned = Some(false).filter(|_| status == Status::Unplanned);
            return r;
        }
        Ok(p) => p,
    };
    let auto = planned.is_some();
    let s = planned.as_ref().unwrap_or(scenario);
    match compare_stage_with(s, stage, opts, runs, &|_, _| {}) {
        Err(e) => {
            let status = match &e {
                judge::CompareError::Scenario(_) => Status::Invalid,
                _ => Status::Failed,
            };
            let mut r = StageRecord::not_run(stage, status, chain(&e));
            r.planned = auto.then_some(true);
            r
        }
        Ok(result) => {
            let mut r = stage_record(&result);
            r.planned = auto.then_some(true);
            for m in &mut r.models {
                m.run_of = runs.reused_from(stage, &m.id);
            }
            r
        }
    }
}

/// The record of a stage that ran.
pub fn stage_record(r: &StageResult) -> StageRecord {
    let mut criteria = Vec::new();
    for p in &r.pairs {
        criteria.extend(p.criteria.iter().map(|c| Verdict {
            of: p.label(),
            name: c.name.clone(),
            pass: c.pass,
            value: c.value.and_then(finite),
        }));
    }
    for m in &r.runs {
        criteria.extend(m.conservation.iter().map(|c| Verdict {
            of: m.id.clone(),
            name: c.name.clone(),
            pass: c.pass,
            value: c.value.and_then(finite),
        }));
    }
    let models = r
        .runs
        .iter()
        .map(|m| ModelRecord {
            id: m.id.clone(),
            contact: m.audit.any_contact,
            least_clearance: m.summary.obstacles.iter().map(|o| (o.name.clone(), finite(o.min_clearance))).collect(),
            least_pseudo_distance: m.summary.obstacles.iter().map(|o| (o.name.clone(), finite(o.min_pseudo))).collect(),
            tracking_max: finite(m.summary.tracking_max),
            linear_momentum_drift: m.summary.max_linear_momentum.and_then(finite),
            angular_momentum_drift: m.summary.max_angular_momentum.and_then(finite),
            wall_time: m.output.stats.wall_time,
            run_of: None,
        })
        .collect();
    let pairs = r
        .pairs
        .iter()
        .map(|p| PairRecord {
            of: p.label(),
            agree: p.agree,
            max_tip_difference: finite(p.max_tip_difference_full_run),
            parted_at: p.parted_at,
        })
        .collect();
    let schedule = r.schedule.iter().map(|(t, [a, b])| format!("{t}:{a}-{b}")).collect::<Vec<_>>().join(" ");
    StageRecord {
        stage: r.stage.clone(),
        status: Status::Ok,
        message: String::new(),
        agree: Some(r.agree()),
        contact: Some(r.runs.iter().any(|m| m.audit.any_contact)),
        planned: None,
        schedule,
        criteria,
        models,
        pairs,
    }
}

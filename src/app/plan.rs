//! Planning: every automatic stage of a scenario (or of the stages named) planned by the
//! registry's planner, each plan clear only when the exact audit certifies its run
//! ([`judge::plan`]); and the planning step of a run, which splices the plans in.

use engine::planner::Plan;
use space_robot::Scenario;

use super::env::Env;
use super::error::{AppError, PlanFailure};

/// What to plan.
#[derive(Debug, Clone, Copy)]
pub struct PlanRequest<'a> {
    /// The scenario, validated.
    pub scenario: &'a Scenario,
    /// The stages whose automatic ones are planned; `None`: every stage.
    pub stages: Option<&'a [String]>,
    /// The planner's model; `None`: the registry's first that can plan (the rigid reference).
    pub planner: Option<&'a str>,
}

/// The plans made: a stage without a clear schedule gives its least-bad one (with its
/// contacts); the first such stage, or the first whose planning failed, is the failure.
#[derive(Debug)]
pub struct PlanOutcome {
    /// The plans, in stage order.
    pub plans: Vec<Plan>,
    /// The first stage without a clear plan.
    pub failure: Option<PlanFailure>,
}

/// Plans the automatic stages of the request, telling the observer each plan as it is made.
pub fn plan(env: &Env, req: &PlanRequest) -> Result<PlanOutcome, AppError> {
    let s = req.scenario;
    let asked = |name: &str| req.stages.is_none_or(|names| names.iter().any(|n| n == name));
    if !s.stages.iter().any(|st| st.is_auto() && asked(&st.name)) {
        return Ok(PlanOutcome { plans: Vec::new(), failure: None });
    }
    let planner = env
        .registry
        .planner(req.planner, s, &env.limits)
        .map_err(|reason| AppError::About { key: env.names.planner_model.into(), reason })?;
    env.observer.planning_started(s.duration);
    let progress = |stage: &str, t: f64| env.observer.planning(stage, t);
    let outcomes = match req.stages {
        None => judge::plan::plan_each(s, None, &*planner, &env.limits, &progress),
        Some(names) => names.iter().flat_map(|n| judge::plan::plan_each(s, Some(n), &*planner, &env.limits, &progress)).collect(),
    };
    env.observer.planning_finished();
    let (mut plans, mut failure) = (Vec::new(), None);
    for (stage, outcome) in outcomes {
        let (plan, clear) = match outcome {
            Ok(p) => (p, true),
            Err(error) => {
                let least_bad = error.fallback().cloned();
                failure.get_or_insert(PlanFailure { stage, least_bad: least_bad.is_some(), error });
                match least_bad {
                    Some(p) => (p, false),
                    None => continue,
                }
            }
        };
        env.observer.planned(&plan, clear);
        plans.push(plan);
    }
    Ok(PlanOutcome { plans, failure })
}

/// The planning step of a run: the scenario with the automatic stages among `stages` (all
/// when `None`) planned and spliced in, and their plans; a stage without a clear plan stops
/// the run ([`AppError::Plan`]).
pub fn plan_for_run(env: &Env, s: &Scenario, stages: Option<&[String]>) -> Result<(Scenario, Vec<Plan>), AppError> {
    let outcome = plan(env, &PlanRequest { scenario: s, stages, planner: None })?;
    match outcome.failure {
        Some(f) => Err(f.into()),
        None => Ok((judge::plan::splice_all(s, &outcome.plans), outcome.plans)),
    }
}

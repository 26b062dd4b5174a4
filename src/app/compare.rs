//! `compare`: every model chosen (the reference first) and every outside run on every stage
//! (or those named), planned, run, audited and judged ([`judge::compare_all`]).

use engine::planner::Plan;
use judge::{ExternalSpec, Knobs, StageResult, Tolerances};
use space_robot::Scenario;
use space_robot::trajectory::ReadOptions;

use super::env::Env;
use super::error::AppError;
use super::plan::plan_for_run;

/// A comparison.
#[derive(Debug, Clone, Copy)]
pub struct CompareRequest<'a> {
    /// The scenario, validated.
    pub scenario: &'a Scenario,
    /// The stages compared, in order; `None`: every stage.
    pub stages: Option<&'a [String]>,
    /// The models by id; `None`: every registered one.
    pub models: Option<&'a [String]>,
    /// The model every other is judged against; `None`: the first of the models.
    pub reference: Option<&'a str>,
    /// The criteria's shared tolerances.
    pub tolerances: Tolerances,
    /// The solver knobs, given to each model as far as it takes them.
    pub knobs: Knobs,
    /// Outside runs, each judged on its stage like a model.
    pub external: &'a [ExternalSpec],
    /// How the outside runs' files are read (column maps, angle conventions).
    pub read: &'a ReadOptions,
}

/// The results and what was compared.
#[derive(Debug)]
pub struct CompareOutcome {
    /// Per stage compared, in order.
    pub results: Vec<StageResult>,
    /// The scenario compared: the request's with its automatic stages planned.
    pub planned: Scenario,
    /// The plans of its automatic stages.
    pub plans: Vec<Plan>,
    /// The models run, the reference first.
    pub models: Vec<String>,
}

/// Chooses the models, plans, reads the outside runs, runs and judges every stage.
pub fn compare(env: &Env, req: &CompareRequest) -> Result<CompareOutcome, AppError> {
    let s = req.scenario;
    let invalid = |value: String, reason: &str| AppError::Invalid { key: env.names.stages.into(), value, reason: reason.into() };
    if req.stages.is_some_and(<[String]>::is_empty) {
        return Err(invalid("[]".into(), "names no stage: name at least one, or none for every stage"));
    }
    for (i, name) in req.stages.into_iter().flatten().enumerate() {
        s.stage(name)?;
        if req.stages.is_some_and(|v| v[..i].contains(name)) {
            return Err(invalid(name.clone(), "is named twice"));
        }
    }
    let only = req.stages.filter(|v| v.len() == 1).map(|v| v[0].as_str());
    let steps = env.registry.any_fixed_step(req.models);
    let resolved = req.knobs.resolve(s, only, steps, &env.limits).map_err(AppError::Setting)?;
    let outside = req.external.len();
    let models = judge::select_models(env.registry, req.models, req.reference, &resolved.settings, env.names.keys(), outside)?;
    let (planned, plans) = plan_for_run(env, s, req.stages)?;
    resolved.notes.iter().for_each(|n| env.observer.note(n));
    let ids: Vec<String> = models.iter().map(|m| m.id()).collect();
    let compared: Vec<String> = req.stages.map_or_else(|| planned.stages.iter().map(|st| st.name.clone()).collect(), <[String]>::to_vec);
    let mut taken: Vec<String> = env.registry.ids().into_iter().map(String::from).collect();
    taken.extend(ids.iter().cloned());
    let external = judge::read_external(req.external, &planned, &compared, &taken, req.read, &env.limits)?;
    let opts = judge::CompareOptions { models, tolerances: req.tolerances, limits: env.limits, external, ..Default::default() };
    env.observer.runs_started(&ids, &compared[0], planned.duration);
    let results = judge::compare_all(&planned, req.stages, &opts, &|stage, model, t| env.observer.running(stage, model, t));
    env.observer.runs_finished();
    Ok(CompareOutcome { results: results?, planned, plans, models: ids })
}

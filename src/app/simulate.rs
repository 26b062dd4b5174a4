//! `simulate`: one registered model on one stage, its automatic schedule planned first.

use engine::planner::Plan;
use judge::Knobs;
use space_robot::Scenario;
use space_robot::run::{NoProgress, Progress, RunOutput};

use super::env::Env;
use super::error::AppError;
use super::plan::plan_for_run;

/// One model on one stage.
#[derive(Debug, Clone, Copy)]
pub struct SimulateRequest<'a> {
    /// The scenario, validated.
    pub scenario: &'a Scenario,
    /// The registered model's id.
    pub model: &'a str,
    /// The stage; `None`: the first.
    pub stage: Option<&'a str>,
    /// The solver knobs, given to the model as far as it takes them.
    pub knobs: Knobs,
}

/// The run and what it ran.
#[derive(Debug)]
pub struct SimulateOutcome {
    /// The model's run.
    pub output: RunOutput,
    /// The stage run.
    pub stage: String,
    /// The scenario run: the request's with its automatic stage planned.
    pub planned: Scenario,
    /// The plan of an automatic stage.
    pub plans: Vec<Plan>,
}

/// Plans the stage when automatic, resolves the knobs for the model and runs it.
pub fn simulate(env: &Env, req: &SimulateRequest) -> Result<SimulateOutcome, AppError> {
    let s = req.scenario;
    let stage = req.stage.map_or_else(|| s.stages[0].name.clone(), str::to_string);
    let auto = s.stage(&stage)?.is_auto();
    let model = req.model;
    if !env.registry.contains(model) {
        return Err(AppError::Invalid { key: env.names.model.into(), value: model.into(), reason: env.registry.unknown(model) });
    }
    // The knobs are checked before planning; an automatic stage resolves them again for its plan.
    let steps = env.registry.any_fixed_step(Some(&[model.to_string()]));
    let resolve = |s: &Scenario| req.knobs.resolve(s, Some(&stage), steps, &env.limits).map_err(AppError::Setting);
    let mut resolved = resolve(s)?;
    let (planned, plans) = if auto { plan_for_run(env, s, Some(std::slice::from_ref(&stage)))? } else { (s.clone(), Vec::new()) };
    if auto {
        resolved = resolve(&planned)?;
    }
    resolved.notes.iter().for_each(|n| env.observer.note(n));
    let sim = env.registry.build(model, &resolved.settings).expect("the model is registered");
    let names = [model.to_string()];
    env.observer.runs_started(&names, &stage, planned.duration);
    let on_time = |t: f64| env.observer.running(&stage, model, t);
    let progress: &dyn Progress = if env.observer.shows_progress() { &on_time } else { &NoProgress };
    let out = sim.run(&planned, planned.stage(&stage)?, progress);
    env.observer.runs_finished();
    let output = out.map_err(|e| AppError::of_run(e, model, &stage))?;
    Ok(SimulateOutcome { output, stage, planned, plans })
}

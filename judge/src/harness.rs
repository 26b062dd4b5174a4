//! Runs every model on a stage in parallel, compares every pair, judges each model's
//! conservation and audits each run's collisions with the exact shapes. Outside runs of the
//! stage ([`ExternalRun`]) join the models after them and are judged the same way.

use std::sync::Arc;

use engine::simulator::Simulator;
use rayon::prelude::*;
use space_robot::control::Schedule;
use space_robot::run::{Progress, RunOutput, SimulationError};
use space_robot::scenario::StageParams;
use space_robot::summary::RunSummary;
use space_robot::{Limits, Scenario};

use crate::audit::{AuditReport, AuditSettings, audit_sampled, audit_self_pairs};
use crate::criteria::{Criterion, Judged, Tolerances, compare_pair, conservation};
use crate::error::CompareError;
use crate::external::{ExternalRun, RATE_TOLERANCE};
use crate::registry::{ModelSettings, Registry};
use crate::result::{ModelRun, StageResult};

/// Everything that can be set for a comparison.
#[derive(Clone)]
pub struct CompareOptions {
    /// The models to run; the first is the reference every other is judged against.
    pub models: Vec<Arc<dyn Simulator>>,
    /// The criteria's shared tolerances.
    pub tolerances: Tolerances,
    /// The budgets the scenario is validated within and the audit works within (`--limit`).
    pub limits: Limits,
    /// Outside runs, each judged on its own stage after the models (default none).
    pub external: Vec<Arc<ExternalRun>>,
}

impl Default for CompareOptions {
    /// Every built-in model at its defaults, model.md §7's tolerances, the full audit.
    fn default() -> Self {
        Self {
            models: Registry::builtin().all(&ModelSettings::default()),
            tolerances: Tolerances::default(),
            limits: Limits::default(),
            external: Vec::new(),
        }
    }
}

impl CompareOptions {
    /// These options with `models` (the first the reference).
    pub fn with_models(models: Vec<Arc<dyn Simulator>>) -> Self {
        Self { models, ..Self::default() }
    }
}

/// Where the harness takes a model's run of a stage from: [`RunNow`] runs it; a campaign
/// shares one run between cases whose model inputs are equal (the `campaign` crate). Whatever
/// the source, the run's rows must be those `sim.run(scenario, params, progress)` gives, bit
/// for bit.
pub trait RunSource: Sync {
    /// `sim`'s run of stage `params` of `scenario`.
    fn run(
        &self,
        sim: &dyn Simulator,
        scenario: &Scenario,
        params: &StageParams,
        progress: &dyn Progress,
    ) -> Result<RunOutput, SimulationError>;

    /// The audit of the self pairs of `sim`'s run of `params`, when this source shares one
    /// between the runs it shares (no obstacle changes a self pair): `audit` makes it the
    /// first time. `None` (the default): the harness audits the self pairs with the rest.
    fn shared_self_pairs(
        &self,
        _sim: &dyn Simulator,
        _scenario: &Scenario,
        _params: &StageParams,
        _audit: &dyn Fn() -> Option<AuditReport>,
    ) -> Option<AuditReport> {
        None
    }
}

/// Runs every model now.
pub struct RunNow;

impl RunSource for RunNow {
    fn run(
        &self,
        sim: &dyn Simulator,
        scenario: &Scenario,
        params: &StageParams,
        progress: &dyn Progress,
    ) -> Result<RunOutput, SimulationError> {
        sim.run(scenario, params, progress)
    }
}

/// Runs stage `stage` of `scenario` on every model of `opts` in parallel, compares every
/// pair and audits every run. `progress` receives (model id, simulated time).
pub fn compare_stage(
    scenario: &Scenario,
    stage: &str,
    opts: &CompareOptions,
    progress: &(dyn Fn(&str, f64) + Sync),
) -> Result<StageResult, CompareError> {
    compare_stage_with(scenario, stage, opts, &RunNow, progress)
}

/// [`compare_stage`] with the models' runs taken from `runs`; each run is still audited and
/// judged against `scenario` (its obstacles).
pub fn compare_stage_with(
    scenario: &Scenario,
    stage: &str,
    opts: &CompareOptions,
    runs: &dyn RunSource,
    progress: &(dyn Fn(&str, f64) + Sync),
) -> Result<StageResult, CompareError> {
    scenario.validate_with(&opts.limits)?;
    if opts.models.len() + opts.external.iter().filter(|e| e.stage == stage).count() < 2 {
        return Err(CompareError::Mismatch {
            what: "--models".into(),
            reason: "a comparison needs at least two models (or outside runs)".into(),
        });
    }
    let params = scenario.stage(stage)?.clone();
    let schedule = Schedule::from_stage(&params).ok_or_else(|| CompareError::Mismatch {
        what: format!("stage {stage}"),
        reason: "has schedule = \"auto\": plan it first".into(),
    })?;
    let model = space_robot::Model::new(scenario);
    let names: Vec<String> = model.obstacles.iter().map(|o| o.name.clone()).collect();
    let external = opts.external.iter().filter(|e| e.stage == stage);
    let entries: Vec<Entry> = opts
        .models
        .iter()
        .map(|m| Entry { sim: m.clone(), source: runs, outside: None })
        .chain(external.map(|e| Entry { sim: e.clone(), source: &RunNow, outside: Some(e) }))
        .collect();
    let at = StageInputs { scenario, params: &params, model: &model, names: &names, opts };
    let runs: Vec<Result<ModelRun, CompareError>> = entries.par_iter().map(|e| run_one(e, &at, &|id, t| progress(id, t))).collect();
    let runs: Vec<ModelRun> = runs.into_iter().collect::<Result<_, _>>()?;
    let judged: Vec<Judged> =
        runs.iter().map(|r| Judged { id: &r.id, trajectory: &r.output.trajectory, tolerances: r.tolerances }).collect();
    let mut pairs = Vec::new();
    for i in 0..judged.len() {
        for j in i + 1..judged.len() {
            pairs.push(compare_pair(stage, &judged[i], &judged[j], &names, &opts.tolerances));
        }
    }
    Ok(StageResult { stage: stage.to_string(), schedule: schedule.switches, runs, pairs })
}

/// Why an outside run's momenta are not judged.
const NO_RATES: &str = "the file has no rate columns (base_vx, base_vy, base_omega, dq1 … dqn; docs/model.md §10)";

/// An outside run's momentum criteria: judged only from rates that agree with its poses
/// ([`ExternalRun::rate_mismatch`], itself a criterion), else not judged and why.
fn outside_conservation(run: &ExternalRun, momenta: Vec<Criterion>) -> Vec<Criterion> {
    let Some((mismatch, at)) = run.rate_mismatch() else {
        return momenta.into_iter().map(|c| c.not_judged(NO_RATES)).collect();
    };
    let detail = "RMS of Δpose/Δt − the mean of the rates at the interval's ends, against the RMS of Δpose/Δt (the worse of the base position and the angles)";
    let rates =
        Criterion::bound(format!("rates agree with poses, {}", run.name), mismatch, RATE_TOLERANCE, "relative", Some(at), detail.into());
    let mut out = vec![rates.clone()];
    if rates.pass {
        out.extend(momenta);
    } else {
        out.extend(momenta.into_iter().map(|c| c.not_judged(DISAGREEING_RATES)));
    }
    out
}

/// Why an outside run's momenta are not judged when its rates are not its poses'.
const DISAGREEING_RATES: &str = "the file's rate columns disagree with its poses (criterion `rates agree with poses`)";

/// What every run of one stage is audited and judged against.
struct StageInputs<'a> {
    scenario: &'a Scenario,
    params: &'a space_robot::scenario::StageParams,
    model: &'a space_robot::Model,
    names: &'a [String],
    opts: &'a CompareOptions,
}

/// One run of a stage: a model's, taken from `source`, or an outside run's.
struct Entry<'a> {
    sim: Arc<dyn Simulator>,
    source: &'a dyn RunSource,
    /// The outside run, audited on its own rows and judged on momentum only with rates.
    outside: Option<&'a Arc<ExternalRun>>,
}

/// Runs one model through its source (or takes an outside run) and audits and judges it
/// alone. An outside run's audit is of its own rows ([`ExternalRun::audit`]), not of the
/// resampled copy the pair criteria read.
fn run_one(entry: &Entry, at: &StageInputs, progress: &(dyn Fn(&str, f64) + Sync)) -> Result<ModelRun, CompareError> {
    let (sim, source) = (&*entry.sim, entry.source);
    let id = sim.id();
    let p = |t: f64| progress(&id, t);
    let output = source.run(sim, at.scenario, at.params, &p as &dyn Progress).map_err(|source| CompareError::Simulation {
        model: id.clone(),
        stage: at.params.name.clone(),
        source,
    })?;
    let settings = AuditSettings::within(&at.opts.limits);
    let audit = match entry.outside {
        Some(run) => run.audit(at.model, &settings)?,
        None => {
            let self_pairs = || audit_self_pairs(at.model, &output.trajectory, &settings).ok();
            let shared = source.shared_self_pairs(sim, at.scenario, at.params, &self_pairs);
            audit_sampled(at.model, &output.trajectory, &settings, shared.as_ref())?
        }
    };
    let tolerances = sim.tolerances();
    let mut conservation = conservation(&Judged { id: &id, trajectory: &output.trajectory, tolerances }, &at.opts.tolerances);
    if let Some(run) = entry.outside {
        conservation = outside_conservation(run, conservation);
    }
    Ok(ModelRun {
        summary: audited_summary(RunSummary::of(&output.trajectory, at.names), &audit),
        method: output.method.clone(),
        id,
        output,
        audit,
        tolerances,
        conservation,
    })
}

/// The run's summary with its exact-clearance facts taken from the audit, so that every
/// line and record says what the audit found between samples too.
fn audited_summary(mut summary: RunSummary, audit: &AuditReport) -> RunSummary {
    for (o, a) in summary.obstacles.iter_mut().zip(&audit.obstacles) {
        o.clearance.clone_from(&a.contacts);
        o.min_clearance = a.min_clearance;
    }
    summary
}

/// Runs several stages one after the other (`None`: every stage of the scenario).
/// `progress` receives (stage name, model id, simulated time).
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
    names.iter().map(|name| compare_stage(scenario, name, opts, &|model: &str, t: f64| progress(name, model, t))).collect()
}

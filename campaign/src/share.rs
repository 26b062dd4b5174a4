//! Model runs shared between the cases of a campaign whose model inputs are equal.
//!
//! Obstacles exert no force (model.md), so a model's run of a stage depends only on the
//! scenario without its obstacles, the stage (its given schedule) and the model with its
//! settings. A run is keyed on exactly those: the model's id, the stage's name, the case's
//! model settings ([`crate::ModelKnobs`]) as JSON, and the scenario with `obstacles` emptied
//! as JSON (every number in its round-trip form, so equal keys mean equal inputs). The
//! campaign's registry and `--limit`s are the same for every case and not in the key.
//!
//! A shared run is run once, on the scenario *without* obstacles, so it is the same whichever
//! case asks first; each case then gets a copy with its rows' obstacle columns restated for
//! its own obstacles from the rows' poses ([`space_robot::Model::restate_obstacles`]): bit
//! for bit the rows of its own run. The audit of the run's self pairs, which no obstacle
//! changes, is shared with it (made by the first case that asks); the audit of the obstacle
//! pairs, the judgement and the record stay the case's own.
//!
//! Not shared: stages with `schedule = "auto"` (their plan depends on the obstacles; a
//! planned stage's key is not among the counted ones, so it runs on its own), and keys that
//! only one case of this run needs.
//!
//! Memory: before the campaign runs, every case's keys are counted; an entry is dropped as
//! soon as the last case that needs it is done, and at most [`MAX_SHARED_RUNS`] runs are
//! held at once (past that a case runs its own, which gives the same rows).

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use engine::simulator::Simulator;
use judge::RunSource;
use judge::audit::AuditReport;
use rayon::prelude::*;
use space_robot::run::{Progress, RunOutput, SimulationError};
use space_robot::scenario::StageParams;
use space_robot::{Model, Scenario};

use crate::cases::Case;
use crate::file::ModelKnobs;
use crate::resolve::Sweep;

/// Most shared runs held at once (a paper-size run of 60 s holds 6 001 rows, about 1 MB).
pub const MAX_SHARED_RUNS: usize = 64;

/// A run done once for every case with its key: who ran it, what came out, and the audit of
/// its self pairs (made by the first case that asks; `None` when it failed, and each case
/// then audits its own to get the error).
struct Shared {
    by: String,
    output: Result<RunOutput, SimulationError>,
    self_pairs: OnceLock<Option<AuditReport>>,
}

/// A key's run and how many cases still need it.
struct Slot {
    users: usize,
    cell: Arc<OnceLock<Shared>>,
}

/// The shared runs of one campaign run.
pub struct RunCache {
    slots: Mutex<HashMap<String, Slot>>,
    /// Slots whose run is done (held in memory).
    held: AtomicUsize,
}

/// The key of `model`'s run of `stage` of `scenario` with `knobs` (JSON), or `None` when the
/// stage has `schedule = "auto"` or the scenario does not serialise.
pub fn run_key(scenario: &Scenario, stage: &str, model: &str, knobs: &str) -> Option<String> {
    if scenario.stage(stage).ok()?.strategy().is_some() {
        return None;
    }
    let mut bare = scenario.clone();
    bare.obstacles.clear();
    let json = serde_json::to_string(&bare).ok()?;
    Some(format!("{model}\u{1f}{stage}\u{1f}{knobs}\u{1f}{json}"))
}

/// The settings of a case as they enter a run's key.
pub fn knobs_key(knobs: &ModelKnobs) -> String {
    serde_json::to_string(knobs).unwrap_or_default()
}

/// The keys of every shareable run of `case` (one per model and given stage); none for an
/// invalid case.
fn case_keys(sweep: &Sweep, case: &Case) -> Vec<String> {
    let Ok((scenario, knobs)) = sweep.scenario_of(case) else { return Vec::new() };
    let knobs = knobs_key(&knobs);
    let per_stage = |st: &String| sweep.models.iter().filter_map(|m| run_key(&scenario, st, m, &knobs)).collect::<Vec<_>>();
    sweep.stages.iter().flat_map(per_stage).collect()
}

impl RunCache {
    /// The cache for running `cases` of `sweep`: the keys two or more of them need.
    pub fn plan(sweep: &Sweep, cases: &[Case]) -> Self {
        let keys: Vec<Vec<String>> = cases.par_iter().map(|c| case_keys(sweep, c)).collect();
        let mut users: HashMap<String, usize> = HashMap::new();
        for k in keys.into_iter().flatten() {
            *users.entry(k).or_default() += 1;
        }
        let slots = users.into_iter().filter(|(_, n)| *n >= 2).map(|(k, users)| (k, Slot { users, cell: Arc::default() })).collect();
        Self { slots: Mutex::new(slots), held: AtomicUsize::new(0) }
    }

    /// Number of keys shared by two or more cases (not yet released).
    pub fn shared_keys(&self) -> usize {
        self.lock().len()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<String, Slot>> {
        self.slots.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The run of `key`, when it is shared and room is left for it.
    fn cell(&self, key: &str) -> Option<Arc<OnceLock<Shared>>> {
        let slots = self.lock();
        let cell = slots.get(key)?.cell.clone();
        (cell.get().is_some() || self.held.load(Ordering::SeqCst) < MAX_SHARED_RUNS).then_some(cell)
    }

    /// A case that needed `keys` is done with them: each run no case needs any more is
    /// dropped.
    fn release(&self, keys: &[String]) {
        let mut slots = self.lock();
        for k in keys {
            let Some(slot) = slots.get_mut(k) else { continue };
            slot.users = slot.users.saturating_sub(1);
            if slot.users == 0
                && let Some(slot) = slots.remove(k)
                && slot.cell.get().is_some()
            {
                self.held.fetch_sub(1, Ordering::SeqCst);
            }
        }
    }
}

/// One case's runs: from the cache when shared, run now otherwise. Which of its runs were
/// another case's is noted by (stage, model) for its record.
pub struct CaseRuns<'a> {
    cache: Option<&'a RunCache>,
    case: String,
    knobs: String,
    keys: Vec<String>,
    reused: Mutex<Vec<(String, String, String)>>,
}

impl<'a> CaseRuns<'a> {
    /// The runs of case `case` with `knobs` (from `cache`, when given); `keys` are the keys
    /// it was counted for, released when it is dropped.
    pub fn new(cache: Option<&'a RunCache>, case: &str, knobs: &ModelKnobs, keys: Vec<String>) -> Self {
        Self { cache, case: case.into(), knobs: knobs_key(knobs), keys, reused: Mutex::new(Vec::new()) }
    }

    /// The runs of `case` of `sweep` (its scenario and settings), from `cache`.
    pub fn of_case(cache: Option<&'a RunCache>, sweep: &Sweep, case: &Case, knobs: &ModelKnobs) -> Self {
        let keys = if cache.is_some() { case_keys(sweep, case) } else { Vec::new() };
        Self::new(cache, &case.id, knobs, keys)
    }

    /// The case whose run of `model` in `stage` this case reused, if it reused one.
    pub fn reused_from(&self, stage: &str, model: &str) -> Option<String> {
        let reused = self.reused.lock().unwrap_or_else(|e| e.into_inner());
        reused.iter().find(|(s, m, _)| s == stage && m == model).map(|(_, _, by)| by.clone())
    }
}

impl Drop for CaseRuns<'_> {
    fn drop(&mut self) {
        if let Some(cache) = self.cache {
            cache.release(&self.keys);
        }
    }
}

impl RunSource for CaseRuns<'_> {
    fn run(
        &self,
        sim: &dyn Simulator,
        scenario: &Scenario,
        params: &StageParams,
        progress: &dyn Progress,
    ) -> Result<RunOutput, SimulationError> {
        let id = sim.id();
        let cell = self.shared_cell(scenario, params, &id);
        let Some((cache, cell)) = cell else { return sim.run(scenario, params, progress) };
        let start = Instant::now();
        let shared = cell.get_or_init(|| {
            cache.held.fetch_add(1, Ordering::SeqCst);
            let mut bare = scenario.clone();
            bare.obstacles.clear();
            Shared { by: self.case.clone(), output: sim.run(&bare, params, progress), self_pairs: OnceLock::new() }
        });
        let mut output = shared.output.clone()?;
        Model::new(scenario).restate_obstacles(&mut output.trajectory.rows);
        output.stats.wall_time = start.elapsed().as_secs_f64();
        if shared.by != self.case {
            self.reused.lock().unwrap_or_else(|e| e.into_inner()).push((params.name.clone(), id, shared.by.clone()));
        }
        Ok(output)
    }

    fn shared_self_pairs(
        &self,
        sim: &dyn Simulator,
        scenario: &Scenario,
        params: &StageParams,
        audit: &dyn Fn() -> Option<AuditReport>,
    ) -> Option<AuditReport> {
        let (_, cell) = self.shared_cell(scenario, params, &sim.id())?;
        cell.get()?.self_pairs.get_or_init(audit).clone()
    }
}

impl CaseRuns<'_> {
    /// The cache and the cell of `model`'s run of stage `params`, when that run is shared.
    fn shared_cell(&self, scenario: &Scenario, params: &StageParams, model: &str) -> Option<(&RunCache, Arc<OnceLock<Shared>>)> {
        let cache = self.cache?;
        Some((cache, cache.cell(&run_key(scenario, &params.name, model, &self.knobs)?)?))
    }
}

//! A sweep ready to run: the file validated against its base scenario, every varied key
//! checked to name a value before any case runs (and written in its one spelling), and the
//! manifest that ties a campaign folder to it and to the build that runs it.

use std::path::Path;

use serde::{Deserialize, Serialize};
use space_robot::provenance::{BuildInfo, Provenance};
use space_robot::{Limits, Scenario};

use crate::cases::{Case, case, case_count, fnv1a};
use crate::file::{ModelKnobs, Spread, SweepError, SweepFile, load_base};
use crate::vary::{canonical_key, check_key, set_key};
use judge::{Registry, Setup};

/// Prefix of the varied keys that set model settings rather than scenario values.
pub const SETTINGS_PREFIX: &str = "settings.";

/// The model settings a sweep may vary, and whether each is a whole number.
pub const SETTINGS_KEYS: &[(&str, bool)] = &[("rapier.dt", false), ("rapier.substeps", true), ("ode.rtol", false), ("ode.atol", false)];

/// A settings key's value as its type needs it (a whole number for `rapier.substeps`).
fn setting_value(key: &str, v: &toml::Value) -> Result<toml::Value, String> {
    match (SETTINGS_KEYS.iter().find(|(k, _)| *k == key), v) {
        (None, _) => Err(format!(
            "not a model setting; they are {}",
            SETTINGS_KEYS.iter().map(|(k, _)| format!("settings.{k}")).collect::<Vec<_>>().join(", ")
        )),
        (Some((_, true)), toml::Value::Float(f)) if f.fract() == 0.0 && f.abs() < 1e9 => Ok(toml::Value::Integer(*f as i64)),
        (Some(_), v) => Ok(v.clone()),
    }
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The file as given (its `base` as written).
    pub file: SweepFile,
    /// Each varied key's spread.
    pub spreads: Vec<Spread>,
    /// The base scenario.
    pub base: Scenario,
    /// The stages run per case.
    pub stages: Vec<String>,
    /// The models, the reference first.
    pub models: Vec<String>,
    /// The budgets every case's scenario is validated within.
    pub limits: Limits,
    /// The models it may run.
    pub registry: Registry,
    /// The build that runs it (part of the fingerprint: rows of two builds never mix).
    pub build: BuildInfo,
}

/// `DIR/sweep.json`: the sweep a campaign folder holds, with its base scenario inlined, so
/// that the folder alone can be resumed, merged and reported on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Manifest {
    /// The run that made the folder: its build (which every row must share), the base
    /// scenario, the command line, the time.
    pub provenance: Provenance,
    /// FNV-1a of the file, the base scenario and the build's version and commit: folders of
    /// one sweep run by one build share it.
    pub fingerprint: String,
    /// Number of cases of the whole sweep.
    pub cases: usize,
    /// The sweep file.
    pub file: SweepFile,
    /// The base scenario as TOML.
    pub base: String,
}

impl Sweep {
    /// Reads and validates a sweep file; a scenario file named by `base` is read relative
    /// to it.
    pub fn from_file(path: &Path, setup: &Setup) -> Result<Self, SweepError> {
        let text =
            space_robot::scenario::read_small_text(path).map_err(|message| SweepError::Io { path: path.display().to_string(), message })?;
        let file = SweepFile::from_toml_str(&text)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let base = load_base(&file.base, dir, &setup.limits)?;
        Self::new(file, base, setup)
    }

    /// Validates `file` against `base`.
    pub fn new(file: SweepFile, base: Scenario, setup: &Setup) -> Result<Self, SweepError> {
        let (limits, registry) = (&setup.limits, &setup.registry);
        let spreads = file.validate()?;
        base.validate_with(limits)?;
        let stages = if file.stages.is_empty() { base.stages.iter().map(|s| s.name.clone()).collect() } else { file.stages.clone() };
        for (i, st) in stages.iter().enumerate() {
            base.stage(st).map_err(|e| SweepError::invalid(format!("stages[{i}]"), st, e.to_string()))?;
            if stages[..i].contains(st) {
                return Err(SweepError::invalid(format!("stages[{i}]"), st, "is named twice"));
            }
        }
        let models = if file.models.is_empty() { registry.ids().iter().map(|s| s.to_string()).collect() } else { file.models.clone() };
        for (i, m) in models.iter().enumerate() {
            if !registry.contains(m) {
                return Err(SweepError::invalid(
                    format!("models[{i}]"),
                    format!("{m:?}"),
                    format!("unknown model; the models are {}", registry.ids().join(", ")),
                ));
            }
            if models[..i].contains(m) {
                return Err(SweepError::invalid(format!("models[{i}]"), m, "is named twice"));
            }
        }
        if models.len() < 2 {
            return Err(SweepError::invalid("models", models.join(", "), "a comparison needs at least two models"));
        }
        let mut file = file;
        canonical_keys(&mut file, &base)?;
        check_knobs(&file.settings).map_err(|(k, v, r)| SweepError::invalid(format!("settings.{k}"), v, r))?;
        Ok(Self { file, spreads, base, stages, models, limits: *limits, registry: registry.clone(), build: BuildInfo::library() })
    }

    /// This sweep run by `build` (the binary's; [`Sweep::new`] gives the library's).
    pub fn with_build(mut self, build: BuildInfo) -> Self {
        self.build = build;
        self
    }

    /// The sweep of a campaign folder's manifest, to be run (resumed, merged, reported) by
    /// `build`: a folder made by another build is refused.
    pub fn from_manifest(m: &Manifest, setup: &Setup, build: &BuildInfo) -> Result<Self, SweepError> {
        let base = Scenario::from_toml_str_with(&m.base, &setup.limits)?;
        let s = Self::new(m.file.clone(), base, setup)?.with_build(m.provenance.build.clone());
        same_build("sweep.json", &s.build, build)?;
        if s.manifest().fingerprint != m.fingerprint {
            return Err(SweepError::Folder {
                path: "sweep.json".into(),
                reason: "its fingerprint does not match its contents (edited by hand?)".into(),
            });
        }
        Ok(s)
    }

    /// The manifest of this sweep.
    pub fn manifest(&self) -> Manifest {
        let mut file = self.file.clone();
        file.base = "inline".into();
        let base = self.base.to_toml_string();
        let text = serde_json::to_string(&(&file, &base, &self.build.version, &self.build.commit)).expect("a sweep serialises");
        let fingerprint = format!("{:016x}", fnv1a(text.as_bytes()));
        Manifest { provenance: self.provenance(), fingerprint, cases: self.case_count(), file, base }
    }

    /// The provenance of this sweep's outputs now: its build, its base scenario, this
    /// process's command line.
    pub fn provenance(&self) -> Provenance {
        Provenance::new(&self.build, &self.base, std::env::args().collect())
    }

    /// The base scenario's value of a scenario key, when it is a number (None for a
    /// settings key or a value that is not a number).
    pub fn base_number(&self, key: &str) -> Option<f64> {
        if key.starts_with(SETTINGS_PREFIX) {
            return None;
        }
        let scenario = toml::Value::try_from(&self.base).ok()?;
        crate::vary::get_key(&scenario, key).and_then(crate::cases::as_number)
    }

    /// Number of cases.
    pub fn case_count(&self) -> usize {
        case_count(&self.file, &self.spreads)
    }

    /// Case `index` (< [`Sweep::case_count`]).
    pub fn case(&self, index: usize) -> Case {
        case(&self.file, &self.spreads, index)
    }

    /// The scenario and model settings of `case`, or why they are invalid (naming key and
    /// value).
    pub fn scenario_of(&self, case: &Case) -> Result<(Scenario, ModelKnobs), String> {
        let mut scenario = toml::Value::try_from(&self.base).expect("a scenario serialises");
        let mut settings = toml::Value::try_from(self.file.settings).expect("settings serialise");
        for (key, value) in &case.values {
            let set = match key.strip_prefix(SETTINGS_PREFIX) {
                Some(rest) => setting_value(rest, value).and_then(|v| set_key(&mut settings, rest, v, true)),
                None => set_key(&mut scenario, key, value.clone(), false),
            };
            set.map_err(|e| format!("{key} = {}: {e}", crate::cases::format_value(value)))?;
        }
        let text = toml::to_string(&scenario).map_err(|e| format!("the case's scenario does not serialise: {e}"))?;
        let s = Scenario::from_toml_str_with(&text, &self.limits).map_err(|e| e.to_string())?;
        let knobs: ModelKnobs = serde_path_to_error::deserialize(settings).map_err(|e| {
            let key = e.path().to_string();
            format!("settings.{key}: {}", e.into_inner())
        })?;
        check_knobs(&knobs).map_err(|(k, v, r)| format!("settings.{k} = {v}: {r}"))?;
        Ok((s, knobs))
    }
}

/// Refuses what `path` (a folder's manifest, a row) holds when `held`, the build that wrote
/// it, is not `running` (version and commit).
pub fn same_build(path: &str, held: &BuildInfo, running: &BuildInfo) -> Result<(), SweepError> {
    if (&held.version, &held.commit) == (&running.version, &running.commit) {
        return Ok(());
    }
    Err(SweepError::OtherBuild { path: path.into(), held: held.label(), running: running.label() })
}

/// Checks that every varied key names a value of `base` or of the settings, and replaces it
/// by its one spelling ([`canonical_key`]), so that two spellings of one value, or a key
/// inside another (`links.mass` and `links.mass[1]`), are refused naming both.
fn canonical_keys(file: &mut SweepFile, base: &Scenario) -> Result<(), SweepError> {
    let scenario = toml::Value::try_from(base).expect("a scenario serialises");
    let settings = toml::Value::try_from(file.settings).expect("settings serialise");
    let inside = |outer: &str, inner: &str| inner.strip_prefix(outer).is_some_and(|r| r.starts_with(['.', '[']));
    let mut canonical: Vec<String> = Vec::new();
    for (i, v) in file.vary.iter().enumerate() {
        let at = format!("vary[{i}].key");
        let key = match v.key.strip_prefix(SETTINGS_PREFIX) {
            Some(rest) => setting_value(rest, &toml::Value::Boolean(false))
                .and_then(|_| check_key(&settings, rest, true))
                .and_then(|_| canonical_key(&settings, rest))
                .map(|k| format!("{SETTINGS_PREFIX}{k}")),
            None => check_key(&scenario, &v.key, false).and_then(|_| canonical_key(&scenario, &v.key)),
        }
        .map_err(|reason| SweepError::invalid(&at, &v.key, reason))?;
        if let Some(j) = canonical.iter().position(|k| *k == key || inside(k, &key) || inside(&key, k)) {
            let (prev, canon) = (&file.vary[j].key, &canonical[j]);
            let reason = if *canon == key {
                format!("names the same value as vary[{j}].key = {prev} (both are {key}); vary each value once")
            } else {
                format!("overlaps vary[{j}].key = {prev} ({key} and {canon} set one value twice); vary each value once")
            };
            return Err(SweepError::invalid(&at, &v.key, reason));
        }
        canonical.push(key);
    }
    for (v, key) in file.vary.iter_mut().zip(canonical) {
        v.key = key;
    }
    Ok(())
}

/// Model settings that cannot work: (key, value, reason).
fn check_knobs(k: &ModelKnobs) -> Result<(), (&'static str, String, &'static str)> {
    if let Some(dt) = k.rapier.dt
        && !(dt > 0.0 && dt <= 1.0)
    {
        return Err(("rapier.dt", dt.to_string(), "must lie in (0, 1] s"));
    }
    if let Some(n) = k.rapier.substeps
        && !(1..=1000).contains(&n)
    {
        return Err(("rapier.substeps", n.to_string(), "must lie in 1..=1000"));
    }
    if let Some(r) = k.ode.rtol
        && !(1e-14..=0.1).contains(&r)
    {
        return Err(("ode.rtol", r.to_string(), "must lie in [1e-14, 0.1]"));
    }
    if let Some(a) = k.ode.atol
        && !(1e-16..=1.0).contains(&a)
    {
        return Err(("ode.atol", a.to_string(), "must lie in [1e-16, 1]"));
    }
    Ok(())
}

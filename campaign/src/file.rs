//! The sweep file: a base scenario, the stages, the models, the tolerances and the varied
//! keys, each a list, a grid or a seeded distribution. Parsing rejects unknown keys;
//! [`SweepFile::validate`] rejects values that cannot make a campaign, naming key and value.

use std::path::Path;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use space_robot::{Limits, Scenario};

use judge::Tolerances;

/// Most cases one sweep file may generate.
pub const MAX_CASES: usize = 1_000_000;
/// Most varied keys.
pub const MAX_VARIED_KEYS: usize = 32;
/// Most entries of one `values` list or one grid.
pub const MAX_VALUES: usize = 100_000;

/// Why a sweep file cannot be used, or a campaign folder cannot be run, merged or read.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// Not TOML or not of the sweep file's shape.
    #[error("{}{key}: {message}", location.map_or(String::new(), |(l, c)| format!("line {l}, column {c}: ")))]
    Parse {
        /// Dotted path of the offending key.
        key: String,
        /// The parser's message.
        message: String,
        /// 1-based line and column.
        location: Option<(usize, usize)>,
    },
    /// A value that parses but cannot make a campaign.
    #[error("{key} = {value}: {reason}")]
    Invalid {
        /// Dotted key, e.g. `vary[1].grid.steps`.
        key: String,
        /// The offending value.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// The base scenario is invalid.
    #[error("base scenario")]
    Base(#[from] space_robot::ScenarioError),
    /// A campaign folder that does not hold this sweep, or a damaged record in it.
    #[error("{path}: {reason}")]
    Folder {
        /// The folder or file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// A folder or a row written by another build than the one running: rows of two builds
    /// never mix in one campaign.
    #[error("{path}: written by {held}, but this is {running}; rows of two builds never mix: use that build, or a new folder")]
    OtherBuild {
        /// The manifest or record.
        path: String,
        /// The build that wrote it.
        held: String,
        /// The build running now.
        running: String,
    },
    /// Writing an output failed.
    #[error(transparent)]
    Output(#[from] space_robot::OutputError),
    /// Drawing a picture of the campaign failed.
    #[error("picture {name}: {message}")]
    Plot {
        /// The picture.
        name: String,
        /// The backend's message.
        message: String,
    },
}

impl SweepError {
    /// Shorthand for [`SweepError::Invalid`].
    pub fn invalid(key: impl Into<String>, value: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        Self::Invalid { key: key.into(), value: value.to_string(), reason: reason.into() }
    }
}

impl space_robot::Classify for SweepError {
    /// The input's, but writing failing midway and a picture that cannot be drawn.
    fn class(&self) -> space_robot::ExitClass {
        match self {
            Self::Output(o) => o.class(),
            Self::Plot { .. } => space_robot::ExitClass::Runtime,
            _ => space_robot::ExitClass::BadInput,
        }
    }
}

/// A sweep file as written (see [`EXAMPLE`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Free text naming the campaign.
    pub name: String,
    /// `"paper"`, `"paper-auto"`, or a scenario file, relative to the sweep file.
    pub base: String,
    /// The stages run per case, in order; default every stage of the base.
    #[serde(default)]
    pub stages: Vec<String>,
    /// The models, the reference first; default every built-in model.
    #[serde(default)]
    pub models: Vec<String>,
    /// Draws per grid point when a key has a distribution; default 1.
    #[serde(default = "one")]
    pub samples: usize,
    /// Seed of every distribution; default 1.
    #[serde(default = "one_u64")]
    pub seed: u64,
    /// The judging tolerances; default model.md §7's.
    #[serde(default)]
    pub tolerances: ToleranceSettings,
    /// Fixed model settings; a varied key `settings.…` overrides them per case.
    #[serde(default)]
    pub settings: ModelKnobs,
    /// The varied keys.
    #[serde(default)]
    pub vary: Vec<Vary>,
}

fn one() -> usize {
    1
}
fn one_u64() -> u64 {
    1
}

/// Tolerances of the criteria (model.md §7), each `None` for the default.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ToleranceSettings {
    /// Tip-position tolerance, m; default: the looser model's (1e-3).
    pub tip: Option<f64>,
    /// Joint-angle tolerance, degrees; default: the looser model's (0.1).
    pub joint_deg: Option<f64>,
    /// Shift of a collision interval's ends, s; default 0.1.
    pub interval: Option<f64>,
}

impl ToleranceSettings {
    /// The criteria's tolerances.
    pub fn tolerances(&self) -> Tolerances {
        let mut t = Tolerances::default();
        t.tip = self.tip;
        t.joint_angle_deg = self.joint_deg;
        t.interval_end = self.interval.unwrap_or(t.interval_end);
        t
    }
}

/// Model settings a campaign may fix or vary (`settings.rapier.dt`, `settings.ode.rtol`, …).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelKnobs {
    /// Rapier's settings.
    #[serde(default)]
    pub rapier: RapierKnobs,
    /// The ODE models' (rigid, bond graph) adaptive BDF tolerances.
    #[serde(default)]
    pub ode: OdeKnobs,
}

/// Rapier's settings.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RapierKnobs {
    /// Time step, s; default: derived from each stage's stability limit.
    pub dt: Option<f64>,
    /// Solver substeps; default 1.
    pub substeps: Option<usize>,
}

/// BDF tolerances of the rigid and bond-graph models.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OdeKnobs {
    /// Relative tolerance; default 1e-8.
    pub rtol: Option<f64>,
    /// Absolute tolerance; default 1e-10.
    pub atol: Option<f64>,
}

/// One varied key and how its values are chosen: exactly one of `values`, `grid`,
/// `uniform`, `normal`, `lhs`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// Dotted path in the scenario (`tip_pid.kp`, `links.mass[2]`,
    /// `obstacles.hexagon.center[0]`: a list of tables is indexed by `name`) or in the model
    /// settings (`settings.rapier.dt`).
    pub key: String,
    /// Each of these values in turn (numbers, or any TOML value, e.g. `[0.9, 0.72]`).
    #[schemars(with = "Option<Vec<serde_json::Value>>")]
    pub values: Option<Vec<toml::Value>>,
    /// Evenly spaced values.
    pub grid: Option<Grid>,
    /// Seeded uniform draws in [low, high).
    pub uniform: Option<Range>,
    /// Seeded normal draws.
    pub normal: Option<Normal>,
    /// Seeded Latin-hypercube draws in [low, high): one per stratum over the `samples`.
    pub lhs: Option<Range>,
}

/// `steps` values from `from` to `to`, both included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values, ≥ 1 (1: `from` only).
    pub steps: usize,
}

/// A half-open interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Lower end.
    pub low: f64,
    /// Upper end, > low.
    pub high: f64,
}

/// A normal distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Normal {
    /// Mean.
    pub mean: f64,
    /// Standard deviation, > 0.
    pub sd: f64,
}

/// How a key's values are chosen, once validated.
#[derive(Debug, Clone, PartialEq)]
pub enum Spread {
    /// These values.
    Values(Vec<toml::Value>),
    /// A grid.
    Grid(Grid),
    /// Uniform draws.
    Uniform(Range),
    /// Normal draws.
    Normal(Normal),
    /// Latin-hypercube draws.
    Lhs(Range),
}

impl Spread {
    /// Whether the values are drawn at random (one per sample).
    pub fn is_random(&self) -> bool {
        matches!(self, Spread::Uniform(_) | Spread::Normal(_) | Spread::Lhs(_))
    }
}

impl Vary {
    /// The one way of choosing values this entry gives.
    pub fn spread(&self, at: &str) -> Result<Spread, SweepError> {
        let mut found = Vec::new();
        if let Some(v) = &self.values {
            found.push(("values", Spread::Values(v.clone())));
        }
        if let Some(g) = self.grid {
            found.push(("grid", Spread::Grid(g)));
        }
        if let Some(r) = self.uniform {
            found.push(("uniform", Spread::Uniform(r)));
        }
        if let Some(n) = self.normal {
            found.push(("normal", Spread::Normal(n)));
        }
        if let Some(r) = self.lhs {
            found.push(("lhs", Spread::Lhs(r)));
        }
        if found.len() != 1 {
            let names: Vec<&str> = found.iter().map(|(n, _)| *n).collect();
            return Err(SweepError::invalid(
                at,
                &self.key,
                format!(
                    "needs exactly one of values, grid, uniform, normal, lhs; has {}",
                    if names.is_empty() { "none".into() } else { names.join(", ") }
                ),
            ));
        }
        Ok(found.pop().expect("one").1)
    }

    /// The spread of the varied key at `at` (`vary[i]`), its key new to `seen` and its values checked.
    fn checked_spread(&self, at: &str, seen: &mut std::collections::HashSet<String>) -> Result<Spread, SweepError> {
        if self.key.trim().is_empty() || self.key.len() > 200 {
            return Err(SweepError::invalid(
                format!("{at}.key"),
                format!("{:?}", self.key),
                "must be a dotted path of at most 200 characters",
            ));
        }
        if !seen.insert(self.key.clone()) {
            return Err(SweepError::invalid(format!("{at}.key"), &self.key, "is varied twice"));
        }
        let s = self.spread(&format!("{at}.key"))?;
        check_spread(at, &s)?;
        Ok(s)
    }
}

fn finite(key: &str, v: f64) -> Result<(), SweepError> {
    if v.is_finite() && v.abs() <= 1e15 {
        Ok(())
    } else {
        Err(SweepError::invalid(key, crate::summary::number(v), "must be a finite number of magnitude at most 1e15"))
    }
}

impl SweepFile {
    /// Parses TOML text (no validation: see [`SweepFile::validate`]).
    pub fn from_toml_str(text: &str) -> Result<Self, SweepError> {
        let parse_error = |e: toml::de::Error, key: String| SweepError::Parse {
            key,
            message: e.message().to_string(),
            location: e.span().map(|sp| line_col(text, sp.start)),
        };
        let de = toml::Deserializer::parse(text).map_err(|e| parse_error(e, String::new()))?;
        serde_path_to_error::deserialize(de).map_err(|e| {
            let key = e.path().to_string();
            parse_error(e.into_inner(), if key == "." { "sweep file".into() } else { key })
        })
    }

    /// Checks every value that does not depend on the base scenario and returns each key's
    /// spread.
    pub fn validate(&self) -> Result<Vec<Spread>, SweepError> {
        self.validate_header()?;
        let mut seen = std::collections::HashSet::new();
        let mut spreads = Vec::new();
        for (i, v) in self.vary.iter().enumerate() {
            spreads.push(v.checked_spread(&format!("vary[{i}]"), &mut seen)?);
        }
        let random = spreads.iter().any(Spread::is_random);
        if self.samples > 1 && !random {
            return Err(SweepError::invalid("samples", self.samples, "more than one sample needs a key with uniform, normal or lhs"));
        }
        self.check_case_count(&spreads)?;
        Ok(spreads)
    }

    /// Checks the name, the number of varied keys, the samples and the tolerances.
    fn validate_header(&self) -> Result<(), SweepError> {
        if self.name.chars().count() > space_robot::scenario::MAX_NAME_CHARS {
            return Err(SweepError::invalid("name", self.name.chars().take(40).collect::<String>() + "…", "longer than 100 characters"));
        }
        if self.name.chars().any(char::is_control) {
            return Err(SweepError::invalid("name", self.name.escape_debug().to_string(), "must not contain control characters"));
        }
        if self.vary.is_empty() {
            return Err(SweepError::invalid("vary", "[]", "a sweep needs at least one [[vary]] key"));
        }
        if self.vary.len() > MAX_VARIED_KEYS {
            return Err(SweepError::invalid("vary", self.vary.len(), format!("at most {MAX_VARIED_KEYS} varied keys")));
        }
        if !(1..=MAX_CASES).contains(&self.samples) {
            return Err(SweepError::invalid("samples", self.samples, format!("must lie in 1..={MAX_CASES}")));
        }
        for (k, v) in [
            ("tolerances.tip", self.tolerances.tip),
            ("tolerances.joint_deg", self.tolerances.joint_deg),
            ("tolerances.interval", self.tolerances.interval),
        ] {
            if let Some(v) = v
                && !(v > 0.0 && v.is_finite())
            {
                return Err(SweepError::invalid(k, v, "must be a finite number > 0"));
            }
        }
        Ok(())
    }

    /// Refuses a sweep of more than [`MAX_CASES`] cases, naming the key that passes it.
    fn check_case_count(&self, spreads: &[Spread]) -> Result<(), SweepError> {
        let mut total: usize = self.samples;
        for (i, s) in spreads.iter().enumerate() {
            let n = match s {
                Spread::Values(v) => v.len(),
                Spread::Grid(g) => g.steps,
                _ => 1,
            };
            total = total.checked_mul(n).filter(|&t| t <= MAX_CASES).ok_or_else(|| {
                SweepError::invalid(format!("vary[{i}]"), &self.vary[i].key, format!("the sweep would have more than {MAX_CASES} cases"))
            })?;
        }
        Ok(())
    }
}

/// Checks a spread's numbers: finite, its ranges non-empty, its lists and grids not too long.
fn check_spread(at: &str, s: &Spread) -> Result<(), SweepError> {
    match s {
        Spread::Values(vals) => {
            if vals.is_empty() || vals.len() > MAX_VALUES {
                return Err(SweepError::invalid(format!("{at}.values"), vals.len(), format!("needs 1..={MAX_VALUES} entries")));
            }
            for (j, x) in vals.iter().enumerate() {
                check_value(&format!("{at}.values[{j}]"), x)?;
            }
        }
        Spread::Grid(g) => {
            finite(&format!("{at}.grid.from"), g.from)?;
            finite(&format!("{at}.grid.to"), g.to)?;
            if !(1..=MAX_VALUES).contains(&g.steps) {
                return Err(SweepError::invalid(format!("{at}.grid.steps"), g.steps, format!("must lie in 1..={MAX_VALUES}")));
            }
        }
        Spread::Uniform(r) | Spread::Lhs(r) => {
            let name = if matches!(s, Spread::Lhs(_)) { "lhs" } else { "uniform" };
            finite(&format!("{at}.{name}.low"), r.low)?;
            finite(&format!("{at}.{name}.high"), r.high)?;
            if r.high <= r.low {
                return Err(SweepError::invalid(format!("{at}.{name}.high"), r.high, format!("must be greater than low = {}", r.low)));
            }
        }
        Spread::Normal(n) => {
            finite(&format!("{at}.normal.mean"), n.mean)?;
            finite(&format!("{at}.normal.sd"), n.sd)?;
            if n.sd <= 0.0 {
                return Err(SweepError::invalid(format!("{at}.normal.sd"), n.sd, "must be > 0"));
            }
        }
    }
    Ok(())
}

/// Values of a `values` list: numbers finite, nesting shallow, text short.
fn check_value(key: &str, v: &toml::Value) -> Result<(), SweepError> {
    match v {
        toml::Value::Float(f) => finite(key, *f),
        toml::Value::Array(a) if a.len() <= 1000 => a.iter().enumerate().try_for_each(|(j, x)| match x {
            toml::Value::Array(_) | toml::Value::Table(_) => {
                Err(SweepError::invalid(key, x, "lists inside a value's list are not supported"))
            }
            x => check_value(&format!("{key}[{j}]"), x),
        }),
        toml::Value::String(s) if s.len() <= 200 => Ok(()),
        toml::Value::Integer(_) | toml::Value::Boolean(_) => Ok(()),
        other => Err(SweepError::invalid(key, other, "must be a number, a boolean, a short string or a short list of them")),
    }
}

/// 1-based (line, column) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    (before.matches('\n').count() + 1, before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1)
}

/// The base scenario of a sweep file: a built-in one or a file relative to `dir`.
pub fn load_base(base: &str, dir: &Path, limits: &Limits) -> Result<Scenario, SweepError> {
    Ok(match base {
        "paper" => Scenario::paper(),
        "paper-auto" => Scenario::paper_auto(),
        path => Scenario::from_file_with(&dir.join(path), limits)?,
    })
}

/// The commented example `xcheck sweep --example` prints.
pub const EXAMPLE: &str = include_str!("example.toml");

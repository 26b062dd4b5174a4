//! The scenario file of model.md §9: serde types, the built-in paper scenario, validation.
//!
//! Parsing rejects unknown and missing keys (serde `deny_unknown_fields`); [`Scenario::validate`]
//! rejects non-physical values. Every error names the key and the value.
//!
//! Longer than 500 lines on purpose: one documented type per table of the scenario file, so
//! that the file format (each key, its unit and default) reads in one place.
//!
//! ```
//! use space_robot::scenario::Scenario;
//! let s = Scenario::paper();
//! assert_eq!(s.links.length.len(), 6);
//! assert!(Scenario::from_toml_str(&s.to_toml_string()).is_ok());
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::math::Real;

/// The built-in paper scenario (model.md §9), as TOML text.
pub const PAPER_TOML: &str = include_str!("../../scenarios/paper.toml");

/// The paper scenario plus a stage whose schedule the planner picks (`schedule = "auto"`).
pub const PAPER_AUTO_TOML: &str = include_str!("../../scenarios/paper-auto.toml");

/// The paper-auto scenario with a third obstacle that crosses the arm (`xcheck scenario --moving`).
pub const PAPER_MOVING_TOML: &str = include_str!("../../scenarios/paper-moving.toml");

/// Distance (m) beyond which the reference path's start is refused as "far from the
/// initial tip": the controller would start with a large jump. The paper's is 0.4 mm.
pub const MAX_START_OFFSET: Real = 0.05;

/// A whole scenario: the robot, its controller, the reference, the obstacles, the stages.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Free text naming the scenario.
    pub name: String,
    /// Simulated time (s), a whole number of `sample_interval`s.
    pub duration: Real,
    /// Time between two CSV rows (s).
    pub sample_interval: Real,
    /// The free-floating base.
    pub base: BaseParams,
    /// The links, one entry per link in each list.
    pub links: LinkParams,
    /// PD servo of a locked joint.
    pub lock: LockGains,
    /// The tip PID.
    pub tip_pid: TipPid,
    /// The bond graph's soft pads at the joints.
    pub pads: PadParams,
    /// The reference tip path.
    pub trajectory: TrajectoryParams,
    /// Static obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleParams>,
    /// Reconfiguration stages: each is one run.
    pub stages: Vec<StageParams>,
}

/// The base (model.md §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseParams {
    /// kg; paper 200.
    pub mass: Real,
    /// Rotary inertia about the CM, kg m²; paper 40.
    pub inertia: Real,
    /// Collision rectangle (width, height), m; default 1 × 1.
    #[serde(deserialize_with = "exact::array")]
    pub size: [Real; 2],
    /// Initial CM, m.
    #[serde(deserialize_with = "exact::array")]
    pub position: [Real; 2],
    /// Initial angle φ, deg.
    pub angle: Real,
    /// Distance r from the CM to joint 1 along the base x axis, m; paper 0.5.
    pub joint1_offset: Real,
}

/// The links (model.md §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkParams {
    /// m, one per link; paper 0.5.
    pub length: Vec<Real>,
    /// kg, one per link; paper 1.
    pub mass: Vec<Real>,
    /// Rotary inertia about the link midpoint, kg m²; paper 0.5.
    pub inertia: Vec<Real>,
    /// Collision rectangle width, m; default 0.04.
    pub width: Real,
    /// Initial relative joint angles θ, deg.
    pub initial_angles: Vec<Real>,
    /// Viscous damping b at every joint, N m s/rad; default 0.
    pub joint_damping: Real,
}

/// Gains of the PD servo that holds a locked joint (model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LockGains {
    /// N m/rad; paper 5e4.
    pub kp: Real,
    /// N m s/rad; paper 5e4.
    pub kd: Real,
}

/// Gains of the tip PID (model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TipPid {
    /// N/m; paper 3000.
    pub kp: Real,
    /// N/(m s); paper 2500.
    pub ki: Real,
    /// N s/m; paper 2000.
    pub kd: Real,
}

/// The bond graph's soft pads (model.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PadParams {
    /// N/m; paper 5e4.
    pub stiffness: Real,
    /// N s/m; paper 1e4.
    pub damping: Real,
}

/// The reference path (model.md §3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryParams {
    /// Only `"bezier3"`.
    pub kind: String,
    /// Four control points, m.
    #[serde(deserialize_with = "exact::points")]
    pub control_points: Vec<[Real; 2]>,
    /// s; paper 60.
    pub travel_time: Real,
}

/// A static obstacle: a convex polygon with a barrier circle (model.md §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleParams {
    /// Unique name.
    pub name: String,
    /// m.
    #[serde(deserialize_with = "exact::array")]
    pub center: [Real; 2],
    /// Radius a of the pseudo-distance barrier, m.
    pub barrier_radius: Real,
    /// A regular polygon…
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<RegularPolygon>,
    /// …or explicit vertices relative to the centre, counter-clockwise, convex, m.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "some_points")]
    pub vertices: Option<Vec<[Real; 2]>>,
    /// How the centre moves; default none (static: `center` at every time). With a motion,
    /// `center` is the position at t = 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionParams>,
    /// Rotation rate of the shape about its centre, deg/s, counter-clockwise; default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_rate: Option<Real>,
}

/// How an obstacle's centre moves (model.md §5). Obstacles never act on the robot.
///
/// ```
/// let s = space_robot::Scenario::from_toml_str(space_robot::scenario::PAPER_MOVING_TOML).unwrap();
/// assert!(s.obstacles.iter().any(|o| o.motion.is_some()));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", try_from = "MotionTable")]
pub enum MotionParams {
    /// Constant velocity: c(t) = center + v t.
    Linear {
        /// m/s.
        velocity: [Real; 2],
    },
    /// A circle about `center` through the obstacle's `center`, one turn per `period`
    /// seconds, counter-clockwise (clockwise when `period` < 0).
    Orbit {
        /// Centre of the circle, m.
        center: [Real; 2],
        /// s per turn, ≠ 0; its sign is the direction.
        period: Real,
    },
    /// Piecewise linear through (0, `center`), (times\[k\], points\[k\]), held after the last.
    Waypoints {
        /// s, > 0 and strictly increasing.
        times: Vec<Real>,
        /// m, one per time.
        points: Vec<[Real; 2]>,
    },
}

/// The `motion` table as written: its kind and every field of any kind, so that a bad value
/// is named by its own key (`obstacles[i].motion.velocity`); [`MotionParams`] is made from
/// it, refusing a field its kind does not have and naming one it lacks.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table such as { kind = \"linear\", velocity = [vx, vy] }")]
struct MotionTable {
    kind: MotionKind,
    #[serde(default, deserialize_with = "exact::some_array")]
    velocity: Option<[Real; 2]>,
    #[serde(default, deserialize_with = "exact::some_array")]
    center: Option<[Real; 2]>,
    period: Option<Real>,
    times: Option<Vec<Real>>,
    #[serde(default, deserialize_with = "exact::some_points")]
    points: Option<Vec<[Real; 2]>>,
}

/// The `kind` of a `motion` table.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum MotionKind {
    Linear,
    Orbit,
    Waypoints,
}

impl TryFrom<MotionTable> for MotionParams {
    type Error = String;

    fn try_from(t: MotionTable) -> Result<Self, String> {
        let (name, own): (&str, &[&str]) = match t.kind {
            MotionKind::Linear => ("linear", &["velocity"]),
            MotionKind::Orbit => ("orbit", &["center", "period"]),
            MotionKind::Waypoints => ("waypoints", &["times", "points"]),
        };
        let given = [
            ("velocity", t.velocity.is_some()),
            ("center", t.center.is_some()),
            ("period", t.period.is_some()),
            ("times", t.times.is_some()),
            ("points", t.points.is_some()),
        ];
        if let Some((field, _)) = given.iter().find(|(f, set)| *set && !own.contains(f)) {
            return Err(format!("`{field}` is not a field of kind = \"{name}\" (its fields: {})", own.join(", ")));
        }
        let missing = |field: &str| format!("kind = \"{name}\" needs `{field}`");
        Ok(match t.kind {
            MotionKind::Linear => Self::Linear { velocity: t.velocity.ok_or_else(|| missing("velocity"))? },
            MotionKind::Orbit => {
                Self::Orbit { center: t.center.ok_or_else(|| missing("center"))?, period: t.period.ok_or_else(|| missing("period"))? }
            }
            MotionKind::Waypoints => {
                Self::Waypoints { times: t.times.ok_or_else(|| missing("times"))?, points: t.points.ok_or_else(|| missing("points"))? }
            }
        })
    }
}

/// A regular polygon centred on the obstacle's centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegularPolygon {
    /// Number of sides, ≥ 3.
    pub sides: usize,
    /// Side length, m.
    pub side: Real,
    /// Angle of the first vertex from +x, deg; default 0.
    #[serde(default)]
    pub rotation: Real,
}

/// One reconfiguration stage: a named schedule, given or planned.
///
/// In the file a stage is `{ name, schedule = [...] }` or `{ name, schedule = "auto",
/// strategy = {...} }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "StageFile", into = "StageFile")]
pub struct StageParams {
    /// Unique name, used by `--stage` and as the stage's output folder name.
    pub name: String,
    /// The switches, or how the planner picks them.
    pub schedule: StageSchedule,
}

/// A stage's schedule: given as (time, active pair) entries, or planned automatically.
#[derive(Debug, Clone, PartialEq)]
pub enum StageSchedule {
    /// Switches, the first at t = 0, times strictly increasing.
    Given(Vec<SwitchParams>),
    /// The planner picks the switches with this strategy (`schedule = "auto"`).
    Auto(StrategyParams),
}

impl StageParams {
    /// Whether the schedule is to be planned (`schedule = "auto"`).
    pub fn is_auto(&self) -> bool {
        matches!(self.schedule, StageSchedule::Auto(_))
    }

    /// The planning strategy of an automatic stage.
    pub fn strategy(&self) -> Option<&StrategyParams> {
        match &self.schedule {
            StageSchedule::Auto(s) => Some(s),
            StageSchedule::Given(_) => None,
        }
    }

    /// The stage's name as part of a file or folder name ([`crate::file_name_part`]).
    /// Validation refuses two stages with one folder.
    ///
    /// ```
    /// let mut s = space_robot::Scenario::paper().stages[0].clone();
    /// s.name = "x.y/z".into();
    /// assert_eq!(s.folder_name(), "x_y_z");
    /// ```
    pub fn folder_name(&self) -> String {
        crate::file_name_part(&self.name)
    }

    /// The switches of a stage with a given schedule.
    pub fn switches(&self) -> Option<&[SwitchParams]> {
        match &self.schedule {
            StageSchedule::Given(v) => Some(v),
            StageSchedule::Auto(_) => None,
        }
    }

    /// Every joint pair the stage can drive, each as (lower, higher), sorted and once: its
    /// schedule's pairs, or every pair of the `n` joints for an automatic stage.
    ///
    /// ```
    /// let s = space_robot::Scenario::paper();
    /// assert_eq!(s.stage("III").unwrap().pairs(6), vec![[1, 4], [1, 6], [4, 6]]);
    /// assert_eq!(space_robot::Scenario::paper_auto().stage("auto").unwrap().pairs(6).len(), 15);
    /// ```
    pub fn pairs(&self, n: usize) -> Vec<[usize; 2]> {
        let mut pairs: Vec<[usize; 2]> = match self.switches() {
            Some(sw) => sw.iter().map(|e| crate::control::sorted(e.active)).collect(),
            None => (1..=n).flat_map(|a| (a + 1..=n).map(move |b| [a, b])).collect(),
        };
        pairs.sort();
        pairs.dedup();
        pairs
    }
}

/// The stage as written in a file.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StageFile {
    name: String,
    #[serde(with = "schedule_or_auto")]
    schedule: Option<Vec<SwitchParams>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    strategy: Option<StrategyParams>,
}

impl TryFrom<StageFile> for StageParams {
    type Error = String;
    fn try_from(f: StageFile) -> Result<Self, String> {
        let schedule = match (f.schedule, f.strategy) {
            (Some(v), None) => StageSchedule::Given(v),
            (None, Some(s)) => StageSchedule::Auto(s),
            (None, None) => {
                return Err("schedule = \"auto\" needs a strategy table (strategy = { initial = [a, b], threshold = ... })".into());
            }
            (Some(_), Some(_)) => return Err("strategy = a table: only a stage with schedule = \"auto\" takes a strategy".into()),
        };
        Ok(Self { name: f.name, schedule })
    }
}

impl From<StageParams> for StageFile {
    fn from(s: StageParams) -> Self {
        match s.schedule {
            StageSchedule::Given(v) => Self { name: s.name, schedule: Some(v), strategy: None },
            StageSchedule::Auto(st) => Self { name: s.name, schedule: None, strategy: Some(st) },
        }
    }
}

/// Which points are watched for nearing an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Monitor {
    /// The closest point of each link's centreline (pseudo-distance along the arm).
    Arm,
    /// The joint points and the tip (the paper's choice).
    Joints,
}

/// How a candidate pair is ranked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Criterion {
    /// Largest least exact clearance over the look-ahead horizon; ties broken by smaller
    /// tracking error, then larger manipulability of the two-joint arm.
    Clearance,
    /// Smallest tracking error over the horizon; ties by clearance, then manipulability.
    Tracking,
    /// Largest manipulability; ties by clearance, then tracking error.
    Manipulability,
}

/// The automatic reconfiguration strategy (issue: the paper's strategy without hand-made
/// schedules). The planner simulates candidates ahead with the bond-graph model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategyParams {
    /// The active pair at t = 0.
    #[serde(deserialize_with = "exact::array")]
    pub initial: [usize; 2],
    /// δ, m²: when a point moved by the active pair has pseudo-distance below δ to an
    /// obstacle, the pair is reconsidered (its influencing joint gets locked).
    pub threshold: Real,
    /// Which points are monitored; default `"arm"`.
    #[serde(default = "default_monitor")]
    pub monitor: Monitor,
    /// Look-ahead of every candidate, s; default 3.
    #[serde(default = "default_horizon")]
    pub horizon: Real,
    /// Time between two evaluations of the criterion, s; a multiple of `sample_interval`;
    /// default 0.1.
    #[serde(default = "default_check_interval")]
    pub check_interval: Real,
    /// Ranking of the candidates; default `"clearance"`.
    #[serde(default = "default_criterion")]
    pub criterion: Criterion,
    /// A candidate must keep the tracking error below this over the horizon, m; default 1e-3.
    #[serde(default = "default_max_tracking_error")]
    pub max_tracking_error: Real,
    /// After a switch, the pair is kept at least this long unless its look-ahead collides
    /// or loses tracking (no switching back and forth on proximity alone), s; default 1.
    #[serde(default = "default_min_dwell")]
    pub min_dwell: Real,
}

fn some_points<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Vec<[Real; 2]>>, D::Error> {
    exact::points(d).map(Some)
}

fn default_min_dwell() -> Real {
    1.0
}

fn default_monitor() -> Monitor {
    Monitor::Arm
}
fn default_horizon() -> Real {
    3.0
}
fn default_check_interval() -> Real {
    0.1
}
fn default_criterion() -> Criterion {
    Criterion::Clearance
}
fn default_max_tracking_error() -> Real {
    1e-3
}

/// `schedule = [...]` or `schedule = "auto"` (`None` in memory).
mod schedule_or_auto {
    use super::SwitchParams;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<Vec<SwitchParams>>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            None => "auto".serialize(s),
            Some(v) => v.serialize(s),
        }
    }

    /// Reads the value first, so that an error in one entry names the entry and its key.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<SwitchParams>>, D::Error> {
        use serde::de::Error;
        match toml::Value::deserialize(d)? {
            toml::Value::String(w) if w == "auto" => Ok(None),
            toml::Value::Array(v) if v.is_empty() => Err(D::Error::custom("schedule = []: needs at least one entry, or \"auto\"")),
            toml::Value::Array(v) => v
                .into_iter()
                .enumerate()
                .map(|(k, entry)| {
                    serde_path_to_error::deserialize(entry).map_err(|e| {
                        let key = e.path().to_string();
                        let key = if key == "." { String::new() } else { format!(".{key}") };
                        D::Error::custom(format!("entry [{k}]{key}: {}", e.into_inner().message()))
                    })
                })
                .collect::<Result<Vec<SwitchParams>, _>>()
                .map(Some),
            other => Err(D::Error::custom(format!("schedule = {other}: expected \"auto\" or a list of {{ time = s, active = [a, b] }}"))),
        }
    }
}

/// Fixed-size arrays that refuse any other length (serde's own ignore extra elements).
mod exact {
    use serde::de::{Deserialize, Deserializer, Error};

    /// `[T; N]` from a list of exactly N entries.
    pub fn array<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(d: D) -> Result<[T; N], D::Error> {
        let v: Vec<T> = Vec::deserialize(d)?;
        let len = v.len();
        v.try_into().map_err(|_| D::Error::custom(format!("expected a list of exactly {N} entries, found {len}")))
    }

    /// [`array`] of a field that may be absent (with `#[serde(default)]`).
    pub fn some_array<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error> {
        array(d).map(Some)
    }

    /// [`points`] of a field that may be absent (with `#[serde(default)]`).
    pub fn some_points<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<[f64; 2]>>, D::Error> {
        points(d).map(Some)
    }

    /// A list of points `[[x, y], ...]`, each exactly two numbers.
    pub fn points<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
        let v: Vec<Vec<f64>> = Vec::deserialize(d)?;
        v.into_iter()
            .enumerate()
            .map(|(i, p)| {
                let len = p.len();
                p.try_into().map_err(|_| D::Error::custom(format!("point [{i}]: expected [x, y], exactly 2 numbers, found {len}")))
            })
            .collect()
    }
}

/// From `time` on, joints `active` (1-based) are driven and all others locked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwitchParams {
    /// s.
    pub time: Real,
    /// Two distinct joints in 1..n, either order.
    #[serde(deserialize_with = "exact::array")]
    pub active: [usize; 2],
}
impl Scenario {
    /// The scenario as TOML text that [`Scenario::from_toml_str`] reads back.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Number of links n.
    pub fn n_links(&self) -> usize {
        self.links.length.len()
    }

    /// Number of samples in a run, the row at t = 0 included.
    pub fn n_samples(&self) -> usize {
        (self.duration / self.sample_interval).round() as usize + 1
    }

    /// The stage of that name.
    pub fn stage(&self, name: &str) -> Result<&StageParams, ScenarioError> {
        self.stages.iter().find(|s| s.name == name).ok_or_else(|| ScenarioError::Invalid {
            key: "--stage".into(),
            // Quoted and escaped when it would not read as one plain word.
            value: if name.is_empty() || name.chars().any(|c| c.is_control() || c.is_whitespace()) {
                format!("{name:?}")
            } else {
                name.into()
            },
            reason: format!(
                "no such stage; the scenario has {}",
                self.stages.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
            ),
        })
    }
}

/// A small text file (a scenario, a column map): at most [`super::limits::MAX_FILE_BYTES`],
/// read without ever holding more, so that `/dev/zero` or a huge file is refused at once.
pub fn read_small_text(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let max = super::limits::MAX_FILE_BYTES;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err("is a directory".into());
    }
    let mut bytes = Vec::new();
    file.take(max + 1).read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    if bytes.len() as u64 > max {
        return Err(format!("larger than {max} bytes, the limit for this kind of file"));
    }
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text ({e})"))
}

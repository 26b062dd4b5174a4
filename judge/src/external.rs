//! An outside tool's run of one stage, judged like a model (`xcheck compare --with
//! NAME=FILE[@STAGE]`, Python's `compare(..., external=...)`).
//!
//! The file needs only the poses (`t, base_x, base_y, base_angle, q1 … qn`, any names and
//! units through [`ReadOptions`]); its own derived columns are ignored. Its samples need not
//! be ours: the run is brought onto the stage's sample times by the audit's own motion model
//! ([`audit::Coordinates::lerp_into`]: coordinates linear in time between the file's
//! samples, angle differences as the shorter turn), and every derived column is ours: tip
//! and pseudo-distances from the rigid kinematics, exact clearances from the shapes, the
//! reference from the shared path, the active pair from the stage's schedule. Momenta come
//! from the rate columns (`base_vx, base_vy, base_omega, dq1 … dqn`, docs/model.md §10.1)
//! at the file's own samples, through [`SystemMomentum::of_rigid_robot`]: each stage row
//! carries that of the file's nearest sample (an interpolated state has no momentum of its
//! own); without them conservation is not judged (never passed).
//!
//! The collision verdict is the file's own: [`ExternalRun::audit`] audits its rows as given,
//! at the file's sampling, as `xcheck audit` does (contacts between its samples, its coarse
//! spans). The resampled copy serves only the pair criteria and the plots.
//!
//! Certified: the audit of the file's own rows, and the resampled poses are the audit's
//! interpolation of the file's, so a run sampled at the stage's own times is taken as it
//! is. Not certified: anything the file's sampling does not resolve (the audit says so).

use std::path::Path;

use audit::{AuditError, AuditReport, AuditSettings, Coordinates, SampleSource};
use engine::simulator::{AgreementTolerances, Simulator};
use space_robot::control::Schedule;
use space_robot::math::{Real, Vec2};
use space_robot::robot::{Kinematics, SystemMomentum};
use space_robot::run::{Progress, RunOutput, RunStats, SimulationError};
use space_robot::scenario::StageParams;
use space_robot::trajectory::{ReadOptions, Row, Sample, SampleReader, Trajectory};
use space_robot::{Limits, Model, Scenario, TrajectoryError};

use crate::error::CompareError;

/// How far (s) the file's first and last samples may fall inside the stage's span and still
/// cover it: the stages' own time resolution.
const COVER_EPS: Real = 1e-9;

/// Rows of an outside run held in memory, per `--limit samples` (the stage's row budget):
/// a run at ten times the stage's rate fits.
const ROWS_PER_SAMPLE_BUDGET: usize = 10;

/// Largest [`ExternalRun::rate_mismatch`] of rates that agree with their poses: a smooth
/// motion sampled at 8 samples per period or finer, or an engine whose positions step by its
/// new rates (semi-implicit Euler: a mismatch of ½|a|Δt/|v|), stays well under it; all-zero
/// rates of a moving arm are at 1.
pub const RATE_TOLERANCE: Real = 0.05;

/// Added to the RMS of the poses' rates, m/s and rad/s: a run at rest compares its rates with
/// this instead of with zero.
const RATE_FLOOR: Real = 1e-9;

/// Longest name of an outside run: it names a file, which stays well within file-name
/// limits.
pub const MAX_NAME: usize = 64;

/// One outside run: its samples as read, for one stage.
#[derive(Debug, Clone)]
pub struct ExternalRun {
    /// Its name in the report (`NAME` of `--with`).
    pub name: String,
    /// The stage it is a run of.
    pub stage: String,
    /// Where it came from (the file, or `arrays`).
    pub source: String,
    t: Vec<Real>,
    /// Each sample's 1-based line in the file.
    lines: Vec<u64>,
    coordinates: Vec<Coordinates>,
    /// (Ẋ, Ẏ, φ̇, θ̇…) per sample, when the file has every rate column.
    velocity: Option<Vec<Vec<Real>>>,
}

impl ExternalRun {
    /// Reads `path` (the audit's column options in `opts`) as stage `stage` of `scenario`;
    /// `label` names it in messages and the report (default: the path).
    pub fn read(
        name: &str,
        stage: &str,
        path: &Path,
        label: Option<&str>,
        opts: &ReadOptions,
        scenario: &Scenario,
        limits: &Limits,
    ) -> Result<Self, CompareError> {
        let stdin = path.as_os_str() == "-";
        let source = label.map_or_else(|| if stdin { "standard input".into() } else { path.display().to_string() }, str::to_string);
        // An input that cannot be opened or read is the caller's to fix: bad input.
        let wrap = |error: TrajectoryError| match error {
            TrajectoryError::Io { message, .. } => CompareError::Mismatch { what: format!("--with {name}={source}"), reason: message },
            error => CompareError::External { name: name.into(), source_name: source.clone(), error },
        };
        let file: Box<dyn std::io::Read> = if stdin {
            Box::new(std::io::stdin().lock())
        } else {
            Box::new(std::fs::File::open(path).map_err(|e| wrap(TrajectoryError::Io { path: source.clone(), message: e.to_string() }))?)
        };
        let mut reader = SampleReader::with_source(file, &source, scenario.n_links(), scenario.obstacles.len(), opts).map_err(wrap)?;
        let most = limits.max_samples.saturating_mul(ROWS_PER_SAMPLE_BUDGET);
        let mut run = Self {
            name: name.into(),
            stage: stage.into(),
            source: source.clone(),
            t: Vec::new(),
            lines: Vec::new(),
            coordinates: Vec::new(),
            velocity: None,
        };
        while let Some(s) = reader.next_sample().map_err(wrap)? {
            if run.t.len() >= most {
                return Err(run.mismatch(format!("more than {most} rows (10 × --limit samples={})", limits.max_samples)));
            }
            run.push(s).map_err(wrap)?;
        }
        run.check_covers(scenario)?;
        Ok(run)
    }

    /// Appends one sample: times increase strictly, rates in every row or in none.
    fn push(&mut self, s: &Sample) -> Result<(), TrajectoryError> {
        if let Some(&previous) = self.t.last()
            && s.t <= previous
        {
            return Err(TrajectoryError::NotIncreasing { line: s.line, t: s.t, previous });
        }
        match (&mut self.velocity, &s.velocity) {
            (Some(v), Some(r)) => v.push(r.clone()),
            (None, Some(r)) if self.t.is_empty() => self.velocity = Some(vec![r.clone()]),
            (None, None) => {}
            _ => return Err(TrajectoryError::Malformed { line: s.line, reason: "rate columns in some rows only".into() }),
        }
        self.t.push(s.t);
        self.lines.push(s.line);
        self.coordinates.push(Coordinates { base: s.base, phi: s.phi, q: s.q.clone() });
        Ok(())
    }

    fn mismatch(&self, reason: String) -> CompareError {
        CompareError::Mismatch { what: format!("--with {}={}", self.name, self.source), reason }
    }

    /// Refuses a run that does not span the stage, naming what it covers.
    fn check_covers(&self, scenario: &Scenario) -> Result<(), CompareError> {
        let (Some(&first), Some(&last)) = (self.t.first(), self.t.last()) else {
            return Err(self.mismatch("no samples".into()));
        };
        if self.t.len() < 2 {
            return Err(self.mismatch(format!("one sample only (t = {first} s): at least two are needed")));
        }
        if first > COVER_EPS || last < scenario.duration - COVER_EPS {
            return Err(self.mismatch(format!(
                "covers t = {first} … {last} s; stage {} runs 0 … {} s (the scenario's duration)",
                self.stage, scenario.duration
            )));
        }
        Ok(())
    }

    /// Whether the file carries the rates, so that momentum is judged.
    pub fn has_velocity(&self) -> bool {
        self.velocity.is_some()
    }

    /// How far the file's rates are from its poses: per group (the base's position, the
    /// angles), the RMS over the file's intervals of Δc/Δt − (ċ_a + ċ_b)/2 against the RMS of
    /// Δc/Δt (angle differences as the shorter turn); the worse group's ratio and the start of
    /// its worst interval. `None` without rate columns or with fewer than two samples.
    pub fn rate_mismatch(&self) -> Option<(Real, Real)> {
        let v = self.velocity.as_ref().filter(|_| self.t.len() >= 2)?;
        let (mut miss, mut size, mut worst): ([Real; 2], [Real; 2], [(Real, Real); 2]) = ([0.0; 2], [0.0; 2], [(0.0, 0.0); 2]);
        for i in 1..self.t.len() {
            let (a, b, dt) = (&self.coordinates[i - 1], &self.coordinates[i], self.t[i] - self.t[i - 1]);
            // Coordinate k's change over the interval: base x, y, then the angles' shorter turns.
            let diff = |k: usize| match k {
                0 => b.base.x - a.base.x,
                1 => b.base.y - a.base.y,
                2 => audit::wrap(b.phi - a.phi),
                j => audit::wrap(b.q[j - 3] - a.q[j - 3]),
            };
            for k in 0..a.q.len() + 3 {
                let g = usize::from(k >= 2);
                let (pose_rate, mean) = (diff(k) / dt, 0.5 * (v[i - 1][k] + v[i][k]));
                let e = (pose_rate - mean).powi(2);
                (miss[g], size[g]) = (miss[g] + e, size[g] + pose_rate * pose_rate);
                if e > worst[g].0 {
                    worst[g] = (e, self.t[i - 1]);
                }
            }
        }
        let ratio = |g: usize| miss[g].sqrt() / (size[g].sqrt() + RATE_FLOOR);
        let g = if ratio(0) >= ratio(1) { 0 } else { 1 };
        Some((ratio(g), worst[g].1))
    }

    /// The exact collision audit of the file's own rows (its poses, at its own times), the
    /// audit `xcheck audit` makes of the file: the run's collision verdict.
    pub fn audit(&self, model: &Model, settings: &AuditSettings) -> Result<AuditReport, AuditError> {
        let obstacles = vec![Default::default(); model.obstacles.len()];
        let mut rows = OwnRows { run: self, next: 0, sample: Sample { obstacles, ..Sample::default() } };
        audit::audit_samples(model, &mut rows, settings)
    }

    /// The run on the stage's sample times, every derived column ours.
    pub fn resample(&self, scenario: &Scenario, stage: &StageParams) -> Trajectory {
        let model = Model::new(scenario);
        let switches = Schedule::from_stage(stage).map(|s| s.switches).unwrap_or_default();
        let mut kin = Kinematics::new(model.robot.n);
        let mut at = Coordinates::zeros(model.robot.n);
        let momenta = self.momenta(&model, &mut kin);
        let (mut i, dt) = (0, scenario.sample_interval);
        let mut rows = Vec::new();
        for tau in (0..).map(|k| k as Real * dt).take_while(|&t| t <= scenario.duration + COVER_EPS) {
            while i + 2 < self.t.len() && self.t[i + 1] <= tau {
                i += 1;
            }
            let j = (i + 1).min(self.t.len() - 1);
            let span = self.t[j] - self.t[i];
            let s = if span > 0.0 { ((tau - self.t[i]) / span).clamp(0.0, 1.0) } else { 0.0 };
            self.coordinates[i].lerp_into(&self.coordinates[j], s, &mut at);
            kin.update(&model.robot, at.base, at.phi, &at.q);
            let momentum = momenta.as_ref().map(|m| m[if s < 0.5 { i } else { j }]);
            rows.push(Row {
                t: tau,
                base: at.base,
                phi: at.phi,
                q: at.q.clone(),
                tip: kin.tip(),
                reference: model.controller.reference.position(tau),
                obstacles: model.obstacle_columns(&kin, tau),
                active: active_at(&switches, tau),
                momentum: momentum.map(|m| m.linear),
                angular_momentum: momentum.map(|m| m.angular),
                extra: Vec::new(),
            });
        }
        Trajectory { rows, extra_columns: Vec::new() }
    }

    /// The momenta at the file's own samples, from their poses and rates (an interpolated
    /// state would mix two samples' positions and rates, which no motion has).
    fn momenta(&self, model: &Model, kin: &mut Kinematics) -> Option<Vec<SystemMomentum>> {
        let v = self.velocity.as_ref()?;
        let each = self.coordinates.iter().zip(v).map(|(c, r)| {
            kin.update(&model.robot, c.base, c.phi, &c.q);
            SystemMomentum::of_rigid_robot(&model.robot, kin, Vec2::new(r[0], r[1]), r[2], &r[3..])
        });
        Some(each.collect())
    }
}

/// The file's own rows as the audit's samples: poses only (its derived columns are not the
/// verdict's), each with its line in the file.
struct OwnRows<'a> {
    run: &'a ExternalRun,
    next: usize,
    sample: Sample,
}

impl SampleSource for OwnRows<'_> {
    fn next_sample(&mut self) -> Result<Option<&Sample>, TrajectoryError> {
        let (i, run) = (self.next, self.run);
        let (Some(&t), Some(c)) = (run.t.get(i), run.coordinates.get(i)) else { return Ok(None) };
        self.next += 1;
        let s = &mut self.sample;
        s.line = run.lines[i];
        s.t = t;
        s.base = c.base;
        s.phi = c.phi;
        s.q.clone_from(&c.q);
        Ok(Some(&self.sample))
    }
}

/// One outside run asked for: `--with NAME=FILE[@STAGE]`, or Python's `external=`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalSpec {
    /// Its name in the report.
    pub name: String,
    /// The trajectory file.
    pub file: std::path::PathBuf,
    /// Its stage; `None`: the only stage compared.
    pub stage: Option<String>,
    /// What it is called in messages and the report instead of the file's path (Python's
    /// arrays go through a temporary file).
    pub label: Option<String>,
}

/// Reads every outside run of `specs` as a run of its stage of `scenario` (one of
/// `compared`). A name may be none of `taken` (the models') nor another run's of its stage.
pub fn read_external(
    specs: &[ExternalSpec],
    scenario: &Scenario,
    compared: &[String],
    taken: &[String],
    opts: &ReadOptions,
    limits: &Limits,
) -> Result<Vec<std::sync::Arc<ExternalRun>>, CompareError> {
    let mut out = Vec::new();
    for (i, w) in specs.iter().enumerate() {
        let shown = w.label.clone().unwrap_or_else(|| w.file.display().to_string());
        let bad = |reason: String| CompareError::Mismatch { what: format!("--with {}={shown}", w.name), reason };
        if w.name.is_empty() || w.name.len() > MAX_NAME || !w.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
            return Err(bad(format!("the name must be 1 to {MAX_NAME} letters, digits, - or _ (it names the run's CSV)")));
        }
        let stage = match (&w.stage, compared) {
            (Some(st), _) if compared.contains(st) => st.clone(),
            (Some(st), _) => return Err(bad(format!("stage {st} is not compared (compared: {})", compared.join(", ")))),
            (None, [one]) => one.clone(),
            (None, _) => return Err(bad(format!("{} stages are compared ({}): add @STAGE", compared.len(), compared.join(", ")))),
        };
        if taken.contains(&w.name) || out[..i].iter().any(|o: &std::sync::Arc<ExternalRun>| o.name == w.name && o.stage == stage) {
            return Err(bad(format!("the name {} is taken on stage {stage} (a model's, or another run's)", w.name)));
        }
        if w.file.as_os_str() == "-" && specs[..i].iter().any(|o| o.file.as_os_str() == "-") {
            return Err(bad("standard input is read by another --with already".into()));
        }
        if w.file.is_dir() {
            return Err(bad("is a directory, not a trajectory CSV".into()));
        }
        out.push(std::sync::Arc::new(ExternalRun::read(&w.name, &stage, &w.file, w.label.as_deref(), opts, scenario, limits)?));
    }
    Ok(out)
}

/// The pair driven at `t`: the last switch at or before it.
fn active_at(switches: &[(Real, [usize; 2])], t: Real) -> [usize; 2] {
    switches.iter().rev().find(|(at, _)| *at <= t + COVER_EPS).or(switches.first()).map_or([0, 1], |(_, p)| *p)
}

impl Simulator for ExternalRun {
    fn id(&self) -> String {
        self.name.clone()
    }
    fn method(&self) -> String {
        format!("outside run, {} ({} samples)", self.source, self.t.len())
    }
    /// An outside engine at its own fixed step is held as Rapier is: 1 mm at the tip, 0.1°
    /// per joint, momenta to 1e-3.
    fn tolerances(&self) -> AgreementTolerances {
        AgreementTolerances { momentum: 1e-3, angular_momentum: 1e-3, ..AgreementTolerances::default() }
    }
    fn run(&self, scenario: &Scenario, stage: &StageParams, progress: &dyn Progress) -> Result<RunOutput, SimulationError> {
        let start = std::time::Instant::now();
        let trajectory = self.resample(scenario, stage);
        progress.advance(scenario.duration);
        let stats = RunStats { wall_time: start.elapsed().as_secs_f64(), ..RunStats::default() };
        Ok(RunOutput { trajectory, stats, method: self.method() })
    }
}

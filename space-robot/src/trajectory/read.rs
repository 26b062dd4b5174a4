//! Reading trajectories, ours or any other tool's, one sample at a time.
//!
//! Only `t, base_x, base_y, base_angle, q1 … qn` are required (s, m, rad, relative joint
//! angles). Our derived columns (`tip_x, tip_y, ref_x, ref_y`, per obstacle k `pseudo_k,
//! pseudo_arm_k, clearance_k`) are read when present so that the audit can check them, and
//! so are the rates [`VELOCITY_COLUMNS`] (`base_vx, base_vy, base_omega, dq1 … dqn`: the base
//! CM's velocity in world axes, m/s, its rate and the joint rates, rad/s), all or none, from
//! which the judge computes an outside run's momenta; every other column is ignored. [`ReadOptions`] maps other names onto ours and converts
//! degrees and absolute link angles. Fields may be quoted; a UTF-8 byte-order mark and CRLF
//! line ends are accepted. Every error names the 1-based line in the file (the header is
//! line 1) and the column.
//!
//! ```
//! use space_robot::trajectory::{ReadOptions, SampleReader};
//! let csv = "time,x,y,phi,a,b\n0,0,0,0,10,20\n0.1,0,0,0,10,21\n";
//! let mut opts = ReadOptions { degrees: true, ..ReadOptions::default() };
//! for pair in ["t=time", "base_x=x", "base_y=y", "base_angle=phi", "q1=a", "q2=b"] {
//!     opts.add_column_arg(pair).unwrap();
//! }
//! let mut r = SampleReader::new(csv.as_bytes(), 2, 0, &opts).unwrap();
//! let s = r.next_sample().unwrap().unwrap();
//! assert_eq!((s.line, s.q[1]), (2, 20f64.to_radians()));
//! ```

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use super::write::{ObstacleColumns, Row, Trajectory};
use crate::error::TrajectoryError;
use crate::math::{Real, Vec2};

/// Largest |base_x|, |base_y| accepted, m. At 1e6 m an f64 still resolves 1.2e-10 m, so
/// clearances computed there keep sub-µm precision.
pub const POSITION_LIMIT: Real = 1e6;
/// Largest |base_angle|, |q_i| accepted (after conversion to radians), rad. At 1e6 rad the
/// angle's own resolution is 1.2e-10 rad, i.e. < 1e-9 m at the tip of a 3 m arm; beyond
/// ~1e15 rad sin and cos carry no information at all.
pub const ANGLE_LIMIT: Real = 1e6;
/// Largest |t| accepted, s. At 1e9 s an f64 resolves 1.2e-7 s, below any sample interval
/// the audit is meant for (≥ 1e-5 s).
pub const TIME_LIMIT: Real = 1e9;

/// How to read a file written by another tool. The default reads our own CSV.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Our column name → the file's column name (default: empty, every column by our name).
    pub columns: BTreeMap<String, String>,
    /// `base_angle` and `q1 … qn` are in degrees (default false: radians).
    pub degrees: bool,
    /// `q1 … qn` are absolute link angles ψ_i = φ + θ_1 + … + θ_i (default false: the
    /// relative joint angles θ_i).
    pub absolute_angles: bool,
}

impl ReadOptions {
    /// An angle as given (`base_angle`, `q_i`) in radians: converted from degrees when
    /// [`Self::degrees`] is set. Every reader of poses (a CSV here, arrays in the Python
    /// package) converts through it and [`Self::relative`].
    #[inline]
    pub fn radians(&self, v: Real) -> Real {
        if self.degrees { v.to_radians() } else { v }
    }

    /// The relative joint angle θ_j from the given angle `v` of joint j and `prev`, the given
    /// angle before it (φ for q1), both in radians: `v` itself, or with
    /// [`Self::absolute_angles`] ψ_j − ψ_{j−1} wrapped to (−π, π].
    #[inline]
    pub fn relative(&self, v: Real, prev: Real) -> Real {
        if self.absolute_angles { wrap_angle(v - prev) } else { v }
    }

    /// Adds one `ours=theirs` pair, as given to `--column`.
    pub fn add_column_arg(&mut self, arg: &str) -> Result<(), TrajectoryError> {
        let bad = || TrajectoryError::ColumnMap { key: arg.to_string(), reason: "expected OURS=THEIRS, e.g. q1=theta1".into() };
        let (ours, theirs) = arg.split_once('=').ok_or_else(bad)?;
        let (ours, theirs) = (ours.trim(), theirs.trim());
        if ours.is_empty() || theirs.is_empty() {
            return Err(bad());
        }
        self.columns.insert(ours.to_string(), theirs.to_string());
        Ok(())
    }

    /// Adds the pairs of a TOML mapping file: one `ours = "theirs"` per line, e.g.
    /// `q1 = "theta1"`.
    pub fn add_columns_toml(&mut self, text: &str) -> Result<(), TrajectoryError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| TrajectoryError::ColumnMap {
            key: "(file)".into(),
            reason: e.message().to_string() + &e.span().map_or(String::new(), |s| format!(" (at byte {})", s.start)),
        })?;
        for (ours, theirs) in table {
            let theirs = theirs.as_str().ok_or_else(|| TrajectoryError::ColumnMap {
                key: ours.clone(),
                reason: format!("expected a column name in quotes, found {theirs}"),
            })?;
            self.columns.insert(ours, theirs.to_string());
        }
        Ok(())
    }
}

/// The names of the optional rate columns of an `n`-link robot, in [`Sample::velocity`]'s
/// order.
pub fn velocity_columns(n: usize) -> Vec<String> {
    let mut v: Vec<String> = VELOCITY_COLUMNS.map(String::from).to_vec();
    v.extend((1..=n).map(|i| format!("dq{i}")));
    v
}

/// The base's rate columns; the joints' follow as `dq1 … dqn`.
pub const VELOCITY_COLUMNS: [&str; 3] = ["base_vx", "base_vy", "base_omega"];

/// Our derived per-obstacle columns, when the file has them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OptionalObstacleColumns {
    /// `pseudo_k`, m².
    pub pseudo: Option<Real>,
    /// `pseudo_arm_k`, m².
    pub pseudo_arm: Option<Real>,
    /// `clearance_k`, m.
    pub clearance: Option<Real>,
}

/// One sample as read: the pose, and whichever derived columns the file has.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sample {
    /// 1-based line of the row in its file (header = line 1); for rows held in memory the
    /// line they have in their CSV, index + 2.
    pub line: u64,
    /// s.
    pub t: Real,
    /// Base CM, m.
    pub base: Vec2,
    /// Base angle φ, rad.
    pub phi: Real,
    /// Relative joint angles θ, rad.
    pub q: Vec<Real>,
    /// `tip_x, tip_y`, m.
    pub tip: Option<Vec2>,
    /// `ref_x, ref_y`, m.
    pub reference: Option<Vec2>,
    /// Per obstacle.
    pub obstacles: Vec<OptionalObstacleColumns>,
    /// The rates (Ẋ, Ẏ, φ̇, θ̇₁ … θ̇ₙ), m/s and rad/s, the base CM's velocity in world axes,
    /// relative joint rates, when the file has every [`velocity_columns`] column.
    pub velocity: Option<Vec<Real>>,
}

impl Sample {
    /// Overwrites `self` with row `i`, reusing its buffers.
    pub fn set_from_row(&mut self, i: usize, r: &Row) {
        self.line = i as u64 + 2;
        self.t = r.t;
        self.base = r.base;
        self.phi = r.phi;
        self.q.clear();
        self.q.extend_from_slice(&r.q);
        self.tip = Some(r.tip);
        self.reference = Some(r.reference);
        self.obstacles.clear();
        self.obstacles.extend(r.obstacles.iter().map(|o| OptionalObstacleColumns {
            pseudo: Some(o.pseudo),
            pseudo_arm: Some(o.pseudo_arm),
            clearance: Some(o.clearance),
        }));
        self.velocity = None;
    }
}

/// Longest line of a trajectory file, bytes: a row of 128 joints in full precision is
/// about 10 kB, so a longer line is not a trajectory (and `/dev/zero` is one endless line).
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// A reader that fails once a line grows past [`MAX_LINE_BYTES`], so one record never
/// holds more memory than that.
pub struct LineCapped<R> {
    inner: R,
    since_newline: usize,
}

impl<R> LineCapped<R> {
    /// Wraps `inner`.
    pub fn new(inner: R) -> Self {
        Self { inner, since_newline: 0 }
    }

    /// Accounts for `chunk` just read: only its first and last newline matter, since every
    /// line between them lies inside the chunk (a chunk longer than the cap is scanned in
    /// full). Fails once a line passes [`MAX_LINE_BYTES`].
    fn account(&mut self, chunk: &[u8]) -> std::io::Result<()> {
        let too_long = || {
            std::io::Error::new(std::io::ErrorKind::InvalidData, format!("a line longer than {MAX_LINE_BYTES} bytes: not a trajectory CSV"))
        };
        if chunk.len() > MAX_LINE_BYTES {
            for &b in chunk {
                self.since_newline = if b == b'\n' { 0 } else { self.since_newline + 1 };
                if self.since_newline > MAX_LINE_BYTES {
                    return Err(too_long());
                }
            }
            return Ok(());
        }
        match chunk.iter().position(|&b| b == b'\n') {
            None => self.since_newline += chunk.len(),
            Some(first) => {
                if self.since_newline + first > MAX_LINE_BYTES {
                    return Err(too_long());
                }
                let last = chunk.iter().rposition(|&b| b == b'\n').unwrap_or(first);
                self.since_newline = chunk.len() - 1 - last;
            }
        }
        if self.since_newline > MAX_LINE_BYTES { Err(too_long()) } else { Ok(()) }
    }
}

impl<R: Read> Read for LineCapped<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.account(&buf[..n])?;
        Ok(n)
    }
}

/// Reads samples one at a time; holds one record, never the whole file.
pub struct SampleReader<R: Read> {
    csv: csv::Reader<LineCapped<R>>,
    record: csv::ByteRecord,
    layout: Layout,
    opts: ReadOptions,
    n: usize,
    sample: Sample,
    /// The path, or `standard input`, for I/O errors.
    source: String,
}

impl<R: Read> std::fmt::Debug for SampleReader<R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SampleReader").field("columns", &self.layout.names).field("n", &self.n).finish()
    }
}

/// The error of a csv-crate failure.
fn csv_error(e: csv::Error, source: &str) -> TrajectoryError {
    let line = e.position().map_or(0, |p| p.line());
    match e.into_kind() {
        // Our own line cap (`LineCapped`) reports InvalidData: the file's fault, not the machine's.
        csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::InvalidData => {
            TrajectoryError::Malformed { line, reason: io.to_string() }
        }
        csv::ErrorKind::Io(io) => TrajectoryError::Io { path: source.to_string(), message: io.to_string() },
        csv::ErrorKind::UnequalLengths { expected_len, len, pos } => TrajectoryError::Malformed {
            line: pos.map_or(line, |p| p.line()),
            reason: format!("{len} fields, the header has {expected_len}"),
        },
        kind => TrajectoryError::Malformed { line, reason: format!("{kind:?}") },
    }
}

impl<R: Read> SampleReader<R> {
    /// Reads the header of a trajectory for `n` links and `n_obstacles` obstacles.
    pub fn new(reader: R, n: usize, n_obstacles: usize, opts: &ReadOptions) -> Result<Self, TrajectoryError> {
        Self::with_source(reader, "(input)", n, n_obstacles, opts)
    }

    /// [`SampleReader::new`], naming the source (a path, or `standard input`) in I/O errors.
    pub fn with_source(reader: R, source: &str, n: usize, n_obstacles: usize, opts: &ReadOptions) -> Result<Self, TrajectoryError> {
        // Lines end at '\n' (a CR before it is trimmed as whitespace): the csv crate's CRLF
        // mode reports record lines one short. Fields are trimmed where they are read: the
        // csv crate's own trimming copies every record.
        let mut csv = csv::ReaderBuilder::new()
            .trim(csv::Trim::None)
            .terminator(csv::Terminator::Any(b'\n'))
            .flexible(true)
            .has_headers(true)
            .from_reader(LineCapped::new(reader));
        let head = csv.byte_headers().map_err(|e| csv_error(e, source))?.clone();
        let names = header_names(&head)?;
        if names.iter().all(|h| h.is_empty()) {
            return Err(TrajectoryError::Empty);
        }
        let layout = Layout::of(names, opts, n, n_obstacles)?;
        let sample = Sample { q: vec![0.0; n], obstacles: vec![OptionalObstacleColumns::default(); n_obstacles], ..Sample::default() };
        Ok(Self { csv, record: csv::ByteRecord::new(), layout, opts: opts.clone(), n, sample, source: source.to_string() })
    }

    /// The next sample, or `None` at the end of the file.
    pub fn next_sample(&mut self) -> Result<Option<&Sample>, TrajectoryError> {
        let Some(line) = self.next_record()? else { return Ok(None) };
        let (l, s) = (&self.layout, &mut self.sample);
        let f = Fields { record: &self.record, names: &l.names, opts: &self.opts, line };
        s.line = line;
        f.pose(l, self.n, s)?;
        f.derived(l, s)?;
        if let Some(idx) = &l.velocity {
            f.velocity(idx, s.velocity.get_or_insert_with(Vec::new))?;
        }
        Ok(Some(&self.sample))
    }

    /// Reads the next record of the header's length into `self.record`, skipping blank
    /// lines; its line, or `None` at the end of the file.
    fn next_record(&mut self) -> Result<Option<u64>, TrajectoryError> {
        loop {
            if !self.csv.read_byte_record(&mut self.record).map_err(|e| csv_error(e, &self.source))? {
                return Ok(None);
            }
            let line = self.record.position().map_or(0, |p| p.line());
            match self.record.len() {
                n if n == self.layout.names.len() => return Ok(Some(line)),
                1 if self.record[0].trim_ascii().is_empty() => continue, // a blank line (or "\r")
                n => {
                    let reason = format!("{n} fields, the header has {}", self.layout.names.len());
                    return Err(TrajectoryError::Malformed { line, reason });
                }
            }
        }
    }
}

/// One record's fields, read as numbers within their limits.
struct Fields<'a> {
    record: &'a csv::ByteRecord,
    names: &'a [String],
    opts: &'a ReadOptions,
    line: u64,
}

impl Fields<'_> {
    /// Field `i` within `limit`, in `unit`.
    fn within(&self, i: usize, limit: Real, unit: &str) -> Result<Real, TrajectoryError> {
        limited(field(self.record, self.names, i, self.line)?, limit, unit, &self.names[i], self.line)
    }

    /// Field `i` as an angle, rad, within [`ANGLE_LIMIT`].
    fn angle(&self, i: usize) -> Result<Real, TrajectoryError> {
        let v = self.opts.radians(field(self.record, self.names, i, self.line)?);
        limited(v, ANGLE_LIMIT, "rad", &self.names[i], self.line)
    }

    /// Reads `t`, the base's pose and the relative joint angles into `s`.
    fn pose(&self, l: &Layout, n: usize, s: &mut Sample) -> Result<(), TrajectoryError> {
        s.t = self.within(l.pose[0], TIME_LIMIT, "s")?;
        s.base = Vec2::new(self.within(l.pose[1], POSITION_LIMIT, "m")?, self.within(l.pose[2], POSITION_LIMIT, "m")?);
        s.phi = self.angle(l.pose[3])?;
        let mut prev = s.phi;
        for j in 0..n {
            let v = self.angle(l.pose[4 + j])?;
            s.q[j] = self.opts.relative(v, prev);
            prev = v;
        }
        Ok(())
    }

    /// Reads the derived columns the file has into `s`: lengths within the position limit,
    /// pseudo-distances (m²) within its square.
    fn derived(&self, l: &Layout, s: &mut Sample) -> Result<(), TrajectoryError> {
        let m = |i: usize| self.within(i, POSITION_LIMIT, "m");
        let m2 = |i: usize| self.within(i, POSITION_LIMIT * POSITION_LIMIT, "m²");
        let opt_pair = |p: Option<[usize; 2]>| p.map(|[x, y]| Ok::<_, TrajectoryError>(Vec2::new(m(x)?, m(y)?))).transpose();
        s.tip = opt_pair(l.tip)?;
        s.reference = opt_pair(l.reference)?;
        for (o, idx) in s.obstacles.iter_mut().zip(&l.obstacles) {
            o.pseudo = idx[0].map(m2).transpose()?;
            o.pseudo_arm = idx[1].map(m2).transpose()?;
            o.clearance = idx[2].map(m).transpose()?;
        }
        Ok(())
    }

    /// Reads the rate columns `idx` into `v`, as relative joint rates in rad/s.
    fn velocity(&self, idx: &[usize], v: &mut Vec<Real>) -> Result<(), TrajectoryError> {
        v.clear();
        for (k, &i) in idx.iter().enumerate() {
            let rate = self.within(i, RATE_LIMIT, if k < 2 { "m/s" } else { "rad/s" })?;
            v.push(if k < 2 { rate } else { self.opts.radians(rate) });
        }
        if self.opts.absolute_angles {
            // ψ̇_j − ψ̇_{j−1}, from the last joint back to the first (ψ̇_0 = φ̇).
            for j in (3..v.len()).rev() {
                v[j] -= v[j - 1];
            }
        }
        Ok(())
    }
}

/// Largest |rate| accepted in a velocity column, m/s or rad/s (after conversion): far past
/// any motion of an arm (the models' blow-up bound is 1e3).
pub const RATE_LIMIT: Real = 1e6;

/// Angle wrapped to (−π, π].
fn wrap_angle(a: Real) -> Real {
    let tau = std::f64::consts::TAU;
    let w = a - tau * (a / tau).round();
    if w <= -std::f64::consts::PI { w + tau } else { w }
}

/// Field `i` as a finite number.
fn field(record: &csv::ByteRecord, names: &[String], i: usize, line: u64) -> Result<Real, TrajectoryError> {
    let bad = |value: String| TrajectoryError::BadValue { line, column: names[i].clone(), value };
    let raw = record.get(i).ok_or_else(|| bad(String::new()))?.trim_ascii();
    let text = std::str::from_utf8(raw).map_err(|_| bad(String::from_utf8_lossy(raw).into_owned()))?;
    match text.parse::<Real>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(bad(text.to_string())),
    }
}

/// `v` if |v| ≤ `limit`.
fn limited(v: Real, limit: Real, unit: &str, column: &str, line: u64) -> Result<Real, TrajectoryError> {
    if v.abs() <= limit {
        Ok(v)
    } else {
        Err(TrajectoryError::OutOfRange { line, column: column.to_string(), value: v, limit: format!("{limit:e} {unit}") })
    }
}

#[path = "read_layout.rs"]
mod layout;
use layout::{Layout, header_names};

#[path = "read_ours.rs"]
mod ours;

#[cfg(test)]
#[path = "read_tests.rs"]
mod tests;

//! Errors of the shared crate, as `thiserror` enums with fields.

/// What is wrong with a scenario: always names the key (or file position) and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// Not TOML, or not of the scenario's shape (unknown, missing or mistyped key).
    #[error("{}{}{message}", location_prefix(.location), key_prefix(.key))]
    Parse {
        /// Dotted path of the offending key (e.g. `base.size[2]`); empty when unknown.
        key: String,
        /// The parser's message.
        message: String,
        /// 1-based line and column of the offending text.
        location: Option<(usize, usize)>,
    },
    /// A value that parses but makes no physical sense.
    #[error("{key} = {value}: {reason}")]
    Invalid {
        /// Dotted key, e.g. `links.mass[2]` or `stages[1].schedule[0].active`.
        key: String,
        /// The offending value as written.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// A size the file allows (under a raised `--limit`) that the system cannot allocate: a
    /// runtime failure, not bad input ([`ScenarioError::is_out_of_memory`]).
    #[error(transparent)]
    OutOfMemory(#[from] crate::memory::OutOfMemory),
    /// Any of the above, in a named file.
    #[error("{path}: {inner}")]
    InFile {
        /// The file.
        path: String,
        /// What is wrong in it.
        inner: Box<ScenarioError>,
    },
}

/// Longest value an error line shows, characters.
pub const MAX_VALUE_CHARS: usize = 80;

/// `text` (a value as written) cut to its first [`MAX_VALUE_CHARS`] characters, with how
/// many elements a list has (or how long the text is) when it is cut.
///
/// ```
/// let long = format!("{:?}", vec![1.0; 100_000]);
/// let s = space_robot::error::short_value(&long);
/// assert!(s.len() < 120 && s.ends_with("… (100000 elements)"), "{s}");
/// assert_eq!(space_robot::error::short_value("[1.0, 2.0]"), "[1.0, 2.0]");
/// ```
pub fn short_value(text: &str) -> String {
    if text.chars().count() <= MAX_VALUE_CHARS {
        return text.to_string();
    }
    let head: String = text.chars().take(MAX_VALUE_CHARS).collect();
    let (mut depth, mut quoted, mut escaped, mut commas) = (0i32, false, false, 0usize);
    for c in text.chars() {
        match c {
            _ if escaped => escaped = false,
            '\\' if quoted => escaped = true,
            '"' => quoted = !quoted,
            '[' | '(' | '{' if !quoted => depth += 1,
            ']' | ')' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 1 => commas += 1,
            _ => {}
        }
    }
    if text.starts_with('[') {
        format!("{head}… ({} elements)", commas + 1)
    } else {
        format!("{head}… ({} characters)", text.chars().count())
    }
}

/// An error and its causes in one line, as the command line prints them (`anyhow`'s `{:#}`:
/// each cause after a `: `): a campaign's records and Python's exceptions say the same.
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cause = c.source();
    }
    s
}

/// A number as an error line shows it: in plain decimals when that is short and not longer
/// than the scientific form, else scientific, to five significant digits at most
/// (`0.003`, `2000`, `1e9`, `2.3817e-12`).
///
/// ```
/// use space_robot::error::short_number;
/// assert_eq!(short_number(0.003), "0.003");
/// assert_eq!(short_number(2000.0), "2000");
/// assert_eq!(short_number(1e9), "1e9");
/// assert_eq!(short_number(1e300), "1e300");
/// assert_eq!(short_number(0.0000000000023816581915951365), "2.3817e-12");
/// assert_eq!(short_number(f64::INFINITY), "inf");
/// ```
pub fn short_number(x: f64) -> String {
    let plain = x.to_string();
    let sci = format!("{x:e}");
    if plain.len() <= 6 || plain.len() <= sci.len() {
        return plain;
    }
    if sci.len() <= 12 {
        return sci;
    }
    let s = format!("{x:.4e}");
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    format!("{}e{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
}

fn key_prefix(key: &str) -> String {
    if key.is_empty() { String::new() } else { format!("{key}: ") }
}

fn location_prefix(location: &Option<(usize, usize)>) -> String {
    location.map_or(String::new(), |(l, c)| format!("line {l}, column {c}: "))
}

impl ScenarioError {
    /// Shorthand for [`ScenarioError::Invalid`]; a long value is cut ([`short_value`]).
    pub fn invalid(key: impl Into<String>, value: impl std::fmt::Debug, reason: impl Into<String>) -> Self {
        Self::Invalid { key: key.into(), value: short_value(&format!("{value:?}")), reason: reason.into() }
    }

    /// Whether the system refused memory (exit 3) rather than the input being wrong.
    pub fn is_out_of_memory(&self) -> bool {
        match self {
            Self::OutOfMemory(_) => true,
            Self::InFile { inner, .. } => inner.is_out_of_memory(),
            _ => false,
        }
    }

    /// The same error, said of a file.
    pub fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            e @ (Self::Io { .. } | Self::InFile { .. }) => e,
            e => Self::InFile { path: path.display().to_string(), inner: Box::new(e) },
        }
    }
}

/// What is wrong with a trajectory CSV, or why one cannot be written. Row errors name the
/// 1-based line in the file (the header is line 1) and the file's column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// Reading or writing failed.
    #[error("{path}: {message}")]
    Io {
        /// The file, or `standard input`.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// No header or no rows.
    #[error("no samples: a header line and at least one row are needed")]
    Empty,
    /// One row only: no motion between samples to audit or judge.
    #[error("one sample only (t = {t} s): at least two are needed, there is no motion between samples to audit")]
    OneSample {
        /// Its time, s.
        t: f64,
    },
    /// Not well-formed CSV (e.g. a row with more or fewer fields than the header).
    #[error("line {line}: {reason}")]
    Malformed {
        /// 1-based line.
        line: u64,
        /// What is wrong.
        reason: String,
    },
    /// A required column is absent.
    #[error("missing column `{column}` (the header has {found} columns)")]
    MissingColumn {
        /// The column's name in the file.
        column: String,
        /// How many columns the header has.
        found: usize,
    },
    /// A column that is read appears twice in the header.
    #[error("column `{column}` appears more than once in the header")]
    DuplicateColumn {
        /// The column's name.
        column: String,
    },
    /// A column map entry (`--column`, `--columns`) that cannot be used.
    #[error("column map `{key}`: {reason}")]
    ColumnMap {
        /// The entry as given.
        key: String,
        /// Why it is refused.
        reason: String,
    },
    /// The file has joint columns beyond the scenario's n.
    #[error("column `{column}` does not fit the scenario's {n} links")]
    WrongLinks {
        /// The column's name.
        column: String,
        /// The scenario's number of links.
        n: usize,
    },
    /// A field that is not a finite number (or, for `active`, not a pair like `1-4`).
    #[error("line {line}, column `{column}`: bad value {value:?}")]
    BadValue {
        /// 1-based line in the file.
        line: u64,
        /// The column's name.
        column: String,
        /// The text found.
        value: String,
    },
    /// Writing the file failed, or its path cannot be written.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// A finite value beyond the magnitude the audit can compute with to sub-µm precision.
    #[error("line {line}, column `{column}`: {value:e} is beyond the limit ±{limit}")]
    OutOfRange {
        /// 1-based line in the file.
        line: u64,
        /// The column's name.
        column: String,
        /// The value (in SI units after conversion).
        value: Real,
        /// The limit with its unit.
        limit: String,
    },
    /// A sample time not after the one before.
    #[error("line {line}, column `t`: {t} s is not after the previous sample's {previous} s")]
    NotIncreasing {
        /// 1-based line in the file.
        line: u64,
        /// The time found, s.
        t: Real,
        /// The previous row's, s.
        previous: Real,
    },
    /// Geometry computed from the row is not finite (an f64 overflow in the kinematics or
    /// the distance).
    #[error("line {line}: {what} is not finite")]
    NonFiniteGeometry {
        /// 1-based line in the file.
        line: u64,
        /// What was computed, e.g. `clearance link 3 – hexagon`.
        what: String,
    },
    /// A value to write is NaN or infinite.
    #[error("non-finite value in column `{column}` at t = {t} s: refusing to write it")]
    NonFinite {
        /// Sample time, s.
        t: Real,
        /// The column's name.
        column: String,
    },
}

use crate::math::Real;

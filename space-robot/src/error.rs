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
    /// Any of the above, in a named file.
    #[error("{path}: {inner}")]
    InFile {
        /// The file.
        path: String,
        /// What is wrong in it.
        inner: Box<ScenarioError>,
    },
}

fn key_prefix(key: &str) -> String {
    if key.is_empty() { String::new() } else { format!("{key}: ") }
}

fn location_prefix(location: &Option<(usize, usize)>) -> String {
    location.map_or(String::new(), |(l, c)| format!("line {l}, column {c}: "))
}

impl ScenarioError {
    /// Shorthand for [`ScenarioError::Invalid`].
    pub fn invalid(key: impl Into<String>, value: impl std::fmt::Debug, reason: impl Into<String>) -> Self {
        Self::Invalid { key: key.into(), value: format!("{value:?}"), reason: reason.into() }
    }

    /// The same error, said of a file.
    pub fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            e @ (Self::Io { .. } | Self::InFile { .. }) => e,
            e => Self::InFile { path: path.display().to_string(), inner: Box::new(e) },
        }
    }
}

/// What is wrong with a trajectory CSV, or why one cannot be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// Reading or writing failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// No header or no rows.
    #[error("the trajectory has no rows")]
    Empty,
    /// A column of SPEC §10 is absent.
    #[error("missing column `{column}` (the header has {found} columns)")]
    MissingColumn {
        /// The column's name.
        column: String,
        /// How many columns the header has.
        found: usize,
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
        /// 1-based line in the file (0: across rows).
        line: usize,
        /// The column's name.
        column: String,
        /// The text found.
        value: String,
    },
    /// Writing the file failed, or its path cannot be written.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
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

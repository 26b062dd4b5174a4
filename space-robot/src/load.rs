//! Reading a scenario: TOML text or a file, parsed (every error names the key path, the line
//! and the column) and validated within [`Limits`]. It sits above the robot, the controller
//! and the obstacles because validation builds them.
//!
//! ```
//! use space_robot::scenario::Scenario;
//! let s = Scenario::paper();
//! assert!(Scenario::from_toml_str(&s.to_toml_string()).is_ok());
//! ```

use std::path::Path;

use crate::error::ScenarioError;
use crate::scenario::{Limits, PAPER_AUTO_TOML, PAPER_MOVING_TOML, PAPER_TOML, Scenario, read_small_text};

impl Scenario {
    /// The built-in paper scenario (model.md §9).
    pub fn paper() -> Self {
        Self::from_toml_str(PAPER_TOML).expect("the built-in paper scenario is valid")
    }

    /// The paper scenario with an automatic stage `auto` added.
    pub fn paper_auto() -> Self {
        Self::from_toml_str(PAPER_AUTO_TOML).expect("the built-in paper-auto scenario is valid")
    }

    /// The paper-auto scenario with one moving obstacle crossing the fixed-pair arm.
    pub fn paper_moving() -> Self {
        Self::from_toml_str(PAPER_MOVING_TOML).expect("the built-in paper-moving scenario is valid")
    }

    /// Parses and validates TOML text with the default [`Limits`].
    pub fn from_toml_str(text: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_str_with(text, &Limits::default())
    }

    /// Parses TOML text and validates it within `limits`. A parse error names the key path
    /// (e.g. `base.size[2]`), the line and the column.
    pub fn from_toml_str_with(text: &str, limits: &Limits) -> Result<Self, ScenarioError> {
        let max = crate::scenario::MAX_FILE_BYTES;
        if text.len() as u64 > max {
            let (key, value) = ("the scenario text".to_string(), format!("{} bytes", text.len()));
            return Err(ScenarioError::Invalid { key, value, reason: format!("a scenario is at most {max} bytes (1 MiB), as a file is") });
        }
        let parse_error = |e: toml::de::Error, key: String| ScenarioError::Parse {
            key,
            message: e.message().to_string(),
            location: e.span().map(|sp| line_col(text, sp.start)),
        };
        let de = toml::Deserializer::parse(text).map_err(|e| parse_error(e, String::new()))?;
        let s: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = e.path().to_string();
            parse_error(e.into_inner(), if key == "." { String::new() } else { key })
        })?;
        s.validate_with(limits)?;
        Ok(s)
    }

    /// Reads, parses and validates a file with the default [`Limits`].
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        Self::from_file_with(path, &Limits::default())
    }

    /// Reads, parses and validates a file within `limits`. Files over
    /// [`crate::scenario::MAX_FILE_BYTES`] are refused before they are read.
    pub fn from_file_with(path: &Path, limits: &Limits) -> Result<Self, ScenarioError> {
        let text = read_small_text(path).map_err(|message| ScenarioError::Io { path: path.display().to_string(), message })?;
        Self::from_toml_str_with(&text, limits).map_err(|e| e.in_file(path))
    }

    /// Checks every value for physical sense and against the default [`Limits`].
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_with(&Limits::default())
    }

    /// Checks every value for physical sense and against `limits`.
    pub fn validate_with(&self, limits: &Limits) -> Result<(), ScenarioError> {
        crate::validate::validate(self, limits)
    }
}

/// 1-based (line, column) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

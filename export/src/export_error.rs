//! Why a scenario's robot cannot be exported.

/// Why [`crate::mjcf`] or [`crate::urdf`] refused a scenario, or could not write it.
///
/// A validated scenario (`Scenario::validate`) never gives the first five; the export checks
/// them itself so that an unvalidated one (a `--limit` raised, a scenario built in code) is
/// refused with the key instead of written as a file an engine would refuse or misread.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The scenario has no link.
    #[error("links.length = []: the robot needs at least one link")]
    NoLinks,
    /// A per-link list whose length is not the number of links.
    #[error("{key} has {found} entries, links.length {expected}: one entry per link")]
    ListLength {
        /// The list's key, e.g. `links.mass`.
        key: &'static str,
        /// Its number of entries.
        found: usize,
        /// The number of links.
        expected: usize,
    },
    /// A number outside what the exported file can carry (not finite, or not positive where
    /// an engine needs a positive mass, inertia or size).
    #[error("{key} = {value}: expected {expected}")]
    Value {
        /// The key, e.g. `links.inertia[3]`.
        key: String,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// A name the file cannot carry, or one that would name two elements.
    #[error("{key} = {name:?}: {reason}")]
    Name {
        /// The key, e.g. `obstacles[2].name`.
        key: String,
        /// The name.
        name: String,
        /// Why it is refused.
        reason: &'static str,
    },
    /// An obstacle whose shape cannot be built.
    #[error("obstacle {name:?}: {reason}")]
    Obstacle {
        /// The obstacle's name.
        name: String,
        /// Why (the shape library's reason).
        reason: String,
    },
    /// The XML writer failed (it writes to memory, so only on an allocation failure).
    #[error("writing the {format} document: {source}")]
    Xml {
        /// `MJCF` or `URDF`.
        format: &'static str,
        /// The writer's error.
        #[source]
        source: std::io::Error,
    },
}

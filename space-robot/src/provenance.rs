//! Where an output came from: the build, the scenario, the command line and the time of the
//! run. Every JSON output and the HTML report carry one [`Provenance`].
//!
//! Determinism: everything but `time` and `command_line` depends only on the build and the
//! scenario. `time` is the current UTC time unless the environment sets `SOURCE_DATE_EPOCH`
//! (seconds since 1970), which pins it, so a run can be repeated byte for byte. The CSVs and
//! plots carry no provenance and stay byte-identical for the same input.
//!
//! ```
//! use space_robot::provenance::{BuildInfo, Provenance};
//! let s = space_robot::Scenario::paper();
//! let p = Provenance::new(&BuildInfo::library(), &s, vec!["xcheck".into(), "compare".into()]);
//! assert_eq!(space_robot::Scenario::from_toml_str(&p.scenario_toml).unwrap(), s);
//! assert_eq!(p.scenario_sha256.len(), 64);
//! ```

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::Scenario;

/// What the build knows about itself. The `xcheck` binary fills it from its build script;
/// library users without one get [`BuildInfo::library`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct BuildInfo {
    /// The xcheck version, e.g. `0.1.0`.
    pub version: String,
    /// The git commit it was built from, when built in a checkout.
    pub commit: Option<String>,
    /// Whether that checkout had uncommitted changes when built.
    pub dirty: Option<bool>,
    /// The engine and solver versions it was built with (from Cargo.lock).
    pub dependencies: DependencyVersions,
}

/// The versions of the physics and ODE crates in the build; `None` when unknown.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
pub struct DependencyVersions {
    /// rapier2d-f64.
    pub rapier2d_f64: Option<String>,
    /// parry2d-f64.
    pub parry2d_f64: Option<String>,
    /// diffsol.
    pub diffsol: Option<String>,
}

impl BuildInfo {
    /// What a library build knows: the workspace version only (no commit, no lock file).
    pub fn library() -> Self {
        Self { version: env!("CARGO_PKG_VERSION").into(), commit: None, dirty: None, dependencies: DependencyVersions::default() }
    }

    /// The build as a reader names it: `xcheck 0.1.0, commit 1a2b3c` (or `no commit`): the
    /// version and commit, which tell two builds apart.
    pub fn label(&self) -> String {
        format!("xcheck {}, {}", self.version, self.commit.as_deref().map_or("no commit".into(), |c| format!("commit {c}")))
    }
}

/// The provenance of one output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Provenance {
    /// Always `xcheck`.
    pub tool: String,
    /// The build.
    pub build: BuildInfo,
    /// The scenario's name.
    pub scenario_name: String,
    /// The scenario as canonical TOML: `Scenario::from_toml_str` gives it back.
    pub scenario_toml: String,
    /// SHA-256 of `scenario_toml`, lowercase hex.
    pub scenario_sha256: String,
    /// The command line, program name first.
    pub command_line: Vec<String>,
    /// When the run started, UTC, RFC 3339 (e.g. `2026-12-13T15:04:05Z`); pinned by
    /// `SOURCE_DATE_EPOCH`.
    pub time: String,
}

impl Provenance {
    /// The provenance of a run of `scenario` now.
    pub fn new(build: &BuildInfo, scenario: &Scenario, command_line: Vec<String>) -> Self {
        let toml = scenario.to_toml_string();
        Self {
            tool: "xcheck".into(),
            build: build.clone(),
            scenario_name: scenario.name.clone(),
            scenario_sha256: sha256_hex(toml.as_bytes()),
            scenario_toml: toml,
            command_line,
            time: rfc3339_utc(run_time_seconds()),
        }
    }

    /// The provenance of a library call: [`BuildInfo::library`] and this process's arguments.
    pub fn library(scenario: &Scenario) -> Self {
        Self::new(&BuildInfo::library(), scenario, std::env::args().collect())
    }
}

/// Lowercase hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Seconds since 1970 UTC: `SOURCE_DATE_EPOCH` when set to an integer, else the clock.
fn run_time_seconds() -> i64 {
    if let Some(s) = std::env::var("SOURCE_DATE_EPOCH").ok().and_then(|v| v.trim().parse::<i64>().ok()) {
        return s.clamp(0, 253_402_300_799); // up to 9999-12-31T23:59:59Z
    }
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64)
}

/// `secs` since 1970 as RFC 3339 UTC, e.g. `1970-01-01T00:00:00Z` (days to civil date by
/// H. Hinnant's algorithm, proleptic Gregorian).
pub fn rfc3339_utc(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc3339_matches_known_instants() {
        assert_eq!(rfc3339_utc(0), "1970-01-01T00:00:00Z");
        // `date -u -d @951782400`: the leap day of a century leap year.
        assert_eq!(rfc3339_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(rfc3339_utc(1_700_000_000), "2023-11-14T22:13:20Z");
        assert_eq!(rfc3339_utc(253_402_300_799), "9999-12-31T23:59:59Z");
    }

    #[test]
    fn sha256_matches_the_standard_vector() {
        // FIPS 180-2 test vector "abc".
        assert_eq!(sha256_hex(b"abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    }
}

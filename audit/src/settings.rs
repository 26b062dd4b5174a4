//! The audit's settings.

use serde::Serialize;
use space_robot::intervals::MERGE_GAP;
use space_robot::math::Real;
use space_robot::scenario::Limits;

/// Settings of the audit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct AuditSettings {
    /// Intervals separated by less than this are merged, s (model.md §7: 0.1 s).
    pub merge_gap: Real,
    /// Resolution of the search between two samples: the finest piece is
    /// Δt / 2^max_depth (default 16).
    pub max_depth: u32,
    /// Signed-distance evaluations one pair may spend on one sample interval (default
    /// 2^16); what is left unexplored when they run out is reported unresolved.
    pub max_evaluations: u64,
    /// Signed-distance evaluations the between-sample search may spend over the whole
    /// audit, for the obstacle pairs and again for the self pairs (default 2^24 each, about
    /// 10 s of search on the paper's shapes; the paper's runs need none, every interval
    /// being certified at once). When it is spent, every later interval that is not
    /// certified at once is unresolved: the audit ends in bounded time on any input, and
    /// says where the budget ran out (`search_budget_spent_at`). `--limit search=N`.
    pub max_search_evaluations: u64,
    /// Most rows one audit reads (default 2 000 000, 10 × `--limit samples`): a file or a
    /// stream longer than that is refused at its first row past it.
    pub max_rows: u64,
    /// Farthest the base may move between two samples for the interval to be searched, m
    /// (default 1 000, `--limit leap`); a longer leap is a coarse span.
    pub max_leap: Real,
    /// Whether to check between samples at all.
    pub continuous: bool,
    /// A step between samples longer than this multiple of the median of the first
    /// [`crate::MEDIAN_WINDOW`] steps (default 10) is not certified: the interpolated
    /// motion across it is a guess, so it is reported as a coarse span.
    pub max_step_ratio: Real,
    /// Tolerance of the file's `tip_x, tip_y` against the rigid forward kinematics, m
    /// (default 1e-3, the models' tip tolerance; the bond graph's tip includes its pads'
    /// deflection).
    pub tip_tolerance: Real,
    /// Tolerance of `ref_x, ref_y`, `clearance_k` (m) and `pseudo_k`, `pseudo_arm_k` (m²)
    /// against their recomputation (default 1e-6; our own files agree to rounding).
    pub derived_tolerance: Real,
}

impl Default for AuditSettings {
    fn default() -> Self {
        Self {
            merge_gap: MERGE_GAP,
            max_depth: 16,
            max_evaluations: 1 << 16,
            max_search_evaluations: space_robot::scenario::DEFAULT_SEARCH_EVALUATIONS,
            max_rows: 10 * Limits::default().max_samples as u64,
            max_leap: Limits::default().max_leap as Real,
            continuous: true,
            max_step_ratio: 10.0,
            tip_tolerance: 1e-3,
            derived_tolerance: 1e-6,
        }
    }
}

impl AuditSettings {
    /// The defaults, with the work budget of `limits` (`--limit search`).
    pub fn within(limits: &Limits) -> Self {
        let max_rows = (limits.max_samples as u64).saturating_mul(10);
        Self { max_search_evaluations: limits.max_search_evaluations, max_rows, max_leap: limits.max_leap as Real, ..Self::default() }
    }
}

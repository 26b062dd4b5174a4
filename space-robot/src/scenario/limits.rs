//! Budgets and magnitude bounds that every accepted scenario and setting stays within, so
//! that every run ends in bounded time and memory and no computation loses its precision.
//!
//! Two kinds:
//!
//! * [`Limits`]: work budgets (samples, links, polygon vertices, steps, right-hand-side
//!   evaluations of the adaptive integrators). A real study may
//!   need more, so each can be raised on the command line with `--limit KEY=VALUE`; the
//!   refusal message names the key.
//! * Magnitude bounds (constants): positions, sizes, angles, masses, gains. They are
//!   physical sanity, not budgets: beyond them f64 kinematics lose sub-micrometre precision
//!   or squared distances overflow, so they are fixed.
//!
//! ```
//! use space_robot::scenario::Limits;
//! let mut l = Limits::default();
//! l.set("samples=500000").unwrap();
//! assert_eq!(l.max_samples, 500_000);
//! assert!(l.set("colour=3").is_err());
//! ```

use crate::error::ScenarioError;
use crate::math::Real;

/// Work budgets; [`Default`] gives the documented defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Rows per stage, `duration / sample_interval + 1`; default 200 000 (the paper's stage
    /// has 6 001). A row costs about 0.3 kB per model in memory. Key `samples`.
    pub max_samples: usize,
    /// Links n; default 128 (the scaling study goes to 96). Key `links`.
    pub max_links: usize,
    /// Vertices of one obstacle polygon; default 1 000. Key `vertices`.
    pub max_polygon_vertices: usize,
    /// Fixed steps of one run (Rapier: steps × substeps; RK4: steps); default 5e7, about
    /// 6 min of Rapier at 7.5 µs a step (RK4 on the paper stage needs 1.2e7). Key `steps`.
    pub max_steps: u64,
    /// Right-hand-side evaluations of one adaptive run (Tsit45, BDF, ESDIRK34) per simulated
    /// second, Newton iterations and Jacobians included; default 2e6. Derived from the paper:
    /// Tsit45, held by stability to about 9e4 steps per simulated second, needs 5.6e5 (BDF
    /// 1e3); four times that is allowed. A run stops as soon as its evaluations exceed
    /// `rhs × (t − t₀ + 1 s)` (the second's allowance is for a start-up transient), so one
    /// adaptive run does at most `rhs × (duration + 1 s)` evaluations. Pads of 1e12 N/m need
    /// 8e6 (Tsit45) to 1e7 (BDF) a second and stop within 0.3 s of simulated time. Key `rhs`.
    pub max_rhs_per_second: u64,
    /// Signed-distance evaluations the exact audit's between-sample search may spend, for
    /// the obstacle pairs and again for the self pairs; default 2^24 (about 10 s on the
    /// paper's shapes). Past it the audit goes on at the samples and reports the rest
    /// unresolved, so a trajectory whose bodies leap far between samples ends in bounded
    /// time. Key `search`.
    pub max_search_evaluations: u64,
    /// Farthest the base may move between two samples of an audited run and the interval
    /// still be searched, m; default 1 000 (a scenario's whole scene lies within ±1 km, and a
    /// space robot's base moves millimetres a sample). An interval across a longer leap is a
    /// coarse span, not certified, at once: the search across it would cost about
    /// leap / clearance evaluations for a motion no file represents. Key `leap`.
    pub max_leap: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_samples: 200_000,
            max_links: 128,
            max_polygon_vertices: 1_000,
            max_steps: 50_000_000,
            max_rhs_per_second: DEFAULT_RHS_PER_SECOND,
            max_search_evaluations: DEFAULT_SEARCH_EVALUATIONS,
            max_leap: 1_000,
        }
    }
}

impl Limits {
    /// Raises (or lowers) one budget from `KEY=VALUE` (`samples`, `links`, `vertices`,
    /// `steps`, `rhs`, `search`, `leap`).
    pub fn set(&mut self, spec: &str) -> Result<(), ScenarioError> {
        let bad = |reason: &str| ScenarioError::invalid("--limit", spec, reason);
        let (key, value) = spec.split_once('=').ok_or_else(|| bad("expected KEY=VALUE, e.g. samples=500000"))?;
        let v: u64 = value.trim().parse().map_err(|_| bad("VALUE must be a whole number"))?;
        if v == 0 {
            return Err(bad("VALUE must be at least 1"));
        }
        let small = |v: u64| usize::try_from(v).map_err(|_| bad("VALUE is too large"));
        match key.trim() {
            "samples" => self.max_samples = small(v)?,
            "links" => self.max_links = small(v)?,
            "vertices" => self.max_polygon_vertices = small(v)?,
            "steps" => self.max_steps = v,
            "rhs" => self.max_rhs_per_second = v,
            "search" => self.max_search_evaluations = v,
            "leap" => self.max_leap = v,
            _ => return Err(bad("KEY must be one of samples, links, vertices, steps, rhs, search, leap")),
        }
        Ok(())
    }
}

/// Bounds of the adaptive integrators' relative tolerance `--rtol`. Below 1e-13 (about
/// 450 ε) the tolerance promises more than f64 steps deliver: every step rounds at ε
/// relative to the state, and a run takes 1e3–1e5 steps, so the accumulated rounding alone
/// exceeds it (the work-precision study's tightest reference is 1e-12). Above 1e-2 the
/// step-size control leaves the asymptotic regime its error estimates assume, and no result
/// can be held to model.md §7's 1e-3 m on a 3 m arm.
pub const RTOL_RANGE: (Real, Real) = (1e-13, 1e-2);
/// Bounds of the absolute tolerance `--atol` (state units: m, rad, kg m/s, kg m²/s). Below
/// 1e-15 it promises more than f64 delivers for entries of the order of 1 (each step rounds
/// them at 2.2e-16 of their size); from about 1e-30 the first step underflows ("step size
/// is too small at time = 0"). The work-precision study's tightest is 1e-14. Above 1e-3 an
/// entry may be wrong by more than the §7 tolerances (1 mm, 1 mrad) per step.
pub const ATOL_RANGE: (Real, Real) = (1e-15, 1e-3);
/// The default of [`Limits::max_rhs_per_second`].
pub const DEFAULT_RHS_PER_SECOND: u64 = 2_000_000;
/// The default of [`Limits::max_search_evaluations`].
pub const DEFAULT_SEARCH_EVALUATIONS: u64 = 1 << 24;
/// Largest scenario file read, bytes (the paper's is 2 kB).
pub const MAX_FILE_BYTES: u64 = 1 << 20;
/// Largest |coordinate| of any position (base, obstacle centre, path point), m. At 1 km an
/// f64 still resolves 1e-13 m.
pub const MAX_POSITION: Real = 1e3;
/// Largest length, width, size, side or radius, m.
pub const MAX_SIZE: Real = 1e3;
/// Smallest length, width, size, side or radius, m: below 0.1 mm the shapes are degenerate
/// for the collision queries (parry's tolerances are about 1e-7 m).
pub const MIN_SIZE: Real = 1e-4;
/// Largest |angle| in a file, degrees (ten turns); beyond it radians lose precision in
/// sin/cos for no physical reason.
pub const MAX_ANGLE_DEG: Real = 3600.0;
/// Mass bounds, kg.
pub const MASS_RANGE: (Real, Real) = (1e-6, 1e9);
/// Rotary inertia bounds, kg m².
pub const INERTIA_RANGE: (Real, Real) = (1e-9, 1e12);
/// Largest gain, stiffness or damping (N/m, N m/rad, N s/m, …).
pub const MAX_GAIN: Real = 1e12;
/// Smallest sample interval, s (a row every 10 µs).
pub const MIN_SAMPLE_INTERVAL: Real = 1e-5;
/// Largest sample interval, s: the collision-interval tolerance (0.1 s) cannot be judged
/// on a coarser grid.
pub const MAX_SAMPLE_INTERVAL: Real = 0.1;
/// Fewest sample intervals per run: fewer cannot show an interval of contact.
pub const MIN_SAMPLE_INTERVALS: usize = 10;
/// Most switches in one schedule (each restarts the integrator).
pub const MAX_SWITCHES: usize = 10_000;
/// Most obstacles.
pub const MAX_OBSTACLES: usize = 100;
/// Longest name (scenario, stage, obstacle), characters.
pub const MAX_NAME_CHARS: usize = 100;
/// Fastest reference path, m/s (the paper's peaks at about 0.1 m/s): a faster one asks the
/// arm for motion its controller cannot give and the runs only diverge.
pub const MAX_PATH_SPEED: Real = 10.0;
/// Largest time value (travel time, horizon, dwell), s.
pub const MAX_TIME: Real = 1e6;
/// Fastest obstacle point, m/s (centre speed plus rotation × radius): a hundred times the
/// arm's fastest path, so that the audit's between-sample bound stays meaningful.
pub const MAX_OBSTACLE_SPEED: Real = 1e3;
/// Fastest obstacle rotation, deg/s (ten turns a second).
pub const MAX_ROTATION_RATE_DEG: Real = 3600.0;
/// Most waypoints of one moving obstacle.
pub const MAX_WAYPOINTS: usize = 10_000;
/// Shortest orbit period, s.
pub const MIN_PERIOD: Real = 1e-3;

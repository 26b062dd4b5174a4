//! The exact collision audit of a sampled run (model.md §5): every robot body against every
//! obstacle, and every pair of non-adjacent robot bodies (self-collision), with the true
//! shapes (base square, link rectangles, obstacle polygons) and parry's signed distance.
//! It reads any tool's trajectory and depends on nothing but `space-robot` and parry.
//!
//! # What is checked at the samples
//!
//! At every row the pose of every body is rebuilt from `base_x, base_y, base_angle, q1…qn`
//! by the rigid kinematics ([`space_robot::robot::Kinematics::update`]); the file's own
//! clearance columns are not trusted. Per pair this gives the signed clearance series, its
//! contact intervals (clearance < 0, ends at the interpolated zero crossings, merged across
//! gaps shorter than the merge gap) and the least clearance and when.
//!
//! Parry's distance is computed at a sample only where it can change that. A lower bound
//! stands for it where the bound is positive and the pair was clear at the sample before:
//! the value before less how far the interval can change the clearance (the reach bound
//! below; for a self pair only the joints between its bodies count), or the gap between
//! shapes that hold the two (bounding circles, a link's capsule; valid when they overlap
//! too). A sample whose bound is not above the pair's least clearance so far waits in a
//! window of recent samples; the window's waiting samples are made exact lowest bound first
//! until a bound is above the least found, each exact value proving its neighbours above it
//! through the reach bound, so that a pair closing in over thousands of samples costs tens
//! of evaluations. A contact next to a sample, or a search between samples, makes its value
//! exact. The least clearance to each obstacle is exact at every sample when the plot series
//! are kept or the file has that clearance column, else at the two samples around a sign
//! change of the barrier check's streams. The figures are those of the exact distance at
//! every sample, bit for bit, ties going to the earliest sample
//! (tests/bounds_change_no_figure.rs, tests/closing_runs_cost_a_few_exact_distances.rs);
//! only the count of evaluations differs.
//!
//! # What is checked between samples, and how it is conservative
//!
//! **Motion model.** Between two consecutive samples the robot is assumed to move with its
//! generalised coordinates interpolated *linearly in time*, each angle difference read as
//! the shorter turn (a jump of more than π is a wrap, counted in [`AuditReport::wraps`]);
//! every body's pose follows from the kinematics. A moving obstacle is at its exact pose
//! `Obstacle::pose_at(t)` at every evaluation time (model.md §5.1); it is not interpolated.
//!
//! Every sample interval of every pair not in contact at both ends is searched:
//!
//! 1. **Certificate.** Under that motion every point of body k moves at most
//!    D_k = |Δbase| + |Δφ| ρ_k + Σ_{j ≤ k} |Δq_j| ρ_{jk} (ρ: reach bounds from the link
//!    lengths and half width), and every point of a moving obstacle at most its point-speed
//!    bound × Δt. Clearance is 1-Lipschitz in point displacement, so clearances c₀, c₁ > 0
//!    with c₀ + c₁ > D prove the pair apart over the whole interval. Nearly every interval
//!    ends here.
//! 2. **Shape cast.** Otherwise parry's nonlinear cast of the two sample poses is tried as
//!    a hint (never trusted: its time of impact counts only when the true signed distance
//!    there is negative), skipped when a shape turns by more than 0.5 rad.
//! 3. **Search** ([`between`](crate)): the interval is bisected, each piece proved clear or
//!    in contact throughout by the same bound, down to Δt / 2^`max_depth`; a finest piece
//!    with a negative end is contact, one without is *unresolved*, and so is whatever is
//!    left when the interval's `max_evaluations` or the whole audit's
//!    `max_search_evaluations` (one budget for the obstacle pairs, one for the self pairs)
//!    run out. A self pair's bound is taken in the base's frame: a rigid motion of the whole
//!    robot does not move one body relative to another. The whole interval is covered:
//!    every contact in it is found, however many (those closer than the merge gap are
//!    joined), with its ends to the search's resolution and its depth refined by a
//!    golden-section search.
//!
//! **What it can miss.** Nothing under the motion model: what it does not prove clear or
//! find in contact it reports unresolved ([`PairAudit::unresolved`]), and
//! [`AuditReport::certified_clear`] is true only when nothing is. Sample intervals it cannot
//! search — a step longer than `max_step_ratio` × the median step, or an angle turning by
//! more than [`MAX_TURN`], or changing by a whole turn or more (no wrap) — are audited at
//! their samples and reported as coarse spans
//! ([`AuditReport::coarse`]), never certified. It cannot see motion that the samples do not
//! represent: if the real motion between samples departs from the interpolated one (a joint
//! oscillating faster than the sample rate) the audit judges the interpolated motion.
//!
//! # Input, streamed
//!
//! Any tool's trajectory: only the poses are needed ([`space_robot::trajectory`]); our
//! derived columns, when present, are checked against them ([`ColumnCheck`]), for information
//! only: the verdict is the poses' alone. Times must
//! increase. [`StreamingAudit`] holds two samples at a time; [`audit_reader`] parses on one
//! thread and audits the obstacle and the self pairs on two more.
//!
//! # The barrier criterion against the exact answer
//!
//! The paper's criterion is the pseudo-distance along the arm (link centrelines) < 0. Per
//! obstacle the audit lists where it raises a *false alarm* (pseudo < 0 while the exact
//! clearance of every body is > 0) and where it *misses* a contact (some body's clearance
//! < 0 while the pseudo-distance is ≥ 0), at the samples.

mod auditor;
mod between;
mod cast;
mod columns;
mod error;
mod motion;
mod pairs;
mod read;
mod report;
mod settings;
mod stream;

pub use columns::ColumnCheck;
pub use error::AuditError;
pub use motion::{Config as Coordinates, wrap};
pub use pairs::{PairKind, audited_pairs, body_label};
pub use read::{
    SampleSource, audit, audit_csv, audit_model, audit_reader, audit_sampled, audit_samples, audit_samples_until, audit_self_pairs,
};
pub use report::{AngleWrap, AuditReport, BarrierCheck, BetweenSampleContact, CoarseSpan, ContinuousStats, ObstacleAudit, PairAudit};
pub use settings::AuditSettings;
pub use space_robot::intervals::{NegativeIntervals, union};
pub use stream::{MAX_TURN, MEDIAN_WINDOW, StreamingAudit};

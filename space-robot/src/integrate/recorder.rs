//! What every integrator of the driver shares: the sample recorder and the schedule cut into
//! segments of constant modes.

use std::time::Instant;

use super::ode_model::OdeModel;
use crate::control::{JointModes, Schedule};
use crate::math::Real;
use crate::run::{Progress, SimulationError};
use crate::trajectory::Row;

/// Two times this close (s) are the same instant of the schedule or sample grid.
pub(super) const TIME_EPS: Real = 1e-9;

/// Collects the sampled rows and reports progress.
pub(super) struct Recorder<'a, M: OdeModel + ?Sized> {
    pub(super) m: &'a M,
    pub(super) ws: M::Workspace,
    pub(super) times: Vec<Real>,
    pub(super) rows: Vec<Row>,
    pub(super) progress: &'a dyn Progress,
    /// Time spent in [`Recorder::record`], s.
    pub(super) busy: f64,
}

impl<M: OdeModel + ?Sized> Recorder<'_, M> {
    /// The next sample time not yet written.
    pub(super) fn next_time(&self) -> Option<Real> {
        self.times.get(self.rows.len()).copied()
    }

    /// Whether the next sample falls at or before `t` (strictly before when `!inclusive`).
    pub(super) fn due(&self, t: Real, inclusive: bool) -> Option<Real> {
        self.next_time().filter(|&s| if inclusive { s <= t + TIME_EPS } else { s < t - TIME_EPS })
    }

    pub(super) fn record(&mut self, t: Real, x: &[Real], modes: &JointModes) -> Result<(), SimulationError> {
        let start = Instant::now();
        self.m.check_state(t, x)?;
        let row = self.m.sample(t, x, modes, &mut self.ws);
        self.rows.push(row);
        self.progress.advance(t);
        self.busy += start.elapsed().as_secs_f64();
        Ok(())
    }
}

/// A stretch of constant modes: (end time, pair to switch to at its start (None for the
/// first), is_last).
pub(super) type Segment = (Real, Option<[usize; 2]>, bool);

/// The segments of `schedule` between `t0` and `t_end`.
pub(super) fn segments(schedule: &Schedule, t0: Real, t_end: Real) -> Vec<Segment> {
    let inner: Vec<(Real, [usize; 2])> =
        schedule.switches.iter().copied().filter(|&(ts, _)| ts > t0 + TIME_EPS && ts < t_end - TIME_EPS).collect();
    let mut out = Vec::with_capacity(inner.len() + 1);
    let mut pending = None;
    for &(ts, pair) in &inner {
        out.push((ts, pending, false));
        pending = Some(pair);
    }
    out.push((t_end, pending, true));
    out
}

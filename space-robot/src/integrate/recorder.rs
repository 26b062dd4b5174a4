//! What every integrator of the driver shares: the sample recorder and the schedule cut into
//! segments of constant modes.

use std::time::Instant;

use rayon::prelude::*;

use super::ode_model::OdeModel;
use crate::control::{JointModes, Schedule};
use crate::math::Real;
use crate::run::{Progress, SimulationError};
use crate::trajectory::Row;

/// Two times this close (s) are the same instant of the schedule or sample grid.
pub(super) const TIME_EPS: Real = 1e-9;

/// Samples per parallel task when the rows are built (one workspace each).
const ROWS_PER_TASK: usize = 256;

/// Collects the states at the sample times during the run, and builds their rows after it.
///
/// Recording is cheap (the state is checked and copied); the rows (kinematics,
/// pseudo-distances, exact clearances, momenta) are built by [`Recorder::rows`] on every
/// core, each row from its own state alone, so the rows do not depend on the thread count.
pub(super) struct Recorder<'a, M: OdeModel + ?Sized> {
    m: &'a M,
    times: Vec<Real>,
    /// The recorded states, one after another (`state_len` each).
    states: Vec<Real>,
    /// Joint modes from each sample index on (the first entry at sample 0).
    modes: Vec<(usize, JointModes)>,
    recorded: usize,
    progress: &'a dyn Progress,
    /// Time spent recording and building rows, s.
    pub(super) busy: f64,
}

impl<'a, M: OdeModel + ?Sized> Recorder<'a, M> {
    /// A recorder of `m` at `times` (s).
    pub(super) fn new(m: &'a M, times: Vec<Real>, progress: &'a dyn Progress) -> Self {
        let states = Vec::with_capacity(times.len() * m.state_len());
        Self { m, times, states, modes: Vec::new(), recorded: 0, progress, busy: 0.0 }
    }

    /// The next sample time not yet recorded.
    pub(super) fn next_time(&self) -> Option<Real> {
        self.times.get(self.recorded).copied()
    }

    /// Whether the next sample falls at or before `t` (strictly before when `!inclusive`).
    pub(super) fn due(&self, t: Real, inclusive: bool) -> Option<Real> {
        self.next_time().filter(|&s| if inclusive { s <= t + TIME_EPS } else { s < t - TIME_EPS })
    }

    /// Records the state `x` at sample time `t` under `modes`; fails if the state has
    /// blown up.
    pub(super) fn record(&mut self, t: Real, x: &[Real], modes: &JointModes) -> Result<(), SimulationError> {
        let start = Instant::now();
        self.m.check_state(t, x)?;
        self.states.extend_from_slice(x);
        if self.modes.last().is_none_or(|(_, m)| m != modes) {
            self.modes.push((self.recorded, modes.clone()));
        }
        self.recorded += 1;
        self.progress.advance(t);
        self.busy += start.elapsed().as_secs_f64();
        Ok(())
    }

    /// The rows of every recorded sample, in time order, built in parallel.
    pub(super) fn rows(&mut self) -> Vec<Row> {
        let start = Instant::now();
        let (m, len) = (self.m, self.m.state_len());
        let modes = &self.modes;
        let times = &self.times;
        let rows = self
            .states
            .par_chunks(len * ROWS_PER_TASK)
            .enumerate()
            .flat_map_iter(|(c, chunk)| {
                let mut ws = m.workspace();
                chunk
                    .chunks(len)
                    .enumerate()
                    .map(|(i, x)| {
                        let k = c * ROWS_PER_TASK + i;
                        let at = modes.partition_point(|(from, _)| *from <= k) - 1;
                        m.sample(times[k], x, &modes[at].1, &mut ws)
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
        self.busy += start.elapsed().as_secs_f64();
        rows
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

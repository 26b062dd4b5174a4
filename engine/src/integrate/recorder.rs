//! What every integrator of the driver shares: the sample recorder and the schedule cut into
//! segments of constant modes.

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::Instant;

use super::ode_model::OdeModel;
use crate::control::{JointModes, Schedule};
use crate::math::Real;
use crate::run::{Progress, SimulationError};
use crate::trajectory::Row;

/// Two times this close (s) are the same instant of the schedule or sample grid.
pub(super) const TIME_EPS: Real = 1e-9;

/// Samples per row-building task (one workspace each).
const ROWS_PER_TASK: usize = 256;

/// Collects the states at the sample times during the run and hands them, 256 at a time, to
/// a [`RowSink`], which builds their rows on another core while the run goes on.
///
/// Recording is cheap (the state is checked and copied); a row (kinematics,
/// pseudo-distances, exact clearances, momenta) is built from its own state alone, so the
/// rows do not depend on the thread count or on when they were built.
pub(super) struct Recorder<'a, M: OdeModel + ?Sized> {
    m: &'a M,
    times: Vec<Real>,
    /// The states of the samples not yet handed over, one after another (`state_len` each).
    states: Vec<Real>,
    /// Joint modes from each sample index on (the first entry at sample 0).
    modes: Vec<(usize, JointModes)>,
    recorded: usize,
    progress: &'a dyn Progress,
    sink: &'a dyn RowSink,
    /// Time spent recording, s.
    pub(super) busy: f64,
}

/// Samples handed over for their rows: `first` is the index of the first, `modes` the
/// modes from each sample index on (the first entry at or before `first`).
pub(super) struct Samples {
    first: usize,
    times: Vec<Real>,
    states: Vec<Real>,
    modes: Vec<(usize, JointModes)>,
}

/// Where the recorder hands its samples (see [`rows_alongside`]).
pub(super) trait RowSink: Sync {
    fn take(&self, samples: Samples);
}

impl<'a, M: OdeModel + ?Sized> Recorder<'a, M> {
    /// A recorder of `m` at `times` (s), handing its samples to `sink`.
    pub(super) fn new(m: &'a M, times: Vec<Real>, progress: &'a dyn Progress, sink: &'a dyn RowSink) -> Self {
        let states = Vec::with_capacity(ROWS_PER_TASK * m.state_len());
        Self { m, times, states, modes: Vec::new(), recorded: 0, progress, sink, busy: 0.0 }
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
        if self.recorded.is_multiple_of(ROWS_PER_TASK) {
            self.hand_over();
        }
        self.progress.advance(t);
        self.busy += start.elapsed().as_secs_f64();
        Ok(())
    }

    /// Hands the samples not yet handed over to the sink.
    pub(super) fn hand_over(&mut self) {
        let len = self.m.state_len();
        let count = self.states.len() / len;
        if count == 0 {
            return;
        }
        let first = self.recorded - count;
        let from = self.modes.partition_point(|(k, _)| *k <= first) - 1;
        let states = std::mem::replace(&mut self.states, Vec::with_capacity(ROWS_PER_TASK * len));
        let samples = Samples { first, times: self.times[first..self.recorded].to_vec(), states, modes: self.modes[from..].to_vec() };
        self.sink.take(samples);
    }
}

/// Runs `run` (an integration feeding a [`Recorder`] through the sink it is given) while
/// the rows of its samples are built on the other cores, and returns its result with every
/// row in time order (in `out`, reserved by the caller). Inside a parallel caller (a sweep, the planner,
/// `compare`) its own tasks keep every core busy, and for a short span (under 1 024 samples,
/// e.g. the planner's look-aheads) handing the run to the thread pool and waking it costs
/// more than it saves (a sixth of the planner's CPU went to scheduling): there the rows are
/// built by the running task itself as the samples are handed over.
pub(super) fn rows_alongside<M, R, F>(m: &M, out: Vec<Row>, samples: usize, run: F) -> (R, Vec<Row>)
where
    M: OdeModel + ?Sized,
    R: Send,
    F: FnOnce(&dyn RowSink) -> R + Send,
{
    /// Builds each hand-over's rows on the pool (`scope`) or at once (`None`).
    struct Sink<'s, 'scope, M: OdeModel + ?Sized> {
        scope: Option<&'s rayon::Scope<'scope>>,
        m: &'scope M,
        built: &'scope Mutex<Built>,
    }
    impl<M: OdeModel + ?Sized> RowSink for Sink<'_, '_, M> {
        fn take(&self, samples: Samples) {
            let (m, built) = (self.m, self.built);
            match self.scope {
                Some(scope) => scope.spawn(move |_| build_into(m, built, samples)),
                None => build_into(m, built, samples),
            }
        }
    }
    let built = Mutex::new(Built { rows: out, next: 0, waiting: BTreeMap::new() });
    let result = if rayon::current_thread_index().is_some() || samples < 4 * ROWS_PER_TASK {
        run(&Sink { scope: None, m, built: &built })
    } else {
        rayon::scope(|scope| run(&Sink { scope: Some(scope), m, built: &built }))
    };
    let mut built = built.into_inner().unwrap_or_else(|e| e.into_inner());
    // Every batch has come in; any still waiting follows the last one appended.
    let rest = std::mem::take(&mut built.waiting);
    built.rows.extend(rest.into_values().flatten());
    (result, built.rows)
}

/// The rows built so far: those in time order appended to `rows` as soon as every batch
/// before them is in (on the row tasks, not after the run), the others waiting under the
/// index of their first sample.
struct Built {
    rows: Vec<Row>,
    /// The index of the next sample to append.
    next: usize,
    waiting: BTreeMap<usize, Vec<Row>>,
}

/// Builds the rows of `samples` and puts them in `built`.
fn build_into<M: OdeModel + ?Sized>(m: &M, built: &Mutex<Built>, samples: Samples) {
    let rows = build_rows(m, &samples);
    let mut b = built.lock().unwrap_or_else(|e| e.into_inner());
    b.waiting.insert(samples.first, rows);
    loop {
        let next = b.next;
        let Some(rows) = b.waiting.remove(&next) else { break };
        b.next += rows.len();
        b.rows.extend(rows);
    }
}

/// The rows of `samples`, one workspace for all.
fn build_rows<M: OdeModel + ?Sized>(m: &M, samples: &Samples) -> Vec<Row> {
    let mut ws = m.workspace();
    let len = m.state_len();
    samples
        .states
        .chunks(len)
        .zip(&samples.times)
        .enumerate()
        .map(|(i, (x, &t))| {
            let k = samples.first + i;
            let at = samples.modes.partition_point(|(from, _)| *from <= k) - 1;
            m.sample(t, x, &samples.modes[at].1, &mut ws)
        })
        .collect()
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

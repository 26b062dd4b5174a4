//! Each pair's least sampled clearance without the exact distance at every sample that could
//! set it. Where a pair closes in, every sample is a new least one; such a sample *waits* in a
//! window of recent samples instead. When the window is full (and at the end) each pair's
//! waiting samples are made exact in the order of their bounds until a bound is above the
//! least found. Each exact value c at sample j also proves every sample k of the window
//! within reach above the least: the clearance changes by at most the displacement bound D of
//! the intervals between (the one the between-sample certificate uses), so it is at least
//! c − D(j..k) there. A closing run of K samples takes a few tens of exact distances, not K.
//!
//! The least clearance and its time are those of the exact clearance at every sample, bit for
//! bit: every value is the same function of the same configuration, and ties go to the
//! earliest sample, the between-sample finds of an interval counting after its last sample
//! ([`StreamingAudit::record`]).

use space_robot::TrajectoryError;
use space_robot::math::Real;

use super::streaming::StreamingAudit;
use crate::error::AuditError;
use space_robot::robot::Kinematics;

/// Most samples a window holds (fewer for a robot of many links: [`Window::new`]).
const MAX_WINDOW: usize = 1024;

/// Most waiting samples, over all pairs, before the window is resolved early (bounded memory
/// for robots with thousands of pairs).
const MAX_WAITING: usize = 1 << 20;

/// The recent samples, what the Lipschitz step needs of them, and each pair's waiting ones.
pub(super) struct Window {
    cap: usize,
    n_body: usize,
    len: usize,
    t: Vec<Real>,
    line: Vec<u64>,
    /// Index of the sample in the stream (its tie-break key is twice that).
    idx: Vec<u64>,
    /// The robot's kinematics at each sample (made exact later without the trigonometry).
    kin: Vec<Kinematics>,
    /// Per slot, the size of the coordinates involved, m (the rounding margin scales with it).
    scale: Vec<Real>,
    /// Per slot, the bounds of the interval that ends there: per body its displacement and the
    /// two turn sums ([`crate::auditor::Auditor::pair_reach`]), then the interval's duration.
    step: Vec<Real>,
    /// Per pair, its waiting samples: (slot, bound).
    waiting: Vec<Vec<(u32, Real)>>,
    n_waiting: usize,
    /// Per slot, the resolution in which it was proved above the least (scratch).
    proved: Vec<u32>,
    generation: u32,
}

impl Window {
    pub(super) fn new(n: usize, pairs: usize) -> Self {
        let n_body = n + 1;
        let cap = (65_536 / n_body).clamp(64, MAX_WINDOW);
        Self {
            cap,
            n_body,
            len: 0,
            t: vec![0.0; cap],
            line: vec![0; cap],
            idx: vec![0; cap],
            kin: vec![Kinematics::new(n); cap],
            scale: vec![0.0; cap],
            step: vec![0.0; cap * (3 * n_body + 1)],
            waiting: vec![Vec::new(); pairs],
            n_waiting: 0,
            proved: vec![0; cap],
            generation: 0,
        }
    }

    pub(super) fn is_full(&self) -> bool {
        self.len == self.cap || self.n_waiting >= MAX_WAITING
    }

    /// Takes the next slot for a sample whose kinematics are `kin`; `step` (per body: the
    /// displacements and the two turn sums) and `dt` bound the interval from the sample
    /// before (ignored at a window's first slot).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn open(&mut self, kin: &Kinematics, t: Real, line: u64, idx: u64, scale: Real, step: [&[Real]; 3], dt: Real) -> u32 {
        let k = self.len;
        self.len += 1;
        (self.t[k], self.line[k], self.idx[k], self.scale[k]) = (t, line, idx, scale);
        self.kin[k].copy_from(kin);
        let (nb, w) = (self.n_body, 3 * self.n_body + 1);
        let slot = &mut self.step[k * w..(k + 1) * w];
        for (part, values) in step.iter().enumerate() {
            slot[part * nb..(part + 1) * nb].copy_from_slice(values);
        }
        slot[3 * nb] = dt;
        k as u32
    }

    /// Pair i's sample in `slot` waits, with bound `b`.
    pub(super) fn wait(&mut self, i: usize, slot: u32, b: Real) {
        self.waiting[i].push((slot, b));
        self.n_waiting += 1;
    }

    /// The size of the coordinates at `slot`, m.
    pub(super) fn scale(&self, slot: u32) -> Real {
        self.scale[slot as usize]
    }

    /// The interval bounds ending at slot k: displacements, the two turn sums, duration.
    fn step(&self, k: usize) -> ([&[Real]; 3], Real) {
        let (nb, w) = (self.n_body, 3 * self.n_body + 1);
        let s = &self.step[k * w..(k + 1) * w];
        ([&s[..nb], &s[nb..2 * nb], &s[2 * nb..3 * nb]], s[3 * nb])
    }
}

/// What a clearance c less a displacement bound, at coordinates of size `scale` m, gives up
/// for rounding, m: twice a bound's margin, and parry's GJK, which stops within
/// √(10 ε) ≈ 4.7e-8 of the distance.
pub(super) fn chain_margin(c: Real, scale: Real) -> Real {
    2e-9 + 4e-13 * scale + 1e-7 * c.abs()
}

impl StreamingAudit<'_> {
    /// Makes the window's waiting samples exact where they can set a least clearance, then
    /// empties it.
    pub(super) fn resolve_window(&mut self) -> Result<(), AuditError> {
        let mut result = Ok(());
        for i in 0..self.pairs.len() {
            if result.is_ok() && !self.window.waiting[i].is_empty() {
                result = self.resolve_pair(i);
            }
            self.window.waiting[i].clear();
        }
        (self.window.len, self.window.n_waiting) = (0, 0);
        result
    }

    /// Pair i's waiting samples, lowest bound first, until a bound is above its least.
    fn resolve_pair(&mut self, i: usize) -> Result<(), AuditError> {
        let mut waiting = std::mem::take(&mut self.window.waiting[i]);
        waiting.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        self.window.generation = self.window.generation.wrapping_add(1);
        if self.window.generation == 0 {
            self.window.proved.fill(0);
            self.window.generation = 1;
        }
        let mut result = Ok(());
        for &(slot, b) in &waiting {
            let k = slot as usize;
            if b > self.audits[i].min_clearance {
                break;
            }
            if self.window.proved[k] == self.window.generation {
                continue;
            }
            let w = &self.window;
            let (t, line, idx) = (w.t[k], w.line[k], w.idx[k]);
            self.au.set_kinematics(&self.window.kin[k], t);
            let c = self.au.clearance(self.pairs[i]);
            if !c.is_finite() {
                let what = format!("the clearance {}", self.audits[i].label);
                result = Err(TrajectoryError::NonFiniteGeometry { line, what }.into());
                break;
            }
            self.record(i, c, t, 2 * idx);
            self.prove_around(i, k, c);
        }
        self.window.waiting[i] = waiting;
        result
    }

    /// Marks the slots that pair i's exact clearance c at slot j proves above its least:
    /// outwards from j while c − D − margin stays above it.
    fn prove_around(&mut self, i: usize, j: usize, c: Real) {
        let least = self.audits[i].min_clearance;
        let w = &mut self.window;
        let pair_d = |w: &Window, k: usize| {
            let ([d, turn, moment], dt) = w.step(k);
            self.au.pair_reach(d, turn, moment, self.pairs[i], dt)
        };
        let mut reach = 0.0;
        for k in (0..j).rev() {
            reach += pair_d(w, k + 1);
            if !(c - reach - chain_margin(c, w.scale[j] + w.scale[k]) > least) {
                break;
            }
            w.proved[k] = w.generation;
        }
        reach = 0.0;
        for k in j + 1..w.len {
            reach += pair_d(w, k);
            if !(c - reach - chain_margin(c, w.scale[j] + w.scale[k]) > least) {
                break;
            }
            w.proved[k] = w.generation;
        }
    }

    /// Pair i's clearance c at time t into its least one: a lower value, or an equal one with a
    /// lower `key` (twice the sample's index; one more for the search after that sample).
    pub(super) fn record(&mut self, i: usize, c: Real, t: Real, key: u64) {
        let a = &mut self.audits[i];
        if !c.is_finite() {
            return;
        }
        if c < a.min_clearance || (c == a.min_clearance && key < self.min_key[i]) {
            (a.min_clearance, a.min_at, self.min_key[i]) = (c, t, key);
        }
    }
}

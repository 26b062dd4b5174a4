//! The [`NewtonSystem`] of a Jacobian that is sparse but for a few dense signals:
//! J = J_s + E Gᵀ.
//!
//! A controller that reads the whole chain (the tip PID: its tip, tip velocity and J_ab
//! depend on every angle and rate) makes the rows its outputs enter dense. Dense rows defeat
//! column colouring (every column shares a row with every other), so a coloured
//! finite-difference Jacobian costs a right-hand side per state, O(n²). Here the model names
//! its k ≤ [`MAX_SIGNALS`] signals s(x) (the driven joints' torques, the integrator's rate),
//! where they enter dx (E) and their exact gradients (G, O(n) for a chain). J_s, the
//! Jacobian with the signals held, is found by NaN probes once per run and built by
//! coloured forward differences (a few dozen right-hand sides whatever n); I − c J_s is
//! factorised by faer's supernodal sparse LU (the analysis once per pattern); E Gᵀ enters
//! through the Woodbury identity, with k more sparse solves per factorisation.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::lu::{LuRef, LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par};

use super::structured_newton::NewtonSystem;
use crate::control::JointModes;
use crate::math::Real;

/// Most signals a [`SplitJacobian`] may name.
pub const MAX_SIGNALS: usize = 4;

/// A model's right-hand side split into a sparse part and a few dense signals.
pub trait SplitJacobian: 'static {
    /// Buffers of one evaluation.
    type Workspace;
    /// Length of the state vector.
    fn state_len(&self) -> usize;
    /// A fresh workspace.
    fn split_workspace(&self) -> Self::Workspace;
    /// dx/dt with the signals held at `held`. A NaN in x reaches every entry of dx that
    /// depends on it other than through the signals; with every joint locked
    /// ([`JointModes::all_locked`]) it reaches at least the entries it reaches under any
    /// active pair (the pattern is probed once, that way).
    fn rhs_held(&self, t: Real, x: &[Real], modes: &JointModes, ws: &mut Self::Workspace, held: &[Real], dx: &mut [Real]);
    /// The signals at (t, x): their values into `s`, their gradients into `grad` (`grad[i]`
    /// = ∂s_i/∂x, written in full) and where each enters dx, as (signal, row, weight) into
    /// `enters` (cleared first). Returns how many there are under `modes`.
    fn signals(
        &self,
        t: Real,
        x: &[Real],
        modes: &JointModes,
        ws: &mut Self::Workspace,
        s: &mut [Real; MAX_SIGNALS],
        grad: &mut [Vec<Real>],
        enters: &mut Vec<(usize, usize, Real)>,
    ) -> usize;
}

/// J_s's structure: the Newton matrix I − c J_s in compressed columns (diagonal included),
/// its colouring and its LU analysis.
struct Pattern {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Position of each column's diagonal entry.
    diag: Vec<usize>,
    /// The columns of each colour: columns of one colour share no row of J_s.
    groups: Vec<Vec<usize>>,
    symbolic: Option<SymbolicLu<usize>>,
    sym_mat: SymbolicSparseColMat<usize>,
}

/// [`NewtonSystem`] of a [`SplitJacobian`].
pub struct LowRankNewton<S: SplitJacobian> {
    model: S,
    ws: S::Workspace,
    pattern: Option<Pattern>,
    f0: Vec<Real>,
    xp: Vec<Real>,
    f1: Vec<Real>,
    k: usize,
    grad: Vec<Vec<Real>>,
    enters: Vec<(usize, usize, Real)>,
    /// J_s's entries in the pattern's order (0 on a diagonal J_s lacks).
    js: Vec<Real>,
    /// I − c J_s.
    a: Vec<Real>,
    numeric: NumericLu<usize, Real>,
    c: Real,
    /// W = (I − c J_s)⁻¹ E, one column per signal, and (I − c Gᵀ W)⁻¹.
    w: Vec<Vec<Real>>,
    s_inv: [[Real; MAX_SIGNALS]; MAX_SIGNALS],
    /// The LU's scratch.
    scratch: MemBuffer,
    /// Calls of the held right-hand side: NaN probes and differences.
    evals: u64,
}

impl<S: SplitJacobian> LowRankNewton<S> {
    /// The Newton systems of `model`.
    pub fn new(model: S) -> Self {
        let n = model.state_len();
        Self {
            ws: model.split_workspace(),
            pattern: None,
            f0: vec![0.0; n],
            xp: vec![0.0; n],
            f1: vec![0.0; n],
            k: 0,
            grad: vec![vec![0.0; n]; MAX_SIGNALS],
            enters: Vec::new(),
            js: Vec::new(),
            a: Vec::new(),
            numeric: NumericLu::new(),
            c: 0.0,
            w: vec![vec![0.0; n]; MAX_SIGNALS],
            s_inv: [[0.0; MAX_SIGNALS]; MAX_SIGNALS],
            scratch: MemBuffer::new(StackReq::EMPTY),
            evals: 0,
            model,
        }
    }

    /// J_s's pattern with every joint locked by one NaN probe per state, its colouring and
    /// LU analysis.
    fn probe(&mut self, t: Real, x: &[Real], modes: &JointModes) -> Pattern {
        let n = x.len();
        let modes = &JointModes::all_locked(&modes.theta_lock);
        let held = [0.0; MAX_SIGNALS];
        let mut rows: Vec<Vec<usize>> = Vec::with_capacity(n);
        for j in 0..n {
            self.xp.copy_from_slice(x);
            self.xp[j] = Real::NAN;
            self.model.rhs_held(t, &self.xp, modes, &mut self.ws, &held, &mut self.f1);
            self.evals += 1;
            rows.push((0..n).filter(|&i| self.f1[i].is_nan() || i == j).collect());
        }
        // Greedy colouring: a column takes the first colour none of its rows holds yet.
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut taken: Vec<Vec<bool>> = Vec::new();
        for (j, col) in rows.iter().enumerate() {
            let c = (0..taken.len()).find(|&c| col.iter().all(|&i| !taken[c][i])).unwrap_or(taken.len());
            if c == taken.len() {
                taken.push(vec![false; n]);
                groups.push(Vec::new());
            }
            for &i in col {
                taken[c][i] = true;
            }
            groups[c].push(j);
        }
        let mut col_ptr = vec![0];
        let mut row_idx = Vec::new();
        let mut diag = Vec::with_capacity(n);
        for (j, col) in rows.iter().enumerate() {
            diag.push(row_idx.len() + col.iter().position(|&i| i == j).unwrap_or(0));
            row_idx.extend_from_slice(col);
            col_ptr.push(row_idx.len());
        }
        let sym_mat = SymbolicSparseColMat::new_checked(n, n, col_ptr.clone(), None, row_idx.clone());
        let params = LuSymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL, ..Default::default() };
        let symbolic = factorize_symbolic_lu(sym_mat.as_ref(), params).ok();
        if let Some(sym) = &symbolic {
            let need = StackReq::any_of(&[
                sym.factorize_numeric_lu_scratch::<Real>(Par::Seq, Default::default()),
                sym.solve_in_place_scratch::<Real>(1, Par::Seq),
            ]);
            self.scratch = MemBuffer::new(need);
        }
        Pattern { col_ptr, row_idx, diag, groups, symbolic, sym_mat }
    }

    /// b ← (I − c J_s)⁻¹ b; false if the factorisation is missing or the result not finite.
    fn sparse_solve(&mut self, b: &mut [Real]) -> bool {
        let Some(symbolic) = self.pattern.as_ref().and_then(|p| p.symbolic.as_ref()) else { return false };
        let lu = LuRef::new_unchecked(symbolic, &self.numeric);
        let n = b.len();
        let rhs = MatMut::from_column_major_slice_mut(b, n, 1);
        lu.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut self.scratch));
        b.iter().all(|v| v.is_finite())
    }

    /// Factorises I − c J_s; false if there is no analysis or the matrix is not finite or
    /// singular.
    fn factor_sparse(&mut self, c: Real) -> bool {
        let Some(p) = &self.pattern else { return false };
        let Some(symbolic) = &p.symbolic else { return false };
        self.a.clear();
        self.a.extend(self.js.iter().map(|v| -c * v));
        for &d in &p.diag {
            self.a[d] += 1.0;
        }
        if !self.a.iter().all(|v| v.is_finite()) {
            return false;
        }
        let mat = SparseColMatRef::new(p.sym_mat.as_ref(), &self.a);
        symbolic.factorize_numeric_lu(&mut self.numeric, mat, Par::Seq, MemStack::new(&mut self.scratch), Default::default()).is_ok()
    }

    /// W = (I − c J_s)⁻¹ E, one column per signal; false if a solve fails.
    fn solve_entries(&mut self) -> bool {
        let mut w = std::mem::take(&mut self.w);
        for (s, col) in w.iter_mut().enumerate().take(self.k) {
            col.fill(0.0);
            for &(_, row, weight) in self.enters.iter().filter(|e| e.0 == s) {
                col[row] += weight;
            }
            if !self.sparse_solve(col) {
                self.w = w;
                return false;
            }
        }
        self.w = w;
        true
    }

    /// S⁻¹ with S = I − c Gᵀ W into `s_inv`; false if S is singular.
    fn invert_capacitance(&mut self, c: Real) -> bool {
        let k = self.k;
        let mut m = [[0.0; MAX_SIGNALS]; MAX_SIGNALS];
        for (i, (row, g)) in m.iter_mut().zip(&self.grad).enumerate().take(k) {
            for (j, (v, w)) in row.iter_mut().zip(&self.w).enumerate().take(k) {
                let gw: Real = g.iter().zip(w).map(|(g, v)| g * v).sum();
                *v = if i == j { 1.0 } else { 0.0 } - c * gw;
            }
        }
        let Some(inv) = invert_small(m, k) else { return false };
        for (row, inv_row) in self.s_inv.iter_mut().zip(&inv).take(k) {
            row[..k].copy_from_slice(&inv_row[..k]);
        }
        true
    }
}

/// The inverse of the leading k × k block of `a`, by Gauss–Jordan with partial pivoting
/// (k ≤ [`MAX_SIGNALS`]); `None` if a pivot is zero or not finite.
fn invert_small(a: [[Real; MAX_SIGNALS]; MAX_SIGNALS], k: usize) -> Option<[[Real; MAX_SIGNALS]; MAX_SIGNALS]> {
    let mut m = [[0.0; 2 * MAX_SIGNALS]; MAX_SIGNALS];
    for i in 0..k {
        m[i][..k].copy_from_slice(&a[i][..k]);
        m[i][k + i] = 1.0;
    }
    for col in 0..k {
        let piv = (col..k).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs())).unwrap_or(col);
        m.swap(col, piv);
        let d = m[col][col];
        if !(d.is_finite() && d != 0.0) {
            return None;
        }
        for v in m[col].iter_mut() {
            *v /= d;
        }
        for r in (0..k).filter(|&r| r != col) {
            let f = m[r][col];
            let pivot_row = m[col];
            for (v, pv) in m[r].iter_mut().zip(pivot_row) {
                *v -= f * pv;
            }
        }
    }
    let mut inv = [[0.0; MAX_SIGNALS]; MAX_SIGNALS];
    for i in 0..k {
        inv[i][..k].copy_from_slice(&m[i][k..2 * k]);
    }
    Some(inv)
}

impl<S: SplitJacobian> NewtonSystem for LowRankNewton<S> {
    fn linearise(&mut self, t: Real, x: &[Real], modes: &JointModes) {
        if self.pattern.is_none() {
            self.pattern = Some(self.probe(t, x, modes));
        }
        let mut held = [0.0; MAX_SIGNALS];
        self.k = self.model.signals(t, x, modes, &mut self.ws, &mut held, &mut self.grad, &mut self.enters);
        self.model.rhs_held(t, x, modes, &mut self.ws, &held, &mut self.f0);
        let Some(p) = &self.pattern else { return };
        self.evals += 1 + p.groups.len() as u64;
        self.js.clear();
        self.js.resize(p.row_idx.len(), 0.0);
        // One forward difference per colour, the step scaled as in the dense route.
        for group in &p.groups {
            let xnorm = group.iter().fold(0.0, |a: Real, &j| a.max(x[j].abs()));
            let eps = Real::EPSILON.sqrt() * xnorm.max(1e-6);
            self.xp.copy_from_slice(x);
            for &j in group {
                self.xp[j] += eps;
            }
            self.model.rhs_held(t, &self.xp, modes, &mut self.ws, &held, &mut self.f1);
            for &j in group {
                for e in p.col_ptr[j]..p.col_ptr[j + 1] {
                    let i = p.row_idx[e];
                    self.js[e] = (self.f1[i] - self.f0[i]) / eps;
                }
            }
        }
    }

    fn factor(&mut self, c: Real) -> bool {
        self.c = c;
        self.factor_sparse(c) && self.solve_entries() && self.invert_capacitance(c)
    }

    fn solve(&mut self, b: &mut [Real]) -> bool {
        if !self.sparse_solve(b) {
            return false;
        }
        let k = self.k;
        let mut gy = [0.0; MAX_SIGNALS];
        for (i, g) in gy.iter_mut().enumerate().take(k) {
            *g = self.c * self.grad[i].iter().zip(b.iter()).map(|(g, y)| g * y).sum::<Real>();
        }
        for j in 0..k {
            let coef: Real = (0..k).map(|i| self.s_inv[j][i] * gy[i]).sum();
            for (y, w) in b.iter_mut().zip(&self.w[j]) {
                *y += coef * w;
            }
        }
        b.iter().all(|v| v.is_finite())
    }

    fn rhs_evals(&self) -> u64 {
        self.evals
    }
}

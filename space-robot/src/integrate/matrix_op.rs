//! A fixed matrix as diffsol's linear operator, and a chain-shaped test matrix: what the
//! tests of our LUs factorise.

use diffsol_la::{LinearOp, Matrix, MatrixSparsityRef};

use crate::math::Real;

/// `matrix` as the operator diffsol hands a linear solver.
pub struct MatrixOp<M: Matrix> {
    pub matrix: M,
}

impl<M: Matrix<T = Real>> LinearOp for MatrixOp<M> {
    type T = Real;
    type V = M::V;
    type M = M;
    type C = M::C;

    fn nrows(&self) -> usize {
        self.matrix.nrows()
    }
    fn ncols(&self) -> usize {
        self.matrix.ncols()
    }
    fn context(&self) -> &M::C {
        self.matrix.context()
    }
    fn matrix_inplace(&self, y: &mut M) {
        y.copy_from(&self.matrix);
    }
    fn sparsity(&self) -> Option<M::Sparsity> {
        self.matrix.sparsity().map(|s| s.to_owned())
    }
}

/// The entries of an `n`×`n` matrix shaped like the bond graph's Newton matrix: a band of
/// half-width 2, two dense rows (the driven joints read the whole chain), and 2×2 blocks
/// [[0, 1], [1, 0]] on the diagonal every 7 states, which only pivoting can factorise.
pub fn chain_entries(n: usize) -> Vec<(usize, usize, Real)> {
    // States i and i + 1 of a swapped block (i a multiple of 7).
    let swapped = |i: usize| (i.is_multiple_of(7) && i + 1 < n) || (i % 7 == 1);
    let mut e = Vec::new();
    for i in 0..n {
        for j in i.saturating_sub(2)..(i + 3).min(n) {
            let v = if i == j && swapped(i) {
                0.0
            } else if i == j {
                4.0 + (i % 5) as Real
            } else if swapped(i) && swapped(j) && i / 7 == j / 7 {
                1.0
            } else {
                0.5 + 0.1 * ((i + 2 * j) % 3) as Real
            };
            e.push((i, j, v));
        }
    }
    for row in [n / 3, 2 * n / 3] {
        e.extend((0..n).filter(|j| j.abs_diff(row) > 2).map(|j| (row, j, 0.01 * (j % 4) as Real + 0.001)));
    }
    e
}

/// ‖A x − b‖∞ for the entries of A.
pub fn residual(entries: &[(usize, usize, Real)], x: &[Real], b: &[Real]) -> Real {
    let mut r = b.iter().map(|v| -v).collect::<Vec<_>>();
    for &(i, j, v) in entries {
        r[i] += v * x[j];
    }
    r.iter().fold(0.0, |a: Real, v| a.max(v.abs()))
}

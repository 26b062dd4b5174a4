//! The tests of our dense LU (`partial_pivot_lu.rs`): a chain-shaped matrix (a band, dense rows,
//! zero pivots) as diffsol's linear operator, solved to rounding, and a singular one refused.

use diffsol_la::{LinearOp, LinearSolver, Matrix, MatrixSparsityRef, Vector};

use crate::math::Real;

/// `matrix` as the operator diffsol hands a linear solver.
struct MatrixOp<M: Matrix> {
    matrix: M,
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
fn chain_entries(n: usize) -> Vec<(usize, usize, Real)> {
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
fn residual(entries: &[(usize, usize, Real)], x: &[Real], b: &[Real]) -> Real {
    let mut r = b.iter().map(|v| -v).collect::<Vec<_>>();
    for &(i, j, v) in entries {
        r[i] += v * x[j];
    }
    r.iter().fold(0.0, |a: Real, v| a.max(v.abs()))
}

/// The chain matrix of 150 states as an `M`, with row 40 zeroed when `singular`.
fn chain<M: Matrix<T = Real>>(singular: bool) -> (Vec<(usize, usize, Real)>, MatrixOp<M>)
where
    M::C: Default,
{
    let n = 150;
    let mut entries: Vec<_> = chain_entries(n).into_iter().filter(|&(i, _, _)| !singular || i != 40).collect();
    if singular {
        entries.push((40, 40, 0.0)); // the row stays in the structure, all zero
    }
    let (ij, v) = entries.iter().map(|&(i, j, v)| ((i, j), v)).unzip();
    let matrix = M::try_from_triplets(n, n, ij, v, M::C::default()).expect("valid triplets");
    (entries, MatrixOp { matrix })
}

/// `LS` with the chain matrix (singular or not) factorised, its entries and its size.
fn factorised<M: Matrix<T = Real>, LS: LinearSolver<M>>(singular: bool) -> (Vec<(usize, usize, Real)>, LS, usize)
where
    M::C: Default,
{
    let (entries, a) = chain::<M>(singular);
    let mut lu = LS::default();
    lu.set_sparsity(&a);
    lu.set_linearisation(&a);
    (entries, lu, a.nrows())
}

/// `LS` solves the chain matrix: the residual is at rounding level (entries of order 1–10,
/// |b| ≤ 1: a backward-stable solve leaves about 1e-15).
pub fn check_chain_solve<M: Matrix<T = Real>, LS: LinearSolver<M>>()
where
    M::C: Default,
{
    let (entries, lu, n) = factorised::<M, LS>(false);
    let b: Vec<Real> = (0..n).map(|i| (i as Real * 0.37).sin()).collect();
    let mut x = M::V::from_vec(b.clone(), M::C::default());
    lu.solve_in_place(&mut x).expect("a regular matrix");
    assert!(residual(&entries, &x.clone_as_vec(), &b) < 1e-12);
}

/// `LS` refuses to solve with a singular matrix, without panicking.
pub fn check_singular_is_an_error<M: Matrix<T = Real>, LS: LinearSolver<M>>()
where
    M::C: Default,
{
    let (_, lu, n) = factorised::<M, LS>(true);
    let mut x = M::V::from_vec(vec![1.0; n], M::C::default());
    assert!(lu.solve_in_place(&mut x).is_err());
}

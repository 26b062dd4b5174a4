//! The dense LU of the stiff methods' Newton matrix on large states: faer's blocked LU with
//! partial pivoting.
//!
//! diffsol's own `FaerLU` uses faer's full-pivoting LU, which searches the whole trailing
//! matrix at every step and allocates its factors and scratch at every factorisation and
//! solve; at 96 links it was 44 % of the rigid model's run. Partial pivoting is what LAPACK's
//! `dgetrf` does and is as accurate on these matrices (I − γhJ, diagonally dominant at the
//! step sizes BDF takes). A zero pivot makes the next solve fail (an error diffsol reports)
//! instead of producing infinities.

use std::cell::RefCell;

use diffsol::{FaerContext, FaerMat, FaerVec, LaError, LaLinearOp, Matrix, MatrixCommon, Vector};
use diffsol_la::LinearSolver;
use diffsol_la::error::LinearSolverError;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Conj, Mat, Par};

use crate::math::Real;

/// A [`LinearSolver`] for diffsol's dense faer matrices: partial pivoting, buffers
/// allocated once per run.
#[derive(Default)]
pub struct PartialPivotLu {
    lu: Option<Factors>,
}

struct Factors {
    /// diffsol's matrix, then its packed factors (unit L below the diagonal, U on and above).
    a: FaerMat<Real>,
    lu: Mat<Real>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    /// Whether the last factorisation had no zero pivot.
    ok: bool,
    scratch: RefCell<MemBuffer>,
}

impl LinearSolver<FaerMat<Real>> for PartialPivotLu {
    fn set_sparsity<C: LaLinearOp<T = Real, V = FaerVec<Real>, M = FaerMat<Real>, C = FaerContext>>(&mut self, op: &C) {
        let n = op.nrows();
        let a = FaerMat::new_from_sparsity(n, op.ncols(), op.sparsity(), *op.context());
        let need = StackReq::any_of(&[
            factor::lu_in_place_scratch::<usize, Real>(n, n, Par::Seq, Default::default()),
            solve::solve_in_place_scratch::<usize, Real>(n, 1, Par::Seq),
            solve::solve_transpose_in_place_scratch::<usize, Real>(n, 1, Par::Seq),
        ]);
        self.lu = Some(Factors {
            a,
            lu: Mat::zeros(n, n),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            ok: false,
            scratch: RefCell::new(MemBuffer::new(need)),
        });
    }

    fn set_linearisation<C: LaLinearOp<T = Real, V = FaerVec<Real>, M = FaerMat<Real>, C = FaerContext>>(&mut self, op: &C) {
        let Some(f) = self.lu.as_mut() else { return };
        op.matrix_inplace(&mut f.a);
        f.lu.copy_from(f.a.inner());
        let mut scratch = f.scratch.borrow_mut();
        factor::lu_in_place(f.lu.as_mut(), &mut f.perm, &mut f.perm_inv, Par::Seq, MemStack::new(&mut scratch), Default::default());
        f.ok = (0..f.lu.nrows()).all(|i| f.lu[(i, i)] != 0.0 && f.lu[(i, i)].is_finite());
    }

    fn solve_in_place(&self, x: &mut FaerVec<Real>) -> Result<(), LaError> {
        self.solve(x, false)
    }

    fn solve_transpose_in_place(&self, x: &mut FaerVec<Real>) -> Result<(), LaError> {
        self.solve(x, true)
    }
}

impl PartialPivotLu {
    fn solve(&self, x: &mut FaerVec<Real>, transpose: bool) -> Result<(), LaError> {
        let Some(f) = self.lu.as_ref() else { return Err(LinearSolverError::LuNotInitialized.into()) };
        if !f.ok {
            return Err(LinearSolverError::LuSolveFailed.into());
        }
        let perm = PermRef::new_checked(&f.perm, &f.perm_inv, f.perm.len());
        let mut scratch = f.scratch.borrow_mut();
        let data = x.inner_mut();
        for col in 0..data.ncols() {
            let rhs = data.rb_mut().col_mut(col).as_mat_mut();
            let stack = MemStack::new(&mut scratch);
            if transpose {
                solve::solve_transpose_in_place_with_conj(f.lu.rb(), f.lu.rb(), perm, Conj::No, rhs, Par::Seq, stack);
            } else {
                solve::solve_in_place_with_conj(f.lu.rb(), f.lu.rb(), perm, Conj::No, rhs, Par::Seq, stack);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use diffsol::FaerMat;

    use super::PartialPivotLu;
    use crate::integrate::matrix_op::{check_chain_solve, check_singular_is_an_error};

    #[test]
    fn solves_a_chain_with_dense_rows_and_zero_pivots_to_rounding() {
        check_chain_solve::<FaerMat<f64>, PartialPivotLu>();
    }

    #[test]
    fn a_singular_matrix_is_a_solve_error_not_a_panic() {
        check_singular_is_an_error::<FaerMat<f64>, PartialPivotLu>();
    }
}

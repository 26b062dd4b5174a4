//! The sparse LU of the stiff methods' Newton matrix: faer's supernodal factorisation.
//!
//! diffsol's own `FaerSparseLU` lets faer choose between its simplicial (column by column)
//! and supernodal (dense blocks) numeric factorisations, and on the bond graph's chain it
//! chooses the simplicial one, which was half of a 96-link run. The supernodal one takes
//! 0.80×, 0.68× and 0.45× of the whole run's time at 24, 48 and 96 links. The symbolic
//! analysis (column ordering, structure) is done once per run. A failed analysis, or a zero
//! pivot (faer's numeric LU does not refuse one: the solve comes out non-finite), makes the
//! solve fail (an error diffsol reports) instead of panicking or returning infinities.

use std::cell::RefCell;

use diffsol::{FaerContext, FaerSparseMat, FaerVec, LaError, LaLinearOp, Matrix, MatrixCommon, Vector};
use diffsol_la::LinearSolver;
use diffsol_la::error::LinearSolverError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::lu::{LuRef, LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::{Conj, Par};

use crate::math::Real;

/// A [`LinearSolver`] for diffsol's sparse matrices that always uses faer's supernodal LU.
#[derive(Default)]
pub struct SupernodalLu {
    lu: Option<Factors>,
}

struct Factors {
    a: FaerSparseMat<Real>,
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, Real>,
    /// Whether the last factorisation succeeded.
    ok: bool,
    factor_scratch: MemBuffer,
    solve_scratch: RefCell<MemBuffer>,
}

impl LinearSolver<FaerSparseMat<Real>> for SupernodalLu {
    fn set_sparsity<C: LaLinearOp<T = Real, V = FaerVec<Real>, M = FaerSparseMat<Real>, C = FaerContext>>(&mut self, op: &C) {
        let a = FaerSparseMat::new_from_sparsity(op.nrows(), op.ncols(), op.sparsity(), *op.context());
        let params = LuSymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL, ..Default::default() };
        // A failed analysis (out of memory) leaves no factors: the first solve then fails.
        let Ok(symbolic) = factorize_symbolic_lu(a.inner()[0].symbolic(), params) else {
            self.lu = None;
            return;
        };
        let factor_scratch = MemBuffer::new(symbolic.factorize_numeric_lu_scratch::<Real>(Par::Seq, Default::default()));
        let solve_scratch = RefCell::new(MemBuffer::new(
            symbolic.solve_in_place_scratch::<Real>(1, Par::Seq).or(symbolic.solve_transpose_in_place_scratch::<Real>(1, Par::Seq)),
        ));
        self.lu = Some(Factors { a, symbolic, numeric: NumericLu::new(), ok: false, factor_scratch, solve_scratch });
    }

    fn set_linearisation<C: LaLinearOp<T = Real, V = FaerVec<Real>, M = FaerSparseMat<Real>, C = FaerContext>>(&mut self, op: &C) {
        let Some(f) = self.lu.as_mut() else { return };
        op.matrix_inplace(&mut f.a);
        f.ok = f
            .symbolic
            .factorize_numeric_lu(&mut f.numeric, f.a.inner()[0].rb(), Par::Seq, MemStack::new(&mut f.factor_scratch), Default::default())
            .is_ok();
    }

    fn solve_in_place(&self, x: &mut FaerVec<Real>) -> Result<(), LaError> {
        self.solve(x, false)
    }

    fn solve_transpose_in_place(&self, x: &mut FaerVec<Real>) -> Result<(), LaError> {
        self.solve(x, true)
    }
}

impl SupernodalLu {
    fn solve(&self, x: &mut FaerVec<Real>, transpose: bool) -> Result<(), LaError> {
        let Some(f) = self.lu.as_ref() else { return Err(LinearSolverError::LuNotInitialized.into()) };
        if !f.ok {
            return Err(LinearSolverError::LuSolveFailed.into());
        }
        let lu = LuRef::new_unchecked(&f.symbolic, &f.numeric);
        let mut scratch = f.solve_scratch.borrow_mut();
        let data = x.inner_mut();
        for col in 0..data.ncols() {
            let rhs = data.rb_mut().col_mut(col).as_mat_mut();
            if transpose {
                lu.solve_transpose_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut scratch));
            } else {
                lu.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut scratch));
            }
        }
        // faer's numeric LU does not fail on a zero pivot; the solve then divides by it.
        if (0..data.ncols()).any(|c| data.col(c).iter().any(|v| !v.is_finite())) {
            return Err(LinearSolverError::LuSolveFailed.into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use diffsol::FaerSparseMat;

    use super::SupernodalLu;
    use crate::integrate::matrix_op::{check_chain_solve, check_singular_is_an_error};

    #[test]
    fn solves_a_chain_with_dense_rows_and_zero_pivots_to_rounding() {
        check_chain_solve::<FaerSparseMat<f64>, SupernodalLu>();
    }

    #[test]
    fn a_singular_matrix_is_a_solve_error_not_a_panic() {
        check_singular_is_an_error::<FaerSparseMat<f64>, SupernodalLu>();
    }
}

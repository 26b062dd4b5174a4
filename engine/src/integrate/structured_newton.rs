//! The stiff methods' Newton systems solved by the model, in O(n), without a Jacobian matrix.
//!
//! BDF and ESDIRK34 solve (I − c J) y = b at every Newton iteration, c = h γ. A model whose J
//! is dense (the rigid model's M⁻¹ couples every joint) costs O(n²) right-hand sides per
//! Jacobian and O(n³) per factorisation that way. A model can instead supply a
//! [`NewtonSystem`]: an approximate Jacobian J̃ that keeps the stiff terms, linearised and
//! factorised in its own structure (the rigid model: an articulated-body pass and a rank-2
//! update). Newton's iteration is a modified one in any case (diffsol reuses J over many
//! steps); its convergence test, not J̃, decides accuracy.
//!
//! diffsol builds the Newton matrix itself and hands a linear solver only that matrix. The
//! run therefore gives diffsol a stand-in Jacobian with the one entry [`MARKER`] = 1, from
//! which [`StructuredNewtonLu`] reads c = −A at that entry (diffsol uses its Jacobian for
//! nothing else); the linearisation point reaches the system through the Jacobian–vector
//! product diffsol asks for when it recomputes J. The system of the run lives in a
//! thread-local slot ([`install`]), since diffsol constructs linear solvers by `Default`; a
//! run is integrated on one thread.

use std::cell::RefCell;

use diffsol::{FaerContext, FaerSparseMat, FaerVec, LaError, LaLinearOp, Matrix, MatrixCommon, Vector};
use diffsol_la::LinearSolver;
use diffsol_la::error::LinearSolverError;

use crate::control::JointModes;
use crate::math::Real;

/// (row, column) of the stand-in Jacobian's one entry: off the diagonal, so that the Newton
/// matrix holds −c there exactly.
pub(super) const MARKER: (usize, usize) = (0, 1);

/// A model's Newton systems (I − c J̃) y = b, solved in its own structure.
pub trait NewtonSystem {
    /// Sets the linearisation point of J̃. Called when the integrator recomputes its Jacobian.
    fn linearise(&mut self, t: Real, x: &[Real], modes: &JointModes);
    /// Factorises I − c J̃ at the last linearisation point; false if it is singular or not
    /// finite.
    fn factor(&mut self, c: Real) -> bool;
    /// b ← (I − c J̃)⁻¹ b with the last factorisation; false if the result is not finite.
    fn solve(&mut self, b: &mut [Real]) -> bool;
    /// Right-hand-side evaluations the system has made so far (default none).
    fn rhs_evals(&self) -> u64 {
        0
    }
}

thread_local! {
    static SYSTEM: RefCell<Option<Box<dyn NewtonSystem>>> = const { RefCell::new(None) };
}

/// Makes `system` the current thread's Newton system until the guard drops (the previous
/// one is then restored).
pub(super) fn install(system: Box<dyn NewtonSystem>) -> Installed {
    Installed { previous: SYSTEM.with(|s| s.replace(Some(system))) }
}

/// Restores the previous Newton system on drop.
pub(super) struct Installed {
    previous: Option<Box<dyn NewtonSystem>>,
}

impl Drop for Installed {
    fn drop(&mut self) {
        let previous = self.previous.take();
        SYSTEM.with(|s| s.replace(previous));
    }
}

/// Runs `f` on the current thread's Newton system, if there is one.
pub(super) fn with_system<R>(f: impl FnOnce(&mut dyn NewtonSystem) -> R) -> Option<R> {
    SYSTEM.with(|s| s.borrow_mut().as_mut().map(|sys| f(sys.as_mut())))
}

/// A [`LinearSolver`] that hands diffsol's Newton systems to the thread's [`NewtonSystem`].
#[derive(Default)]
pub struct StructuredNewtonLu {
    /// diffsol's Newton matrix of the stand-in Jacobian.
    a: Option<FaerSparseMat<Real>>,
    /// Whether the last factorisation succeeded.
    ok: bool,
}

impl LinearSolver<FaerSparseMat<Real>> for StructuredNewtonLu {
    fn set_sparsity<C: LaLinearOp<T = Real, V = FaerVec<Real>, M = FaerSparseMat<Real>, C = FaerContext>>(&mut self, op: &C) {
        let a = FaerSparseMat::new_from_sparsity(op.nrows(), op.ncols(), op.sparsity(), *op.context());
        self.a = Some(a);
        self.ok = false;
    }

    fn set_linearisation<C: LaLinearOp<T = Real, V = FaerVec<Real>, M = FaerSparseMat<Real>, C = FaerContext>>(&mut self, op: &C) {
        self.ok = false;
        let Some(a) = self.a.as_mut() else { return };
        op.matrix_inplace(a);
        let (m, (r, c)) = (&a.inner()[0], MARKER);
        let col = m.row_idx_of_col(c).zip(m.val_of_col(c));
        let Some(coefficient) = col.filter(|&(i, _)| i == r).map(|(_, v)| -*v).next() else { return };
        self.ok = coefficient.is_finite() && with_system(|s| s.factor(coefficient)).unwrap_or(false);
    }

    fn solve_in_place(&self, x: &mut FaerVec<Real>) -> Result<(), LaError> {
        if !self.ok {
            return Err(LinearSolverError::LuSolveFailed.into());
        }
        let data = x.inner_mut();
        for col in 0..data.ncols() {
            let b = data.col_as_slice_mut(col);
            if !with_system(|s| s.solve(b)).unwrap_or(false) {
                return Err(LinearSolverError::LuSolveFailed.into());
            }
        }
        Ok(())
    }

    fn solve_transpose_in_place(&self, _x: &mut FaerVec<Real>) -> Result<(), LaError> {
        Err(LinearSolverError::Other("a structured Newton system has no transpose solve".into()).into())
    }
}

//! diffsol's Tsit45, BDF and ESDIRK34, stopped at every switch and sampled by interpolation.

use std::cell::{Cell, RefCell};

use diffsol::{
    FaerMat, FaerSparseMat, FaerVec, NalgebraLU, NalgebraMat, NalgebraVec, NonLinearOp, OdeBuilder, OdeEquations, OdeSolverMethod,
    OdeSolverProblem, OdeSolverStopReason, Op, VectorCommon,
};

use super::method::{Method, Tolerances};
use super::ode_model::{InitialCondition, OdeModel};
use super::recorder::{Recorder, Segment, TIME_EPS};
use super::structured_newton;
use crate::control::JointModes;
use crate::math::Real;
use crate::run::{RunStats, SimulationError};

/// Number of links from which both built-in models supply their own
/// [`OdeModel::newton_system`]. Below, the dense LU of a Jacobian of at most 44 states is as
/// cheap (paired whole-process runs of stage III, own system against dense LU: 1.09× bond
/// graph, 0.98× rigid at 6 links; 0.96× both at 12; 0.89× and 0.90× at 24), and the paper's
/// runs keep their bytes.
pub const NEWTON_SYSTEM_FROM_LINKS: usize = 12;

/// State length from which a dense Jacobian (a model without its own
/// [`OdeModel::newton_system`]) is factorised by faer's blocked partial-pivoting LU
/// (`partial_pivot_lu.rs`) instead of nalgebra's unblocked one (at 200 states nalgebra's LU
/// was 30 % of a run).
pub const FAER_DENSE_FROM: usize = 64;

pub(super) fn run<Mo: OdeModel + ?Sized>(
    m: &Mo,
    ic: &InitialCondition,
    segs: &[Segment],
    method: Method,
    tol: Tolerances,
    rec: &mut Recorder<Mo>,
) -> Result<(RunStats, InitialCondition), SimulationError> {
    let stiff = !matches!(method, Method::Tsit45(_));
    let system = if stiff { m.newton_system() } else { None };
    if let Some(system) = system {
        let _installed = structured_newton::install(system);
        run_structured(m, ic, segs, method, tol, rec, Some(structured_newton::MARKER))
    } else if stiff && m.state_len() >= FAER_DENSE_FROM {
        run_faer_dense(m, ic, segs, method, tol, rec, None)
    } else {
        run_dense(m, ic, segs, method, tol, rec, None)
    }
}

/// One run on diffsol with matrix type `$M` and linear solver `$LS`. With a `marker`, the
/// Jacobian diffsol sees is that one entry and the installed [`structured_newton`] system
/// solves the Newton systems.
macro_rules! run_with {
    ($name:ident, $M:ty, $LS:ty) => {
        fn $name<Mo: OdeModel + ?Sized>(
            m: &Mo,
            ic: &InitialCondition,
            segs: &[Segment],
            method: Method,
            tol: Tolerances,
            rec: &mut Recorder<Mo>,
            marker: Option<(usize, usize)>,
        ) -> Result<(RunStats, InitialCondition), SimulationError> {
            type M = $M;
            type LS = $LS;
            let n = m.state_len();
            let x0 = ic.x.clone();
            let modes = RefCell::new(ic.modes.clone());
            let ws = RefCell::new(m.workspace());
            let rhs_count = Cell::new(0u64);
            // Forward-difference Jacobian–vector products reuse f(x) while x is unchanged.
            let fd = RefCell::new((vec![Real::NAN; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]));
            let rhs = |x: &[Real], _p: &[Real], t: Real, y: &mut [Real]| {
                rhs_count.set(rhs_count.get() + 1);
                m.rhs(t, x, &modes.borrow(), &mut ws.borrow_mut(), y);
            };
            let jac_mul = |x: &[Real], _p: &[Real], t: Real, v: &[Real], y: &mut [Real]| {
                if let Some((r, c)) = marker {
                    // diffsol recomputes its Jacobian at x: the system's linearisation point.
                    // (A NaN in v is diffsol's sparsity probe of the stand-in.)
                    if !v.iter().any(|vi| vi.is_nan()) {
                        structured_newton::with_system(|s| s.linearise(t, x, &modes.borrow()));
                    }
                    y.fill(0.0);
                    y[r] = v[c];
                    return;
                }
                let mut fd = fd.borrow_mut();
                let (x_cached, f0, xp, f1) = &mut *fd;
                let mut ws = ws.borrow_mut();
                let modes = modes.borrow();
                if x_cached.as_slice() != x {
                    x_cached.copy_from_slice(x);
                    m.rhs(t, x, &modes, &mut ws, f0);
                    rhs_count.set(rhs_count.get() + 1);
                }
                let vnorm = v.iter().fold(0.0, |a: Real, b| a.max(b.abs()));
                if vnorm == 0.0 {
                    y.fill(0.0);
                    return;
                }
                let xnorm = x.iter().zip(v).fold(0.0, |a: Real, (xi, vi)| a.max((xi * vi).abs() / vnorm));
                let eps = Real::EPSILON.sqrt() * xnorm.max(1e-6) / vnorm;
                for i in 0..n {
                    xp[i] = x[i] + eps * v[i];
                }
                m.rhs(t, xp, &modes, &mut ws, f1);
                rhs_count.set(rhs_count.get() + 1);
                for i in 0..n {
                    y[i] = (f1[i] - f0[i]) / eps;
                }
            };
            let init = |_p: &[Real], _t: Real, y: &mut [Real]| y.copy_from_slice(&x0);
            let solver_error = |t: Real, e: diffsol::error::DiffsolError| SimulationError::Diverged {
                t,
                variable: "the integrator".into(),
                reason: e.to_string(),
                cause: None,
            };
            let own = || if marker.is_some() { structured_newton::with_system(|s| s.rhs_evals()).unwrap_or(0) } else { 0 };
            let work = Work { evaluations: &|| rhs_count.get() + own(), t0: ic.t, method, per_second: tol.max_rhs_per_second };
            let mut problem = OdeBuilder::<M>::new()
                .t0(ic.t)
                .h0(1e-6)
                .rtol(tol.rtol)
                .atol([tol.atol])
                .rhs_implicit(rhs, jac_mul)
                .init(init, n)
                .build()
                .map_err(|e| solver_error(0.0, e))?;
            problem.ode_options.max_number_timesteps = 100_000_000;
            let stats = match method {
                Method::Bdf(_) => drive(&problem, problem.bdf::<LS>().map_err(|e| solver_error(ic.t, e))?, m, segs, &modes, rec, &work)?,
                Method::Esdirk34(_) => {
                    drive(&problem, problem.esdirk34::<LS>().map_err(|e| solver_error(ic.t, e))?, m, segs, &modes, rec, &work)?
                }
                Method::Tsit45(_) => drive(&problem, problem.tsit45().map_err(|e| solver_error(ic.t, e))?, m, segs, &modes, rec, &work)?,
                Method::Rk4 { .. } => unreachable!("RK4 is not a diffsol method"),
            };
            let (mut stats, t_end, x_end) = stats;
            stats.rhs_evals = (work.evaluations)();
            stats.jacobian_evals = problem.eqn.rhs().statistics().number_of_matrix_evals as u64;
            Ok((stats, InitialCondition { t: t_end, x: x_end, modes: modes.into_inner() }))
        }
    };
}

run_with!(run_dense, NalgebraMat<Real>, NalgebraLU<Real>);
run_with!(run_faer_dense, FaerMat<Real>, super::partial_pivot_lu::PartialPivotLu);
run_with!(run_structured, FaerSparseMat<Real>, structured_newton::StructuredNewtonLu);

/// What a run has spent: its evaluations so far, from its start `t0`.
struct Work<'w> {
    evaluations: &'w dyn Fn() -> u64,
    t0: Real,
    method: Method,
    /// Evaluations per simulated second allowed ([`Tolerances::max_rhs_per_second`]).
    per_second: u64,
}

impl Work<'_> {
    /// Fails once the evaluations exceed the budget × (t − t0 + 1 s).
    fn check(&self, t: Real) -> Result<(), SimulationError> {
        let per_second = self.per_second;
        let evaluations = (self.evaluations)();
        if (evaluations as Real) <= per_second as Real * (t - self.t0 + 1.0) {
            return Ok(());
        }
        Err(SimulationError::OverBudget { t, method: self.method.label(), evaluations, per_second, cause: None })
    }
}

fn drive<'a, Eqn, S, Mo>(
    problem: &'a OdeSolverProblem<Eqn>,
    mut solver: S,
    m: &Mo,
    segs: &[Segment],
    modes: &RefCell<JointModes>,
    rec: &mut Recorder<Mo>,
    work: &Work,
) -> Result<(RunStats, Real, Vec<Real>), SimulationError>
where
    Eqn: OdeEquations<T = Real> + 'a,
    Eqn::V: HostSlice,
    S: OdeSolverMethod<'a, Eqn>,
    Mo: OdeModel + ?Sized,
{
    let mut buf = solver.state().y.clone();
    for &(t_end, switch, last) in segs {
        if let Some(pair) = switch {
            let q = m.joint_angles(slice(solver.state().y));
            modes.borrow_mut().switch_to(pair, &q);
            let st = solver.state_mut();
            problem.eqn.rhs().call_inplace(st.y, *st.t, st.dy);
        }
        // Samples at the segment's start (a switch already shows the new pair).
        while let Some(s) = rec.due(solver.state().t, true) {
            rec.record(s, slice(solver.state().y), &modes.borrow())?;
        }
        solver.set_stop_time(t_end).map_err(|e| diverged(&solver, e, switch))?;
        let mut first = true;
        loop {
            let reason = solver.step().map_err(|e| diverged(&solver, e, switch.filter(|_| first)))?;
            first = false;
            let t = solver.state().t;
            work.check(t)?;
            m.check_state(t, slice(solver.state().y))?;
            while let Some(s) = rec.due(t, last || t < t_end - TIME_EPS).filter(|&s| s < t_end - TIME_EPS || last) {
                solver.interpolate_inplace(s.min(t), &mut buf).map_err(|e| diverged(&solver, e, None))?;
                rec.record(s, slice(&buf), &modes.borrow())?;
            }
            if reason == OdeSolverStopReason::TstopReached {
                break;
            }
        }
    }
    let s = solver.get_statistics();
    let stats = RunStats { steps: s.number_of_steps as u64, rejected_steps: s.number_of_error_test_failures as u64, ..RunStats::default() };
    Ok((stats, solver.state().t, slice(solver.state().y).to_vec()))
}

/// A solver failure as a divergence of the integrator at its last good time; `switch`: the
/// pair switched to just before, when it failed on the first step after a switch. (Which
/// state entry is to blame cannot be told from a failed Newton iteration: the cause is
/// named by the model's time scales, [`SimulationError::with_cause`].)
fn diverged<'a, Eqn, S>(solver: &S, e: diffsol::error::DiffsolError, switch: Option<[usize; 2]>) -> SimulationError
where
    Eqn: OdeEquations<T = Real> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let at = switch
        .map_or(String::new(), |[a, b]| format!(" (on the first step after the switch to pair {a}-{b}, which locks every other joint)"));
    SimulationError::Diverged { t: solver.state().t, variable: "the integrator".into(), reason: format!("{e}{at}"), cause: None }
}

/// A diffsol vector's entries.
fn slice<V: HostSlice>(v: &V) -> &[Real] {
    v.host_slice()
}

/// A diffsol host vector read as a slice.
trait HostSlice {
    fn host_slice(&self) -> &[Real];
}

impl HostSlice for NalgebraVec<Real> {
    fn host_slice(&self) -> &[Real] {
        self.inner().as_slice()
    }
}

impl HostSlice for FaerVec<Real> {
    fn host_slice(&self) -> &[Real] {
        self.inner().col_as_slice(0)
    }
}

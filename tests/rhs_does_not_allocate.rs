//! Guards the rule that a model's right-hand side allocates nothing: a counting global
//! allocator sees no allocation across many evaluations at varied states and modes, for every
//! ODE model of the workspace, through the shared driver's trait.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use space_robot::Scenario;
use space_robot::control::JointModes;
use space_robot::integrate::OdeModel;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations in 10 000 right-hand sides of `m`, alternating an active pair and all locked,
/// every state entry nudged in turn.
fn allocations_in<M: OdeModel>(m: &M) -> usize {
    let mut ws = m.workspace();
    let mut x = m.initial_state();
    let mut dx = vec![0.0; x.len()];
    let q0 = &m.model().robot.initial_q;
    let modes = [JointModes::initial([1, 4], q0), JointModes::all_locked(q0)];
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for k in 0..10_000 {
        let i = k % x.len();
        x[i] += 1e-3;
        m.rhs(k as f64 * 0.007, &x, &modes[k % 2], &mut ws, &mut dx);
    }
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(dx.iter().all(|v| v.is_finite()));
    after - before
}

#[test]
fn every_ode_model_rhs_allocates_nothing() {
    let s = Scenario::paper();
    assert_eq!(allocations_in(&bondgraph_model::BondGraphModel::new(&s)), 0, "bond graph");
    assert_eq!(allocations_in(&rigid_model::RigidModel::new(&s)), 0, "rigid");
}

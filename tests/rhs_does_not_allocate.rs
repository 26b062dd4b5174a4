//! Guards the rule that a model's right-hand side allocates nothing: a counting global
//! allocator sees no allocation across many evaluations at varied states and modes, for every
//! ODE model of the workspace, through the shared driver's trait. The count is per thread, so
//! the test harness's own threads cannot show up in it.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use engine::integrate::OdeModel;
use space_robot::Scenario;
use space_robot::control::JointModes;

struct Counting;
thread_local! {
    /// Allocations made by this thread (a const initialiser: reading it never allocates).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // During thread teardown the slot may be gone; such allocations are not the test's.
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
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
    let before = allocations();
    for k in 0..10_000 {
        let i = k % x.len();
        x[i] += 1e-3;
        m.rhs(k as f64 * 0.007, &x, &modes[k % 2], &mut ws, &mut dx);
    }
    let after = allocations();
    assert!(dx.iter().all(|v| v.is_finite()));
    after - before
}

#[test]
fn every_ode_model_rhs_allocates_nothing() {
    // The counter sees this thread's allocations at all.
    let before = allocations();
    std::hint::black_box(vec![0u8; 16]);
    assert!(allocations() > before, "the counting allocator is not in use");
    let s = Scenario::paper();
    assert_eq!(allocations_in(&bondgraph_model::BondGraphModel::new(&s)), 0, "bond graph");
    assert_eq!(allocations_in(&rigid_model::RigidModel::new(&s)), 0, "rigid");
}

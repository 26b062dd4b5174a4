//! Guards the rule that the rigid model's right-hand side allocates nothing: a counting global
//! allocator sees no allocation across many evaluations at varied states and modes.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::schedule::JointModes;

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

#[test]
fn rhs_allocates_nothing() {
    let m = RigidModel::new(&Scenario::paper());
    let mut ws = m.workspace();
    let mut x = m.initial_state();
    let mut dx = vec![0.0; x.len()];
    let modes = [JointModes::initial([1, 4], &m.model.robot.initial_q), JointModes::all_locked(&m.model.robot.initial_q)];
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for k in 0..10_000 {
        let t = k as f64 * 0.007;
        x[k % 20] += 1e-3; // vary coordinates, rates, momenta
        m.rhs(t, &x, &modes[k % 2], &mut ws, &mut dx);
    }
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert_eq!(after - before, 0, "{} allocations in 10 000 right-hand sides", after - before);
    assert!(dx.iter().all(|v| v.is_finite()));
}

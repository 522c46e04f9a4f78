//! Holding a decision (the CPG at 50 Hz, the PID and the physics at 1 kHz,
//! the IMU) allocates nothing: counted by a global allocator that tallies
//! every allocation of the test's own thread.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use slither_gait::{CpgParams, GaitConfig};
use slither_sim::SimConfig;
use slither_task::{NoObserver, Robot};

struct Counting;

thread_local! {
    // Per thread: the test harness runs other tests on other threads.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn holding_a_decision_allocates_nothing() {
    let mut robot = Robot::new(&SimConfig::default(), &GaitConfig::default(), vec![]).unwrap();
    robot.settle(0.5).unwrap();
    robot.hold(CpgParams::SIDEWIND, 2.0, &mut NoObserver).unwrap();
    let before = allocations();
    for _ in 0..3 {
        robot.hold(CpgParams::SIDEWIND, 2.0, &mut NoObserver).unwrap();
    }
    let during = allocations() - before;
    assert_eq!(during, 0, "{during} allocations in 3 decisions of 2 s");
    // The counter itself counts.
    let v: Vec<u64> = Vec::with_capacity(8);
    std::hint::black_box(&v);
    assert!(allocations() > before + during);
}

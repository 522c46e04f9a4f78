//! Holding a decision (the CPG at 50 Hz, the PID and the physics at 1 kHz,
//! the IMU) allocates nothing: counted by a global allocator that tallies
//! every allocation of the test's own thread.

#[path = "../../sim/tests/support/counting.rs"]
mod counting;

use counting::allocations;

use slither_gait::{CpgParams, GaitConfig};
use slither_sim::SimConfig;
use slither_task::{NoObserver, Robot};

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

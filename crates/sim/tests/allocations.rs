//! The physics step allocates nothing: every buffer it needs lives in the
//! simulation, made once (counted by a global allocator that tallies every
//! allocation of this test binary).

#[path = "support/counting.rs"]
mod counting;

use counting::allocations;

use slither_sim::{Sim, SimConfig, WallBox};

fn allocations_in(steps: usize, sim: &mut Sim, torques: &[f64]) -> usize {
    let before = allocations();
    for _ in 0..steps {
        sim.step(torques).unwrap();
    }
    allocations() - before
}

#[test]
fn the_counter_counts() {
    let before = allocations();
    let v: Vec<u64> = Vec::with_capacity(8);
    std::hint::black_box(&v);
    assert!(allocations() > before);
}

#[test]
fn a_physics_step_allocates_nothing_on_flat_ground_among_walls_and_on_terrain() {
    let walls = vec![WallBox::block([-0.5, 0.2], [2.5, 0.3], 1.0), WallBox::block([-0.5, -0.3], [2.5, -0.2], 1.0)];
    let terrains = ["flat", "rough:0.03+patches:0.3-1.0"];
    for terrain in terrains {
        let cfg = SimConfig { terrain: terrain.parse().unwrap(), ..SimConfig::default() };
        let mut sim = Sim::new(cfg, walls.clone()).unwrap();
        let torques: Vec<f64> = (0..sim.model().n_joints()).map(|j| if j % 2 == 0 { 2.0 } else { -2.0 }).collect();
        // Warm up: the body falls onto the ground and touches the walls.
        allocations_in(500, &mut sim, &torques);
        let during = allocations_in(2000, &mut sim, &torques);
        assert_eq!(during, 0, "{terrain}: {during} allocations in 2,000 steps");
    }
}

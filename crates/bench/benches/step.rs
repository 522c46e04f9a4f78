//! One physics step under the benchmarks' travelling-wave PD drive, on flat
//! ground and among the walls of a 20×20 maze.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use slither_sim::bench::sweep_torques;
use slither_sim::{Sim, SimConfig};

fn step(c: &mut Criterion) {
    let maze = slither_plan::Maze::kruskal(20, 20, 7, slither_plan::MazeConfig::default());
    let (x, y) = maze.cell_centre(10, 10);
    for (name, walls, (x, y)) in
        [("step/flat", vec![], (0.0, 0.0)), ("step/maze-20x20", slither_nav::maze_walls(&maze), (x + 0.6, y + 1.0))]
    {
        let mut sim = Sim::new(SimConfig::default(), walls).expect("the default robot builds");
        sim.place_lying(x, y, 0.0);
        let mut torques = vec![0.0; sim.model().n_joints()];
        for _ in 0..500 {
            sweep_torques(&sim, &mut torques);
            sim.step(&torques).expect("the drive does not diverge");
        }
        // The drive is computed outside the timing, as `slither bench sim` does.
        c.bench_function(name, |b| {
            b.iter_custom(|steps| {
                let mut elapsed = Duration::ZERO;
                for _ in 0..steps {
                    sweep_torques(&sim, &mut torques);
                    let start = Instant::now();
                    sim.step(black_box(&torques)).expect("the drive does not diverge");
                    elapsed += start.elapsed();
                }
                elapsed
            })
        });
    }
}

criterion_group!(benches, step);
criterion_main!(benches);

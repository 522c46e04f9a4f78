//! Timing for `slither bench plan` (SPEC §7): maze generation and inflated
//! A* on grids of the SPEC's size, medians of 9 runs.

use std::fmt::Write as _;
use std::time::Instant;

use serde::Serialize;

use crate::{Maze, MazeConfig, OccupancyGrid, PlanConfig, inflate, plan_on};

/// One grid's timings.
#[derive(Clone, Copy, Debug)]
pub struct GridTiming {
    /// Grid side, cells.
    pub side_cells: usize,
    /// Maze side the grid was rasterised from, cells.
    pub maze_side: usize,
    /// Median inflation time, ms.
    pub inflate_ms: f64,
    /// Median A* time corner to corner, ms.
    pub astar_ms: f64,
    /// Length of the path, m.
    pub path_m: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time_ms(f: &mut dyn FnMut()) -> f64 {
    let s = Instant::now();
    f();
    s.elapsed().as_secs_f64() * 1e3
}

/// Median time to generate a 50×50 Kruskal maze with its wall rectangles, ms.
pub fn maze_ms() -> f64 {
    median((0..9).map(|k| time_ms(&mut || drop(Maze::kruskal(50, 50, k, MazeConfig::default()).wall_rects()))).collect())
}

/// Inflation and A* corner to corner through an `n`×`n` maze rasterised
/// at 0.1 m (33 gives the SPEC's ≈1000×1000 grid).
pub fn grid_timing(n: usize) -> GridTiming {
    let cfg = PlanConfig::default();
    let maze = Maze::kruskal(n, n, 1, MazeConfig::default());
    let grid = OccupancyGrid::from_maze(&maze, 0.1);
    let inflate_ms = median((0..9).map(|_| time_ms(&mut || drop(inflate(&grid, &cfg)))).collect());
    let costs = inflate(&grid, &cfg);
    let (s, g) = (maze.cell_centre(0, 0), maze.cell_centre(n - 1, n - 1));
    let mut path_m = f64::NAN;
    let astar_ms = median(
        (0..9).map(|_| time_ms(&mut || path_m = plan_on(&grid, &costs, s, g, &cfg).map(|p| p.length_m).unwrap_or(f64::NAN))).collect(),
    );
    GridTiming { side_cells: grid.width, maze_side: n, inflate_ms, astar_ms, path_m }
}

/// `slither bench plan`'s figures: A* corner to corner through a 33×33 maze
/// (991×991 cells at 0.1 m: the SPEC's 1000×1000 grid) and a 40×40 one
/// (1201×1201), and a 50×50 maze's generation.
#[derive(Clone, Debug, Serialize)]
pub struct PlanBench {
    /// A* on the ≈1000×1000 grid, ms (SPEC §7).
    pub astar_ms: f64,
    /// Inflating that grid, ms.
    pub inflate_ms: f64,
    /// A* on the 1201×1201 grid, ms.
    pub astar_1201_ms: f64,
    /// A 50×50 Kruskal maze with its wall rectangles, ms (SPEC §7).
    pub maze_ms: f64,
    /// Both grids' timings.
    #[serde(skip)]
    pub grids: Vec<GridTiming>,
}

impl PlanBench {
    /// Runs every timing (medians of 9 runs each).
    pub fn run() -> PlanBench {
        let maze_ms = maze_ms();
        let grids: Vec<GridTiming> = [33, 40].into_iter().map(grid_timing).collect();
        PlanBench { astar_ms: grids[0].astar_ms, inflate_ms: grids[0].inflate_ms, astar_1201_ms: grids[1].astar_ms, maze_ms, grids }
    }

    /// The report for people, a line each.
    pub fn text(&self) -> String {
        let mut text = String::new();
        for t in &self.grids {
            let _ = writeln!(
                text,
                "grid {0}×{0} ({1}×{1} maze at 0.1 m): inflation {2:.1} ms, A* corner to corner {3:.1} ms ({4:.0} m path)",
                t.side_cells, t.maze_side, t.inflate_ms, t.astar_ms, t.path_m
            );
        }
        let _ = writeln!(text, "maze 50×50 (Kruskal + walls): {:.2} ms", self.maze_ms);
        text
    }
}

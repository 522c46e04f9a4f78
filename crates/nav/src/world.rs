//! Worlds to navigate: planner geometry as simulator walls, mazes and map
//! files as one [`World`], random start/goal pairs in it.

use std::path::Path;

use anyhow::Context;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use slither_plan::planner::random_free_point;
use slither_plan::{Cell, Maze, MazeConfig, OccupancyGrid, PlanConfig, inflate, load_map};
use slither_sim::WallBox;

/// A map to navigate: its occupancy grid, the simulator's walls, and for a
/// maze the maze itself.
#[derive(Clone, Debug)]
pub struct World {
    /// What the planner sees.
    pub grid: OccupancyGrid,
    /// What the robot touches.
    pub walls: Vec<WallBox>,
    /// The maze, when the world is one.
    pub maze: Option<Maze>,
    /// A name for people ("5×4 maze, seed 3", a map file's path).
    pub label: String,
}

impl World {
    /// A `width` × `height` Kruskal maze (SPEC §5) with walls `wall_height_m` tall.
    pub fn maze(width: usize, height: usize, seed: u64, wall_height_m: f64) -> World {
        let maze = Maze::kruskal(width, height, seed, MazeConfig { wall_height_m, ..MazeConfig::default() });
        World::from_maze(maze, World::maze_label(width, height, seed))
    }

    /// How a maze world is named for people ("5×4 maze, seed 3").
    pub fn maze_label(width: usize, height: usize, seed: u64) -> String {
        format!("{width}×{height} maze, seed {seed}")
    }

    /// A world made of an existing maze.
    pub fn from_maze(maze: Maze, label: String) -> World {
        World { grid: OccupancyGrid::from_maze(&maze, 0.1), walls: maze_walls(&maze), label, maze: Some(maze) }
    }

    /// A ROS map file (YAML + image); occupied and unknown cells become walls.
    pub fn map(yaml_path: &Path, wall_height_m: f64) -> anyhow::Result<World> {
        let grid = load_map(yaml_path)?;
        Ok(World::from_grid(grid, wall_height_m, yaml_path.display().to_string()))
    }

    /// A world made of an occupancy grid.
    pub fn from_grid(grid: OccupancyGrid, wall_height_m: f64, label: String) -> World {
        World { walls: grid_walls(&grid, wall_height_m), grid, maze: None, label }
    }

    /// Random distinct start and goal for `seed`: maze cell centres, or free
    /// points of a map (clear of walls by the planner's inflation `plan`).
    pub fn random_endpoints(&self, seed: u64, plan: &PlanConfig) -> anyhow::Result<((f64, f64), (f64, f64))> {
        let mut rng = StdRng::seed_from_u64(seed ^ 0x57A2_7600);
        match &self.maze {
            Some(m) => {
                let n = m.width * m.height;
                anyhow::ensure!(n >= 2, "a maze needs at least 2 cells to have a start and a goal");
                let s = rng.random_range(0..n);
                let mut g = rng.random_range(0..n - 1);
                if g >= s {
                    g += 1;
                }
                Ok((m.cell_centre(s % m.width, s / m.width), m.cell_centre(g % m.width, g / m.width)))
            }
            None => {
                let costs = inflate(&self.grid, plan);
                let a = random_free_point(&self.grid, &costs, rng.random()).context("the map has no free space to navigate in")?;
                let b = random_free_point(&self.grid, &costs, rng.random()).context("the map has no free space to navigate in")?;
                Ok((a, b))
            }
        }
    }

    /// The default route: a maze's corner cells, else `random_endpoints`.
    pub fn default_endpoints(&self, seed: u64, plan: &PlanConfig) -> anyhow::Result<((f64, f64), (f64, f64))> {
        match &self.maze {
            Some(m) => Ok((m.cell_centre(0, 0), m.cell_centre(m.width - 1, m.height - 1))),
            None => self.random_endpoints(seed, plan),
        }
    }
}

/// The maze's walls as the simulator's boxes.
pub fn maze_walls(maze: &Maze) -> Vec<WallBox> {
    maze.wall_rects().into_iter().map(|r| WallBox { min: r.min, max: r.max, height_m: maze.config.wall_height_m }).collect()
}

/// The obstacles (occupied and unknown cells) of a map as boxes: runs of
/// cells along each row, merged with identical runs in the rows above, so
/// a wall drawn in a map becomes a handful of boxes, not one per cell.
pub fn grid_walls(grid: &OccupancyGrid, height_m: f64) -> Vec<WallBox> {
    let res = grid.resolution_m;
    // Open boxes keyed by their column span, growing upward row by row.
    let mut open: std::collections::HashMap<(usize, usize), (usize, usize)> = Default::default(); // span → (first row, last row)
    let mut done = Vec::new();
    let close = |span: (usize, usize), rows: (usize, usize), done: &mut Vec<WallBox>| {
        done.push(WallBox {
            min: [grid.origin[0] + span.0 as f64 * res, grid.origin[1] + rows.0 as f64 * res],
            max: [grid.origin[0] + span.1 as f64 * res, grid.origin[1] + (rows.1 + 1) as f64 * res],
            height_m,
        });
    };
    for j in 0..grid.height {
        let mut spans = Vec::new();
        let mut i = 0;
        while i < grid.width {
            if grid.get(i, j) == Cell::Free {
                i += 1;
                continue;
            }
            let s = i;
            while i < grid.width && grid.get(i, j) != Cell::Free {
                i += 1;
            }
            spans.push((s, i));
        }
        let mut next = std::collections::HashMap::new();
        for span in spans {
            let rows = open.remove(&span).map(|(first, _)| (first, j)).unwrap_or((j, j));
            next.insert(span, rows);
        }
        for (span, rows) in open.drain() {
            close(span, rows, &mut done);
        }
        open = next;
    }
    let mut rest: Vec<_> = open.into_iter().collect();
    rest.sort();
    for (span, rows) in rest {
        close(span, rows, &mut done);
    }
    // HashMap order is not deterministic: sort for reproducible runs.
    done.sort_by(|a, b| a.min.partial_cmp(&b.min).unwrap_or(std::cmp::Ordering::Equal));
    done
}

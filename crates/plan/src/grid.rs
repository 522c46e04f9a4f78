//! Occupancy grids: cells of a fixed resolution, free, occupied or unknown.

use serde::{Deserialize, Serialize};

use crate::maze::{Maze, Rect};

/// What is known about one cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cell {
    /// Known free.
    Free,
    /// Known occupied.
    Occupied,
    /// Not observed; planning treats it as occupied.
    Unknown,
}

/// A 2-D occupancy grid. Cell (i, j) covers
/// [origin.x + i·res, origin.x + (i+1)·res] × [origin.y + j·res, …]; row j = 0
/// is the lowest y (image files store the top row first).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OccupancyGrid {
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
    /// Cell size, m.
    pub resolution_m: f64,
    /// World position of the corner of cell (0, 0), m.
    pub origin: [f64; 2],
    /// Row-major cells, `cells[j · width + i]`.
    pub cells: Vec<Cell>,
}

impl OccupancyGrid {
    /// All-free grid.
    pub fn new(width: usize, height: usize, resolution_m: f64, origin: [f64; 2]) -> Self {
        OccupancyGrid { width, height, resolution_m, origin, cells: vec![Cell::Free; width * height] }
    }

    /// Rasterises a maze's walls at `resolution_m`: a cell is occupied when its
    /// centre lies inside a wall. The grid covers the maze exactly.
    pub fn from_maze(maze: &Maze, resolution_m: f64) -> Self {
        let (w, h) = maze.extent_m();
        let half = maze.config.wall_thickness_m / 2.0;
        let origin = [-half, -half];
        let nx = ((w + 2.0 * half) / resolution_m).ceil() as usize;
        let ny = ((h + 2.0 * half) / resolution_m).ceil() as usize;
        let mut grid = OccupancyGrid::new(nx, ny, resolution_m, origin);
        for r in maze.wall_rects() {
            grid.fill_rect(&r, Cell::Occupied);
        }
        grid
    }

    /// Sets every cell whose centre lies in `r`.
    pub fn fill_rect(&mut self, r: &Rect, value: Cell) {
        let res = self.resolution_m;
        let lo_i = ((r.min[0] - self.origin[0]) / res - 0.5).ceil().max(0.0) as usize;
        let lo_j = ((r.min[1] - self.origin[1]) / res - 0.5).ceil().max(0.0) as usize;
        let hi_i = ((r.max[0] - self.origin[0]) / res - 0.5).floor();
        let hi_j = ((r.max[1] - self.origin[1]) / res - 0.5).floor();
        if hi_i < 0.0 || hi_j < 0.0 {
            return;
        }
        let hi_i = (hi_i as usize).min(self.width.saturating_sub(1));
        let hi_j = (hi_j as usize).min(self.height.saturating_sub(1));
        for j in lo_j..=hi_j {
            for i in lo_i..=hi_i {
                self.cells[j * self.width + i] = value;
            }
        }
    }

    /// Sets every cell whose centre lies in the disc of `radius_m` about `centre`.
    pub fn fill_disc(&mut self, centre: [f64; 2], radius_m: f64, value: Cell) {
        let res = self.resolution_m;
        let lo = |k: usize| ((centre[k] - radius_m - self.origin[k]) / res - 0.5).ceil().max(0.0) as usize;
        let hi =
            |k: usize, n: usize| (((centre[k] + radius_m - self.origin[k]) / res - 0.5).floor().max(-1.0) + 1.0).min(n as f64) as usize;
        for j in lo(1)..hi(1, self.height) {
            for i in lo(0)..hi(0, self.width) {
                let (x, y) = self.cell_centre(i, j);
                if (x - centre[0]).powi(2) + (y - centre[1]).powi(2) <= radius_m * radius_m {
                    self.cells[j * self.width + i] = value;
                }
            }
        }
    }

    /// The cell at (i, j).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> Cell {
        self.cells[j * self.width + i]
    }

    /// Cell containing a world point, if inside the grid.
    pub fn world_to_cell(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let fi = (x - self.origin[0]) / self.resolution_m;
        let fj = (y - self.origin[1]) / self.resolution_m;
        if fi >= 0.0 && fj >= 0.0 && (fi as usize) < self.width && (fj as usize) < self.height {
            Some((fi as usize, fj as usize))
        } else {
            None
        }
    }

    /// World position of a cell's centre, m.
    pub fn cell_centre(&self, i: usize, j: usize) -> (f64, f64) {
        (self.origin[0] + (i as f64 + 0.5) * self.resolution_m, self.origin[1] + (j as f64 + 0.5) * self.resolution_m)
    }

    /// Size of the grid, m.
    pub fn extent_m(&self) -> (f64, f64) {
        (self.width as f64 * self.resolution_m, self.height as f64 * self.resolution_m)
    }
}

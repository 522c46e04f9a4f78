//! Perfect mazes of W×H cells: a random spanning tree of the cell grid by
//! Kruskal's algorithm (the `pathfinding` crate's) over random edge weights.

use pathfinding::undirected::kruskal::kruskal_indices;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Maze geometry (SPEC §5 defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeConfig {
    /// Cell size, m.
    pub cell_m: f64,
    /// Wall thickness, m.
    pub wall_thickness_m: f64,
    /// Wall height, m.
    pub wall_height_m: f64,
}

impl Default for MazeConfig {
    fn default() -> Self {
        Self { cell_m: 3.0, wall_thickness_m: 0.1, wall_height_m: 1.0 }
    }
}

/// An axis-aligned rectangle in the plane, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// Minimum corner (x, y).
    pub min: [f64; 2],
    /// Maximum corner (x, y).
    pub max: [f64; 2],
}

/// A maze as cell-wall data. Cell (x, y) spans [x·c, (x+1)·c] × [y·c, (y+1)·c].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Maze {
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
    /// Geometry.
    pub config: MazeConfig,
    /// `open_east[y·W + x]`: passage between (x, y) and (x+1, y).
    pub open_east: Vec<bool>,
    /// `open_north[y·W + x]`: passage between (x, y) and (x, y+1).
    pub open_north: Vec<bool>,
}

impl Maze {
    /// A perfect maze drawn from `seed`: the minimum spanning tree of the
    /// grid graph under uniformly random edge weights.
    pub fn kruskal(width: usize, height: usize, seed: u64, config: MazeConfig) -> Maze {
        assert!(width > 0 && height > 0, "a maze needs at least one cell");
        let mut rng = StdRng::seed_from_u64(seed);
        let index = |x: usize, y: usize| y * width + x;
        let mut edges = Vec::with_capacity(2 * width * height);
        for y in 0..height {
            for x in 0..width {
                if x + 1 < width {
                    edges.push((index(x, y), index(x + 1, y), rng.random::<u64>()));
                }
                if y + 1 < height {
                    edges.push((index(x, y), index(x, y + 1), rng.random::<u64>()));
                }
            }
        }
        let mut maze = Maze { width, height, config, open_east: vec![false; width * height], open_north: vec![false; width * height] };
        for (a, b, _) in kruskal_indices(width * height, &edges) {
            let (lo, hi) = (a.min(b), a.max(b));
            if hi == lo + width {
                maze.open_north[lo] = true;
            } else {
                maze.open_east[lo] = true;
            }
        }
        maze
    }

    /// Size of the maze, m.
    pub fn extent_m(&self) -> (f64, f64) {
        (self.width as f64 * self.config.cell_m, self.height as f64 * self.config.cell_m)
    }

    /// Centre of cell (x, y), m.
    pub fn cell_centre(&self, x: usize, y: usize) -> (f64, f64) {
        let c = self.config.cell_m;
        ((x as f64 + 0.5) * c, (y as f64 + 0.5) * c)
    }

    /// Number of passages between cells.
    pub fn passages(&self) -> usize {
        self.open_east.iter().chain(&self.open_north).filter(|&&o| o).count()
    }

    /// The open neighbours of cell (x, y).
    pub fn neighbours(&self, x: usize, y: usize) -> Vec<(usize, usize)> {
        let w = self.width;
        let mut out = Vec::with_capacity(4);
        if x + 1 < w && self.open_east[y * w + x] {
            out.push((x + 1, y));
        }
        if x > 0 && self.open_east[y * w + x - 1] {
            out.push((x - 1, y));
        }
        if y + 1 < self.height && self.open_north[y * w + x] {
            out.push((x, y + 1));
        }
        if y > 0 && self.open_north[(y - 1) * w + x] {
            out.push((x, y - 1));
        }
        out
    }

    /// The walls as rectangles, collinear runs merged: the outer wall closed,
    /// inner walls wherever there is no passage. Each run overlaps its end
    /// corners by half the thickness so corners are solid.
    pub fn wall_rects(&self) -> Vec<Rect> {
        let c = self.config.cell_m;
        let h = self.config.wall_thickness_m / 2.0;
        let (w, ht) = (self.width, self.height);
        let mut rects = Vec::new();
        // Horizontal walls on the line y = j·c, segment i spans x ∈ [i·c, (i+1)·c].
        for j in 0..=ht {
            let closed = |i: usize| j == 0 || j == ht || !self.open_north[(j - 1) * w + i];
            push_runs(w, closed, |a, b| {
                rects.push(Rect { min: [a as f64 * c - h, j as f64 * c - h], max: [b as f64 * c + h, j as f64 * c + h] })
            });
        }
        // Vertical walls on the line x = i·c.
        for i in 0..=w {
            let closed = |j: usize| i == 0 || i == w || !self.open_east[j * w + i - 1];
            push_runs(ht, closed, |a, b| {
                rects.push(Rect { min: [i as f64 * c - h, a as f64 * c - h], max: [i as f64 * c + h, b as f64 * c + h] })
            });
        }
        rects
    }
}

/// Calls `emit(start, end)` for each maximal run of closed segments in 0..n.
fn push_runs(n: usize, closed: impl Fn(usize) -> bool, mut emit: impl FnMut(usize, usize)) {
    let mut start = None;
    for k in 0..=n {
        let is_closed = k < n && closed(k);
        match (is_closed, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                emit(s, k);
                start = None;
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cells reachable from (0, 0) through passages.
    fn reachable(m: &Maze) -> usize {
        let mut seen = vec![false; m.width * m.height];
        let mut stack = vec![(0, 0)];
        seen[0] = true;
        let mut count = 1;
        while let Some((x, y)) = stack.pop() {
            for (nx, ny) in m.neighbours(x, y) {
                if !seen[ny * m.width + nx] {
                    seen[ny * m.width + nx] = true;
                    count += 1;
                    stack.push((nx, ny));
                }
            }
        }
        count
    }

    #[test]
    fn every_maze_is_perfect() {
        for seed in 0..200 {
            let (w, h) = (1 + (seed as usize % 13), 1 + (seed as usize * 7 % 11));
            let m = Maze::kruskal(w, h, seed, MazeConfig::default());
            // Connected with exactly W·H − 1 passages ⇒ a tree ⇒ one route between any two cells.
            assert_eq!(m.passages(), w * h - 1, "{w}×{h} seed {seed}");
            assert_eq!(reachable(&m), w * h, "{w}×{h} seed {seed}");
        }
    }

    #[test]
    fn seeds_reproduce_and_differ() {
        let a = Maze::kruskal(8, 8, 1, MazeConfig::default());
        assert_eq!(a, Maze::kruskal(8, 8, 1, MazeConfig::default()));
        assert_ne!(a, Maze::kruskal(8, 8, 2, MazeConfig::default()));
    }

    #[test]
    fn walls_enclose_the_maze() {
        let m = Maze::kruskal(1, 1, 0, MazeConfig::default());
        let rects = m.wall_rects();
        assert_eq!(rects.len(), 4, "a single cell has four outer walls");
        let (x, y) = m.extent_m();
        assert!(rects.iter().all(|r| r.min[0] >= -0.051 && r.max[0] <= x + 0.051 && r.min[1] >= -0.051 && r.max[1] <= y + 0.051));
    }
}

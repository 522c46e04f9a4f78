//! Whole mazes as training worlds: the end-to-end arm of the planner's
//! value (the policy alone steering for a goal cells away, with no plan and
//! no waypoints), and the mazes' walls as the simulator's boxes, which the
//! navigator uses too.

use rand::RngExt;
use rand::rngs::StdRng;
use serde::{Deserialize, Serialize};
use slither_plan::{Maze, MazeConfig};
use slither_sim::WallBox;

/// Training episodes in perfect mazes: each draws a maze of a random side,
/// lays the robot in a random cell and spawns its goals at the centres of
/// other cells (the local task's reward and re-spawn, walls in between).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeEpisodes {
    /// Smallest and largest side, cells (drawn uniformly per episode).
    pub sides: [usize; 2],
    /// Cell size, m (SPEC §5's mazes: 3).
    pub cell_m: f64,
    /// Wall height, m (SPEC §5's mazes: 1).
    pub wall_height_m: f64,
}

impl Default for MazeEpisodes {
    fn default() -> Self {
        MazeEpisodes { sides: [4, 8], cell_m: 3.0, wall_height_m: 1.0 }
    }
}

impl MazeEpisodes {
    /// Checks every field, naming the first bad one, for a body
    /// `body_length_m` long lying straight at any heading in its start cell.
    pub fn validate(&self, body_length_m: f64) -> Result<(), String> {
        let [lo, hi] = self.sides;
        // 50 × 50 is the largest maze the suite and the examples use; a
        // training episode of 160 s crosses a few cells of it.
        if !(2 <= lo && lo <= hi && hi <= 50) {
            return Err(format!("env.maze.sides must be [a, b] with 2 ≤ a ≤ b ≤ 50, got [{lo}, {hi}]"));
        }
        let wall = MazeConfig::default().wall_thickness_m;
        let least = body_length_m + wall;
        if !(self.cell_m.is_finite() && self.cell_m > least) {
            return Err(format!(
                "env.maze.cell_m must be a finite number above {least} m (the body, {body_length_m} m, and the walls' {wall} m), got {}",
                self.cell_m
            ));
        }
        if !(self.wall_height_m.is_finite() && self.wall_height_m > 0.0) {
            return Err(format!("env.maze.wall_height_m must be a finite number > 0, got {}", self.wall_height_m));
        }
        Ok(())
    }

    /// The geometry of its mazes.
    pub fn maze_config(&self) -> MazeConfig {
        MazeConfig { cell_m: self.cell_m, wall_height_m: self.wall_height_m, ..MazeConfig::default() }
    }

    /// Episode `seed`'s maze, from `rng` (seeded by the episode): its side
    /// drawn from `sides`, its passages from a seed of its own, so that no
    /// training maze is an evaluation's maze of the same seed.
    pub fn draw(&self, rng: &mut StdRng) -> Maze {
        let side = rng.random_range(self.sides[0]..=self.sides[1]);
        Maze::kruskal(side, side, rng.random(), self.maze_config())
    }
}

/// The maze's walls as the simulator's boxes.
pub fn maze_walls(maze: &Maze) -> Vec<WallBox> {
    maze.wall_rects().into_iter().map(|r| WallBox::block(r.min, r.max, maze.config.wall_height_m)).collect()
}

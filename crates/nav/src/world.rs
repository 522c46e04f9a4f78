//! Turning planner geometry into simulator walls.

use slither_plan::Maze;
use slither_sim::WallBox;

/// The maze's walls as the simulator's boxes.
pub fn maze_walls(maze: &Maze) -> Vec<WallBox> {
    maze.wall_rects().into_iter().map(|r| WallBox { min: r.min, max: r.max, height_m: maze.config.wall_height_m }).collect()
}

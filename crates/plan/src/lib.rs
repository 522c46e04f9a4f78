//! # slither-plan — global planning (layer 3 of 7: beside sim and gait, no physics)
//!
//! Perfect mazes by Kruskal's algorithm, occupancy grids (from mazes or ROS
//! map files), inflated A* and waypoints. It depends on no other slither
//! crate: walls leave it as plain rectangles ([`Rect`]) that the navigator
//! hands to the simulator.
//!
//! ```
//! use slither_plan::{Maze, MazeConfig, OccupancyGrid, PlanConfig, plan};
//!
//! // A 4×4 maze of 3 m cells, seed 7, rasterised at 0.1 m.
//! let maze = Maze::kruskal(4, 4, 7, MazeConfig::default());
//! let grid = OccupancyGrid::from_maze(&maze, 0.1);
//! let (start, goal) = (maze.cell_centre(0, 0), maze.cell_centre(3, 3));
//! let p = plan(&grid, start, goal, &PlanConfig::default()).unwrap();
//! let dist = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
//! // The walls force a detour, and the waypoints end at the goal.
//! assert!(p.length_m > dist(start, goal));
//! let last = p.waypoints.last().unwrap();
//! assert!(dist((last.x, last.y), goal) < 0.1);
//! ```

pub mod bench;
pub mod dstar;
pub mod grid;
pub mod mapfile;
pub mod mapping;
pub mod maze;
pub mod planner;
pub mod size;

pub use grid::{Cell, OccupancyGrid};
pub use mapfile::{load_map, map_from_bytes, read_map, save_map};
pub use mapping::{MapAccuracy, MapConfig, MapUpdate, OnlineMap};
pub use maze::{Maze, MazeConfig, Rect};
pub use planner::{
    CellRegion, CostMap, FreeComponents, Plan, PlanConfig, UnknownSpace, Waypoint, inflate, inflate_region, plan, plan_on, search_factor,
};
pub use size::{MAZE_SIDES, MazeSize, SideRange};

/// Everything that can go wrong while planning.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum PlanError {
    /// A map file is malformed; the message names the file and the problem.
    #[error("bad map: {0}")]
    Map(String),
    /// A planner setting is out of range.
    #[error("bad planner config: {0}")]
    Config(String),
    /// Start or goal lies outside the map.
    #[error("{0}")]
    OutsideMap(String),
    /// Start or goal lies in or next to an obstacle.
    #[error("{0}")]
    Blocked(String),
    /// No path exists.
    #[error("goal unreachable: {0}")]
    Unreachable(String),
}

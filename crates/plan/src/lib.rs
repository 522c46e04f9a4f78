//! # slither-plan — the global planning layer
//!
//! Perfect mazes by Kruskal's algorithm, occupancy grids (from mazes or ROS
//! map files), inflated A* and waypoints. No physics: walls leave this crate
//! as plain rectangles that the navigator hands to the simulator.

pub mod maze;

pub use maze::{Maze, MazeConfig, Rect};

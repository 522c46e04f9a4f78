//! Turning planner geometry into simulator walls.

use slither_plan::{Cell, Maze, OccupancyGrid};
use slither_sim::WallBox;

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

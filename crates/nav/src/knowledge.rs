//! What the robot knows of a world before it moves (SPEC §9): the true map
//! (`full`), only the world's bounds (`none`), or a map wrong in K places
//! (`stale:K`). The prior this makes is what the navigator's online map
//! starts from; the robot's range sensor corrects it as it goes.

use rand::SeedableRng;
use rand::rngs::StdRng;
use rand::seq::SliceRandom;
use slither_plan::{Cell, Maze, OccupancyGrid};

use crate::world::World;

/// A knowledge mode: `full`, `none` or `stale:K`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Knowledge {
    /// The true map, given before the run (the paper's setting).
    #[default]
    Full,
    /// Only the world's bounds: every cell unknown.
    None,
    /// A map wrong in this many places each way: for a maze, K true walls
    /// opened and K passages closed; for a map, K 1 m² obstacles added and
    /// K removed.
    Stale(usize),
}

impl std::fmt::Display for Knowledge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Knowledge::Full => write!(f, "full"),
            Knowledge::None => write!(f, "none"),
            Knowledge::Stale(k) => write!(f, "stale:{k}"),
        }
    }
}

impl std::str::FromStr for Knowledge {
    type Err = String;

    fn from_str(s: &str) -> Result<Knowledge, String> {
        let bad = || format!("full, none or stale:K with K a whole number ≥ 1, got \"{s}\"");
        match s.trim() {
            "full" => Ok(Knowledge::Full),
            "none" => Ok(Knowledge::None),
            other => match other.strip_prefix("stale:").map(str::parse::<usize>) {
                Some(Ok(k)) if k >= 1 => Ok(Knowledge::Stale(k)),
                _ => Err(bad()),
            },
        }
    }
}

impl serde::Serialize for Knowledge {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// No stale error lands within this distance of the start or goal, m: the
/// robot is never told it starts inside a wall.
const CLEAR_OF_ENDPOINTS_M: f64 = 2.0;

/// The map the robot is given for `knowledge` in `world`, its errors drawn
/// from `seed`; None for `full` (the navigator plans on the world itself).
/// A K larger than the world has places for is refused, naming the range.
pub fn prior(world: &World, knowledge: Knowledge, seed: u64, start: (f64, f64), goal: (f64, f64)) -> crate::Result<Option<OccupancyGrid>> {
    let mut rng = StdRng::seed_from_u64(seed ^ 0x05_7A1E);
    match knowledge {
        Knowledge::Full => Ok(None),
        Knowledge::None => {
            let mut grid = world.grid.clone();
            grid.cells.fill(Cell::Unknown);
            Ok(Some(grid))
        }
        Knowledge::Stale(k) => match &world.maze {
            Some(maze) => stale_maze(maze, world.grid.resolution_m, k, &mut rng).map(Some),
            None => stale_map(&world.grid, k, [start, goal], &mut rng).map(Some),
        },
    }
}

/// The maze with `k` of its inner walls opened and `k` of its passages
/// closed, rasterised as the world's grid is.
fn stale_maze(maze: &Maze, resolution_m: f64, k: usize, rng: &mut StdRng) -> crate::Result<OccupancyGrid> {
    let (w, h) = (maze.width, maze.height);
    // Inner wall slots: (east?, index) for every pair of neighbouring cells.
    let slots: Vec<(bool, usize)> = (0..w * h)
        .flat_map(|c| {
            let (x, y) = (c % w, c / w);
            [(x + 1 < w).then_some((true, c)), (y + 1 < h).then_some((false, c))]
        })
        .flatten()
        .collect();
    let open = |m: &Maze, (east, c): (bool, usize)| if east { m.open_east[c] } else { m.open_north[c] };
    let (mut walls, mut passages): (Vec<_>, Vec<_>) = slots.into_iter().partition(|&s| !open(maze, s));
    let most = walls.len().min(passages.len());
    if k > most {
        return Err(crate::error::input!(
            "stale:{k}: a {w}×{h} maze has {} inner walls and {} passages, so K must be in 1 … {most}",
            walls.len(),
            passages.len()
        ));
    }
    walls.shuffle(rng);
    passages.shuffle(rng);
    let mut wrong = maze.clone();
    for (east, c) in walls.into_iter().take(k).chain(passages.into_iter().take(k)) {
        let slot = if east { &mut wrong.open_east[c] } else { &mut wrong.open_north[c] };
        *slot = !*slot;
    }
    Ok(OccupancyGrid::from_maze(&wrong, resolution_m))
}

/// The map with `k` 1 m² obstacles added on free floor and `k` 1 m²
/// patches of obstacle (at the edge of free space) removed, none within
/// [`CLEAR_OF_ENDPOINTS_M`] of `ends`.
fn stale_map(grid: &OccupancyGrid, k: usize, ends: [(f64, f64); 2], rng: &mut StdRng) -> crate::Result<OccupancyGrid> {
    let side = (1.0 / grid.resolution_m).round().max(1.0) as usize;
    let square = |i0: usize, j0: usize| (j0..j0 + side).flat_map(move |j| (i0..i0 + side).map(move |i| (i, j)));
    let far_from_ends = |i0: usize, j0: usize| {
        let (x, y) = grid.cell_centre(i0 + side / 2, j0 + side / 2);
        ends.iter().all(|e| (e.0 - x).hypot(e.1 - y) >= CLEAR_OF_ENDPOINTS_M)
    };
    let free = |i: usize, j: usize| grid.get(i, j) == Cell::Free;
    let (mut additions, mut removals) = (Vec::new(), Vec::new());
    // Candidate squares on a lattice of half a square, so they can sit at
    // a wall's edge.
    let step = (side / 2).max(1);
    for j0 in (0..grid.height.saturating_sub(side)).step_by(step) {
        for i0 in (0..grid.width.saturating_sub(side)).step_by(step) {
            if !far_from_ends(i0, j0) {
                continue;
            }
            let free_cells = square(i0, j0).filter(|&(i, j)| free(i, j)).count();
            if free_cells == side * side {
                additions.push((i0, j0));
            } else if free_cells >= side * side / 4 && free_cells <= 3 * side * side / 4 {
                removals.push((i0, j0));
            }
        }
    }
    let most = additions.len().min(removals.len());
    if k > most {
        return Err(crate::error::input!(
            "stale:{k}: this map has room for {} added and {} removed 1 m² obstacles away from the start and goal, so K must be in 1 … {most}",
            additions.len(),
            removals.len()
        ));
    }
    additions.shuffle(rng);
    removals.shuffle(rng);
    let mut wrong = grid.clone();
    for (i0, j0) in additions.into_iter().take(k) {
        square(i0, j0).for_each(|(i, j)| wrong.cells[j * grid.width + i] = Cell::Occupied);
    }
    for (i0, j0) in removals.into_iter().take(k) {
        square(i0, j0).for_each(|(i, j)| wrong.cells[j * grid.width + i] = Cell::Free);
    }
    Ok(wrong)
}

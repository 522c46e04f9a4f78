//! Inflated A* on an occupancy grid and waypoints along the path (SPEC §5).
//!
//! Inflation follows Nav2's inflation layer: cells within the robot's
//! inscribed radius of an obstacle are forbidden, and beyond it a cost decays
//! exponentially with distance, so the cheapest path keeps to the middle of
//! a corridor. A* is the `pathfinding` crate's, over the 8-connected grid
//! (no corner cutting), with the octile distance as heuristic.

use pathfinding::directed::astar::astar;
use serde::{Deserialize, Serialize};

use crate::PlanError;
use crate::grid::{Cell, OccupancyGrid};

/// Planner parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanConfig {
    /// Half the lateral extent of the sidewinding body, m: no path comes closer
    /// to an obstacle than this plus `margin_m`.
    pub robot_half_width_m: f64,
    /// Extra clearance, m.
    pub margin_m: f64,
    /// Distance over which the inflation cost decays by e, m.
    pub cost_decay_m: f64,
    /// How much a cell at full inflation cost weighs against path length:
    /// a step costs its length × (1 + weight · cost/252).
    pub cost_weight: f64,
    /// A start or goal in free space but too close to an obstacle moves to the
    /// nearest cell with clearance within this distance, m; one inside an
    /// obstacle is an error.
    pub snap_tolerance_m: f64,
    /// Smallest distance between consecutive waypoints, m.
    pub waypoint_min_m: f64,
    /// Largest distance between consecutive waypoints, m.
    pub waypoint_max_m: f64,
    /// Direction change (deg) that makes a path point a corner.
    pub corner_angle_deg: f64,
    /// A* runs on blocks of grid cells about this size, m (each block as costly
    /// as its worst cell, so clearance is never lost); a grid already this
    /// coarse is searched as it is. 0.2 m keeps a 3 m corridor 15 nodes wide
    /// and cuts a 1000×1000 search 4×.
    pub search_resolution_m: f64,
    /// Randomly drawn start/goal pairs (eval, demo, a map's default route)
    /// are at least this far apart along the plan, m, so that no episode
    /// is won by standing still; given endpoints are kept as they are.
    pub min_endpoint_distance_m: f64,
}

impl Default for PlanConfig {
    fn default() -> Self {
        Self {
            robot_half_width_m: 0.3,
            margin_m: 0.2,
            cost_decay_m: 0.4,
            cost_weight: 3.0,
            snap_tolerance_m: 0.6,
            waypoint_min_m: 1.0,
            waypoint_max_m: 2.5,
            corner_angle_deg: 30.0,
            search_resolution_m: 0.2,
            min_endpoint_distance_m: 2.0,
        }
    }
}

impl PlanConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PlanError> {
        let fields = [
            ("robot_half_width_m", self.robot_half_width_m),
            ("margin_m", self.margin_m),
            ("cost_decay_m", self.cost_decay_m),
            ("cost_weight", self.cost_weight),
            ("snap_tolerance_m", self.snap_tolerance_m),
            ("waypoint_min_m", self.waypoint_min_m),
            ("corner_angle_deg", self.corner_angle_deg),
            ("search_resolution_m", self.search_resolution_m),
            ("min_endpoint_distance_m", self.min_endpoint_distance_m),
        ];
        for (name, v) in fields {
            if !(v.is_finite() && v >= 0.0) {
                return Err(PlanError::Config(format!("{name} must be a finite number ≥ 0, got {v}")));
            }
        }
        if !(self.waypoint_max_m.is_finite() && self.waypoint_max_m > 0.0 && self.waypoint_max_m >= 2.0 * self.waypoint_min_m) {
            return Err(PlanError::Config(format!(
                "waypoint_max_m ({}) must be finite and at least twice waypoint_min_m ({})",
                self.waypoint_max_m, self.waypoint_min_m
            )));
        }
        Ok(())
    }
}

/// Cost of a cell an obstacle is in (or unknown).
pub const LETHAL: u8 = 255;
/// Cost of a cell within the inscribed radius of an obstacle.
pub const INSCRIBED: u8 = 254;

/// Per-cell traversal costs: [`LETHAL`], [`INSCRIBED`], or 0 … 252.
#[derive(Clone, Debug)]
pub struct CostMap {
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
    /// Row-major costs.
    pub cost: Vec<u8>,
}

impl CostMap {
    /// Whether a path may enter cell index `k`.
    #[inline]
    pub fn passable(&self, k: usize) -> bool {
        self.cost[k] < INSCRIBED
    }

    /// Blocks of `factor`×`factor` cells, each with the highest cost inside it
    /// (so a path through passable blocks only crosses passable cells).
    pub fn coarsen(&self, factor: usize) -> CostMap {
        let factor = factor.max(1);
        let (w, h) = (self.width.div_ceil(factor), self.height.div_ceil(factor));
        let mut coarse = CostMap { width: w, height: h, cost: vec![0u8; w * h] };
        self.coarsen_region(factor, &mut coarse, CellRegion { lo: [0, 0], hi: [self.width, self.height] });
        coarse
    }

    /// Recomputes the blocks of `coarse` (made by [`CostMap::coarsen`] with
    /// `factor`) that hold a cell of `region`, row by row (the cells of a
    /// row are contiguous: the loop the compiler vectorises).
    pub fn coarsen_region(&self, factor: usize, coarse: &mut CostMap, region: CellRegion) {
        let factor = factor.max(1);
        let (b_lo, b_hi) = ([region.lo[0] / factor, region.lo[1] / factor], [region.hi[0].div_ceil(factor), region.hi[1].div_ceil(factor)]);
        let (b_hi_x, b_hi_y) = (b_hi[0].min(coarse.width), b_hi[1].min(coarse.height));
        if b_lo[0] >= b_hi_x || b_lo[1] >= b_hi_y {
            return;
        }
        let (i_lo, i_hi) = (b_lo[0] * factor, (b_hi_x * factor).min(self.width));
        for bj in b_lo[1]..b_hi_y {
            let out = &mut coarse.cost[bj * coarse.width + b_lo[0]..bj * coarse.width + b_hi_x];
            out.fill(0);
            for j in bj * factor..((bj + 1) * factor).min(self.height) {
                let row = &self.cost[j * self.width + i_lo..j * self.width + i_hi];
                for (i, &c) in row.iter().enumerate() {
                    let o = &mut out[i / factor];
                    *o = (*o).max(c);
                }
            }
        }
    }
}

/// Inflates the obstacles (occupied and unknown cells) of `grid`.
pub fn inflate(grid: &OccupancyGrid, cfg: &PlanConfig) -> CostMap {
    let mut costs = CostMap { width: grid.width, height: grid.height, cost: vec![0; grid.width * grid.height] };
    inflate_region(grid, cfg, UnknownSpace::Obstacle, &mut costs, CellRegion::all(grid));
    costs
}

/// How a cost map treats cells of unknown state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnknownSpace {
    /// As obstacles: a map file's unknown cells (SPEC §5).
    Obstacle,
    /// As passable at this cost (0 … 252), neither inflated nor inflating:
    /// the optimistic planning of a map being built (SPEC §9).
    Passable(u8),
}

/// A rectangle of grid cells, `lo` inclusive, `hi` exclusive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellRegion {
    /// First column and row.
    pub lo: [usize; 2],
    /// One past the last column and row.
    pub hi: [usize; 2],
}

impl CellRegion {
    /// Every cell of `grid`.
    pub fn all(grid: &OccupancyGrid) -> CellRegion {
        CellRegion { lo: [0, 0], hi: [grid.width, grid.height] }
    }

    /// The single cell (i, j).
    pub fn cell(i: usize, j: usize) -> CellRegion {
        CellRegion { lo: [i, j], hi: [i + 1, j + 1] }
    }

    /// Whether it holds no cell.
    pub fn is_empty(&self) -> bool {
        self.lo[0] >= self.hi[0] || self.lo[1] >= self.hi[1]
    }

    /// The smallest region holding both.
    pub fn union(self, other: CellRegion) -> CellRegion {
        if self.is_empty() {
            return other;
        }
        if other.is_empty() {
            return self;
        }
        CellRegion {
            lo: [self.lo[0].min(other.lo[0]), self.lo[1].min(other.lo[1])],
            hi: [self.hi[0].max(other.hi[0]), self.hi[1].max(other.hi[1])],
        }
    }

    /// Grown by `cells` on every side, clipped to a `width` × `height` grid.
    pub fn grown(self, cells: usize, width: usize, height: usize) -> CellRegion {
        CellRegion {
            lo: [self.lo[0].saturating_sub(cells), self.lo[1].saturating_sub(cells)],
            hi: [(self.hi[0] + cells).min(width), (self.hi[1] + cells).min(height)],
        }
    }
}

/// How far an obstacle's inflation reaches, in cells: beyond it the cost
/// rounds to 0 (252·e^(−d/decay) < ½).
pub fn inflation_reach_cells(cfg: &PlanConfig, resolution_m: f64) -> usize {
    let reach_m = cfg.robot_half_width_m + cfg.margin_m + cfg.cost_decay_m.max(1e-6) * 504f64.ln();
    (reach_m / resolution_m).ceil() as usize + 1
}

/// Recomputes the costs of the cells in `region` (the whole grid, or the
/// cells around a change). A cell's cost depends only on obstacles within
/// the inflation's reach, so the distance transform runs on `region` grown
/// by that reach and gives the cells inside `region` exactly the values a
/// transform of the whole grid gives them: the chamfer distance between two
/// cells is a path inside the rectangle they span.
pub fn inflate_region(grid: &OccupancyGrid, cfg: &PlanConfig, unknown: UnknownSpace, costs: &mut CostMap, region: CellRegion) {
    let reach = inflation_reach_cells(cfg, grid.resolution_m);
    let window = region.grown(reach, grid.width, grid.height);
    let (w, h) = (window.hi[0] - window.lo[0], window.hi[1] - window.lo[1]);
    if region.is_empty() || w == 0 || h == 0 {
        return;
    }
    let res = grid.resolution_m as f32;
    // Two-pass chamfer distance transform (3-4 weights scaled to metres).
    let (ortho, diag) = (res, res * std::f32::consts::SQRT_2);
    let is_obstacle = |c: Cell| c == Cell::Occupied || (c == Cell::Unknown && unknown == UnknownSpace::Obstacle);
    let mut dist = vec![f32::INFINITY; w * h];
    for j in 0..h {
        let row = (window.lo[1] + j) * grid.width + window.lo[0];
        for i in 0..w {
            if is_obstacle(grid.cells[row + i]) {
                dist[j * w + i] = 0.0;
            }
        }
    }
    for j in 0..h {
        for i in 0..w {
            let k = j * w + i;
            let mut d = dist[k];
            if i > 0 {
                d = d.min(dist[k - 1] + ortho);
            }
            if j > 0 {
                d = d.min(dist[k - w] + ortho);
                if i > 0 {
                    d = d.min(dist[k - w - 1] + diag);
                }
                if i + 1 < w {
                    d = d.min(dist[k - w + 1] + diag);
                }
            }
            dist[k] = d;
        }
    }
    for j in (0..h).rev() {
        for i in (0..w).rev() {
            let k = j * w + i;
            let mut d = dist[k];
            if i + 1 < w {
                d = d.min(dist[k + 1] + ortho);
            }
            if j + 1 < h {
                d = d.min(dist[k + w] + ortho);
                if i + 1 < w {
                    d = d.min(dist[k + w + 1] + diag);
                }
                if i > 0 {
                    d = d.min(dist[k + w - 1] + diag);
                }
            }
            dist[k] = d;
        }
    }
    let inscribed = (cfg.robot_half_width_m + cfg.margin_m) as f32;
    let decay = cfg.cost_decay_m.max(1e-6) as f32;
    for gj in region.lo[1]..region.hi[1] {
        for gi in region.lo[0]..region.hi[0] {
            let d = dist[(gj - window.lo[1]) * w + (gi - window.lo[0])];
            let g = gj * grid.width + gi;
            let inflation = if d == 0.0 {
                LETHAL
            } else if d <= inscribed {
                INSCRIBED
            } else {
                (252.0 * (-(d - inscribed) / decay).exp()).round() as u8
            };
            costs.cost[g] = match (unknown, grid.cells[g]) {
                (UnknownSpace::Passable(extra), Cell::Unknown) if inflation < INSCRIBED => inflation.max(extra.min(252)),
                _ => inflation,
            };
        }
    }
}

/// A waypoint: where to go and the direction of the path segment ending there.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Waypoint {
    /// Position, m.
    pub x: f64,
    /// Position, m.
    pub y: f64,
    /// Direction of the segment that ends here, rad (CCW from +x).
    pub heading_rad: f64,
}

/// A global plan.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plan {
    /// Start after snapping, m.
    pub start: (f64, f64),
    /// Goal after snapping, m.
    pub goal: (f64, f64),
    /// Cell centres from start to goal, m.
    pub path: Vec<(f64, f64)>,
    /// Length of `path`, m.
    pub length_m: f64,
    /// Waypoints, the goal last.
    pub waypoints: Vec<Waypoint>,
}

/// The nearest passable cell to (x, y) within `tolerance_m`.
fn snap(grid: &OccupancyGrid, costs: &CostMap, what: &str, x: f64, y: f64, tolerance_m: f64) -> Result<usize, PlanError> {
    let (ci, cj) = grid.world_to_cell(x, y).ok_or_else(|| {
        let (ex, ey) = grid.extent_m();
        PlanError::OutsideMap(format!(
            "{what} ({x:.2}, {y:.2}) is outside the map [{:.2}, {:.2}] × [{:.2}, {:.2}]",
            grid.origin[0],
            grid.origin[0] + ex,
            grid.origin[1],
            grid.origin[1] + ey
        ))
    })?;
    if costs.cost[cj * grid.width + ci] == LETHAL {
        return Err(PlanError::Blocked(format!(
            "{what} ({x:.2}, {y:.2}) is inside an obstacle or unknown space; choose a point in open space"
        )));
    }
    let reach = (tolerance_m / grid.resolution_m).ceil() as i64;
    let mut best: Option<(f64, usize)> = None;
    for dj in -reach..=reach {
        for di in -reach..=reach {
            let (i, j) = (ci as i64 + di, cj as i64 + dj);
            if i < 0 || j < 0 || i >= grid.width as i64 || j >= grid.height as i64 {
                continue;
            }
            let k = j as usize * grid.width + i as usize;
            let (cx, cy) = grid.cell_centre(i as usize, j as usize);
            let d = ((cx - x).powi(2) + (cy - y).powi(2)).sqrt();
            if costs.passable(k) && d <= tolerance_m + grid.resolution_m && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, k));
            }
        }
    }
    best.map(|(_, k)| k).ok_or_else(|| {
        PlanError::Blocked(format!(
            "{what} ({x:.2}, {y:.2}) is in or too close to an obstacle (no free cell within {tolerance_m} m); choose a point in open space"
        ))
    })
}

/// The passable block nearest to block (bi, bj) among it and its 8 neighbours:
/// a snapped cell can sit in a block whose far corner is inscribed.
fn nearest_passable_block(coarse: &CostMap, bi: usize, bj: usize) -> Option<usize> {
    let mut best: Option<(usize, usize)> = None;
    for dj in -1i64..=1 {
        for di in -1i64..=1 {
            let (i, j) = (bi as i64 + di, bj as i64 + dj);
            if i < 0 || j < 0 || i >= coarse.width as i64 || j >= coarse.height as i64 {
                continue;
            }
            let k = j as usize * coarse.width + i as usize;
            let rank = (di.abs() + dj.abs()) as usize;
            if coarse.passable(k) && best.is_none_or(|(r, _)| rank < r) {
                best = Some((rank, k));
            }
        }
    }
    best.map(|(_, k)| k)
}

/// The 8 moves of the grid search.
pub const STEPS: [(i64, i64); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];

/// The integer weight of the inflation cost in a step's price (`cost_weight` × 1000).
pub fn weight_milli(cost_weight: f64) -> u64 {
    (cost_weight * 1000.0).round() as u64
}

/// The move from cell `k` by (di, dj) on `costs`: the cell it enters and
/// its price (1000 per cell straight, 1414 diagonal, times 1 + weight ·
/// cost/252 of the cell entered), or None where the move is not allowed.
#[inline]
pub fn step_cost(costs: &CostMap, k: usize, (di, dj): (i64, i64), weight_milli: u64) -> Option<(usize, u64)> {
    let (w, h) = (costs.width as i64, costs.height as i64);
    let (i, j) = ((k as i64) % w, (k as i64) / w);
    let (ni, nj) = (i + di, j + dj);
    if ni < 0 || nj < 0 || ni >= w || nj >= h {
        return None;
    }
    let n = (nj * w + ni) as usize;
    let diagonal = di != 0 && dj != 0;
    // No cutting corners: both orthogonal cells must be open too.
    if !costs.passable(n) || (diagonal && !(costs.passable((j * w + ni) as usize) && costs.passable((nj * w + i) as usize))) {
        return None;
    }
    let base: u64 = if diagonal { 1414 } else { 1000 };
    Some((n, base * (252_000 + weight_milli * costs.cost[n] as u64) / 252_000))
}

/// The octile distance between cells `a` and `b` of a grid `width` wide,
/// in step prices: never more than a path's price (A*'s heuristic).
#[inline]
pub fn octile(width: usize, a: usize, b: usize) -> u64 {
    let (dx, dy) = ((a % width).abs_diff(b % width) as u64, (a / width).abs_diff(b / width) as u64);
    let (lo, hi) = (dx.min(dy), dx.max(dy));
    1414 * lo + 1000 * (hi - lo)
}

/// Shortest inflated-cost path on the 8-connected grid between two cells.
pub fn astar_cells(costs: &CostMap, start: usize, goal: usize, cost_weight: f64) -> Option<(Vec<usize>, u64)> {
    let weight = weight_milli(cost_weight);
    astar(
        &start,
        // A fixed array, filtered lazily: no allocation per expanded node.
        |&k| STEPS.into_iter().filter_map(move |d| step_cost(costs, k, d, weight)),
        |&k| octile(costs.width, k, goal),
        |&k| k == goal,
    )
}

/// Plans from `start` to `goal` (world, m) on `grid`.
pub fn plan(grid: &OccupancyGrid, start: (f64, f64), goal: (f64, f64), cfg: &PlanConfig) -> Result<Plan, PlanError> {
    let costs = inflate(grid, cfg);
    plan_on(grid, &costs, start, goal, cfg)
}

/// [`plan`] with a cost map already inflated (replanning reuses it).
pub fn plan_on(grid: &OccupancyGrid, costs: &CostMap, start: (f64, f64), goal: (f64, f64), cfg: &PlanConfig) -> Result<Plan, PlanError> {
    let factor = search_factor(grid, cfg);
    let coarse = (factor > 1).then(|| costs.coarsen(factor));
    plan_search(SearchMap { grid, costs, coarse: coarse.as_ref() }, start, goal, cfg)
}

/// How many grid cells a side of an A* block spans (`search_resolution_m`).
pub fn search_factor(grid: &OccupancyGrid, cfg: &PlanConfig) -> usize {
    ((cfg.search_resolution_m / grid.resolution_m) + 1e-9).floor().max(1.0) as usize
}

/// What a search runs on: the grid (its geometry), its inflated costs, and
/// the blocks A* searches (`coarse`, from [`CostMap::coarsen`] with
/// [`search_factor`]; None when the factor is 1).
#[derive(Clone, Copy, Debug)]
pub struct SearchMap<'a> {
    /// The grid.
    pub grid: &'a OccupancyGrid,
    /// Its inflated costs.
    pub costs: &'a CostMap,
    /// The search blocks, if coarser than the grid.
    pub coarse: Option<&'a CostMap>,
}

impl SearchMap<'_> {
    /// The graph the search runs on: the blocks, else the cells.
    pub fn graph(&self) -> &CostMap {
        self.coarse.unwrap_or(self.costs)
    }
}

/// [`plan_on`] with the search blocks already made.
pub fn plan_search(map: SearchMap, start: (f64, f64), goal: (f64, f64), cfg: &PlanConfig) -> Result<Plan, PlanError> {
    let ends = SearchEnds::of(map, start, goal, cfg)?;
    let (nodes, _) = astar_cells(map.graph(), ends.start_node, ends.goal_node, cfg.cost_weight).ok_or_else(|| ends.unreachable(cfg))?;
    Ok(ends.plan(map, &nodes, cfg))
}

/// Start and goal snapped to the grid, and the nodes of the search graph
/// (cells, or blocks of cells) they start and end at.
#[derive(Clone, Copy, Debug)]
pub struct SearchEnds {
    /// Start and goal as given, m.
    pub given: [(f64, f64); 2],
    /// The cells they snapped to.
    pub cells: [usize; 2],
    /// The search node of the start.
    pub start_node: usize,
    /// The search node of the goal.
    pub goal_node: usize,
}

impl SearchEnds {
    /// Snaps `start` and `goal` (within `cfg.snap_tolerance_m`) and finds
    /// their search nodes: cells, or the passable blocks nearest to them.
    pub fn of(map: SearchMap, start: (f64, f64), goal: (f64, f64), cfg: &PlanConfig) -> Result<SearchEnds, PlanError> {
        cfg.validate()?;
        let (grid, costs) = (map.grid, map.costs);
        let s = snap(grid, costs, "start", start.0, start.1, cfg.snap_tolerance_m)?;
        let g = snap(grid, costs, "goal", goal.0, goal.1, cfg.snap_tolerance_m)?;
        let mut ends = SearchEnds { given: [start, goal], cells: [s, g], start_node: s, goal_node: g };
        if let Some(coarse) = map.coarse {
            let factor = search_factor(grid, cfg);
            let block_of = |k: usize| nearest_passable_block(coarse, (k % grid.width) / factor, (k / grid.width) / factor);
            ends.start_node = block_of(s).ok_or_else(|| ends.unreachable(cfg))?;
            ends.goal_node = block_of(g).ok_or_else(|| ends.unreachable(cfg))?;
        }
        Ok(ends)
    }

    /// The error for no path between them.
    pub fn unreachable(&self, cfg: &PlanConfig) -> PlanError {
        let [start, goal] = self.given;
        PlanError::Unreachable(format!(
            "no path from ({:.2}, {:.2}) to ({:.2}, {:.2}) with {:.2} m clearance",
            start.0,
            start.1,
            goal.0,
            goal.1,
            cfg.robot_half_width_m + cfg.margin_m
        ))
    }

    /// The plan along search `nodes` (from the start's node to the goal's):
    /// cell or block centres from the snapped start to the snapped goal,
    /// its length and its waypoints.
    pub fn plan(&self, map: SearchMap, nodes: &[usize], cfg: &PlanConfig) -> Plan {
        let (grid, coarse) = (map.grid, map.coarse);
        let centre = |k: usize| grid.cell_centre(k % grid.width, k / grid.width);
        let [s, g] = self.cells;
        let path: Vec<(f64, f64)> = match coarse {
            None => nodes.iter().map(|&k| centre(k)).collect(),
            Some(coarse) => {
                let factor = search_factor(grid, cfg);
                // A block's centre in world coordinates: the middle of its cells.
                let block_centre = |b: usize| {
                    let (bi, bj) = (b % coarse.width, b / coarse.width);
                    let last_i = ((bi + 1) * factor).min(grid.width) - 1;
                    let last_j = ((bj + 1) * factor).min(grid.height) - 1;
                    let (x0, y0) = grid.cell_centre(bi * factor, bj * factor);
                    let (x1, y1) = grid.cell_centre(last_i, last_j);
                    (0.5 * (x0 + x1), 0.5 * (y0 + y1))
                };
                let mut path = vec![centre(s)];
                path.extend(nodes.iter().map(|&b| block_centre(b)));
                path.push(centre(g));
                path.dedup_by(|a, b| dist(*a, *b) < 1e-9);
                path
            }
        };
        finish_plan(path, cfg)
    }
}

/// The plan along `path`: its length and waypoints.
fn finish_plan(path: Vec<(f64, f64)>, cfg: &PlanConfig) -> Plan {
    let length_m = path.windows(2).map(|p| dist(p[0], p[1])).sum();
    let waypoints = waypoints(&path, cfg);
    Plan { start: path[0], goal: *path.last().unwrap_or(&path[0]), path, length_m, waypoints }
}

/// The connected parts of a cost map's passable cells. 4-connected: the
/// 8-connected search, which never cuts a corner, joins exactly these.
#[derive(Clone, Debug)]
pub struct FreeComponents {
    /// Part of each cell (row-major), [`FreeComponents::BLOCKED`] for a cell a path may not enter.
    pub label: Vec<u32>,
    /// Cells in each part.
    pub sizes: Vec<usize>,
}

impl FreeComponents {
    /// The label of a cell that is not passable.
    pub const BLOCKED: u32 = u32::MAX;

    /// Labels the passable cells of `costs` by flood fill.
    pub fn of(costs: &CostMap) -> FreeComponents {
        let (w, h) = (costs.width, costs.height);
        let mut label = vec![Self::BLOCKED; w * h];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for seed in 0..w * h {
            if label[seed] != Self::BLOCKED || !costs.passable(seed) {
                continue;
            }
            let part = sizes.len() as u32;
            let mut size = 0;
            label[seed] = part;
            stack.push(seed);
            while let Some(k) = stack.pop() {
                size += 1;
                let (i, j) = (k % w, k / w);
                let neighbours = [(i > 0).then(|| k - 1), (i + 1 < w).then(|| k + 1), (j > 0).then(|| k - w), (j + 1 < h).then(|| k + w)];
                for n in neighbours.into_iter().flatten() {
                    if label[n] == Self::BLOCKED && costs.passable(n) {
                        label[n] = part;
                        stack.push(n);
                    }
                }
            }
            sizes.push(size);
        }
        FreeComponents { label, sizes }
    }

    /// The part with the most cells (the first of equals), or None when nothing is passable.
    pub fn largest(&self) -> Option<u32> {
        (0..self.sizes.len()).max_by(|&a, &b| self.sizes[a].cmp(&self.sizes[b]).then(b.cmp(&a))).map(|k| k as u32)
    }

    /// Every cell of part `part`.
    pub fn cells(&self, part: u32) -> Vec<usize> {
        (0..self.label.len()).filter(|&k| self.label[k] == part).collect()
    }
}

fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
}

/// Cuts a path into waypoints: a new one at each corner (a turn of more than
/// `corner_angle_deg` between the path's direction over the last and the next
/// half metre) once it is at least `waypoint_min_m` from the previous one, and
/// wherever going on would put it further than `waypoint_max_m`; the goal last.
pub fn waypoints(path: &[(f64, f64)], cfg: &PlanConfig) -> Vec<Waypoint> {
    let Some(&goal) = path.last() else { return vec![] };
    let look = 0.5;
    let along = |from: usize, step: i64| -> (f64, f64) {
        // The point about `look` metres away along the path from `from`.
        let mut k = from as i64;
        while k + step >= 0 && ((k + step) as usize) < path.len() && dist(path[from], path[k as usize]) < look {
            k += step;
        }
        path[k as usize]
    };
    // Indices into `path` of the waypoints so far.
    let mut points: Vec<usize> = Vec::new();
    let mut last = 0;
    for k in 1..path.len() {
        let p = path[k];
        if dist(path[last], p) > cfg.waypoint_max_m {
            last = k - 1;
            points.push(last);
            continue;
        }
        if k + 1 < path.len() && dist(path[last], p) >= cfg.waypoint_min_m {
            let (a, b) = (along(k, -1), along(k, 1));
            let before = (p.1 - a.1).atan2(p.0 - a.0);
            let after = (b.1 - p.1).atan2(b.0 - p.0);
            let turn = (after - before + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
            if turn.abs().to_degrees() > cfg.corner_angle_deg {
                last = k;
                points.push(k);
            }
        }
    }
    // The goal goes last; a waypoint too close before it is dropped when the
    // gap that leaves is still short enough, else moved back to split the gap.
    if let Some(&prev) = points.last()
        && dist(path[prev], goal) < cfg.waypoint_min_m
    {
        points.pop();
        let before = points.last().copied().unwrap_or(0);
        let span = dist(path[before], goal);
        if span > cfg.waypoint_max_m {
            let mid = (before..path.len()).find(|&q| dist(path[q], path[before]) >= span / 2.0).unwrap_or(prev);
            points.push(mid);
        }
    }
    let points: Vec<(f64, f64)> = points.into_iter().map(|k| path[k]).chain(std::iter::once(goal)).collect();
    let mut out = Vec::with_capacity(points.len());
    let mut from = path[0];
    for p in points {
        out.push(Waypoint { x: p.0, y: p.1, heading_rad: (p.1 - from.1).atan2(p.0 - from.0) });
        from = p;
    }
    out
}

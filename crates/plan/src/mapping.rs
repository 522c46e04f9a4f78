//! Online mapping (SPEC §9): a log-odds occupancy grid built from range
//! scans, its inflated cost map kept up to date around the cells that
//! change, and the planner run on it.
//!
//! Each beam lowers the log-odds of the cells it passes through and raises
//! the one it ends in, as in Nav2's obstacle layer and in most 2-D SLAM
//! front ends. A cell is occupied above `occupied_above`, free below
//! `free_below`, unknown between (or never seen). Unknown cells are planned
//! through at `unknown_cost`: the robot heads for the goal as if the unseen
//! were open, and replans when it sees otherwise.

use serde::{Deserialize, Serialize};

use crate::PlanError;
use crate::dstar::DStarLite;
use crate::grid::{Cell, OccupancyGrid};
use crate::planner::{
    CellRegion, CostMap, INSCRIBED, Plan, PlanConfig, SearchEnds, SearchMap, UnknownSpace, astar_cells, inflate_region,
    inflation_reach_cells, plan_search, search_factor,
};

/// Mapping settings (SPEC §9 defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MapConfig {
    /// Log-odds added to the cell a beam ends in.
    pub hit_log_odds: f64,
    /// Log-odds added to each cell a beam passes through (negative).
    pub miss_log_odds: f64,
    /// Log-odds stay within ± this, so a cell can change its mind.
    pub clamp_log_odds: f64,
    /// A cell is occupied above this log-odds …
    pub occupied_above: f64,
    /// … and free below this one; unknown between.
    pub free_below: f64,
    /// Log-odds (±) a cell of a given map starts at: a stale map's wall
    /// takes ⌈(prior + |free_below|) / |miss|⌉ = 7 beams through it to clear.
    pub prior_log_odds: f64,
    /// Cost of planning through an unknown cell, in the inflation's units
    /// (0 … 252, weighed by the planner's `cost_weight`): 42 with
    /// `cost_weight` 3 makes a step into unknown space 1.5× its length, so a
    /// known way round is taken before one through unseen space that is up
    /// to 1.5× shorter (chosen on tuning mazes: docs/DECISIONS.md).
    pub unknown_cost: u16,
}

impl Default for MapConfig {
    fn default() -> Self {
        MapConfig {
            hit_log_odds: 0.85,
            miss_log_odds: -0.4,
            clamp_log_odds: 5.0,
            occupied_above: 0.6,
            free_below: -0.6,
            prior_log_odds: 2.0,
            unknown_cost: 42,
        }
    }
}

impl MapConfig {
    /// How the cost map treats unknown cells: passable at `unknown_cost`.
    pub fn unknown_space(&self) -> UnknownSpace {
        UnknownSpace::Passable(self.unknown_cost.min(252) as u8)
    }

    /// Checks every field, naming the first bad one and its range.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |what: String| Err(PlanError::Config(what));
        let finite = [
            ("hit_log_odds", self.hit_log_odds),
            ("miss_log_odds", self.miss_log_odds),
            ("clamp_log_odds", self.clamp_log_odds),
            ("occupied_above", self.occupied_above),
            ("free_below", self.free_below),
            ("prior_log_odds", self.prior_log_odds),
        ];
        if let Some((name, v)) = finite.iter().find(|(_, v)| !v.is_finite()) {
            return bad(format!("map.{name} must be a finite number, got {v}"));
        }
        if self.hit_log_odds <= 0.0 {
            return bad(format!("map.hit_log_odds must be > 0, got {}", self.hit_log_odds));
        }
        if self.miss_log_odds >= 0.0 {
            return bad(format!("map.miss_log_odds must be < 0, got {}", self.miss_log_odds));
        }
        if !(self.free_below < 0.0 && 0.0 < self.occupied_above && self.occupied_above < self.clamp_log_odds) {
            return bad(format!(
                "map thresholds must satisfy free_below < 0 < occupied_above < clamp_log_odds, got {} < 0 < {} < {}",
                self.free_below, self.occupied_above, self.clamp_log_odds
            ));
        }
        if !(self.prior_log_odds > self.occupied_above && self.prior_log_odds <= self.clamp_log_odds) {
            return bad(format!(
                "map.prior_log_odds must be in ({}, {}] (above occupied_above, at most clamp_log_odds), got {}",
                self.occupied_above, self.clamp_log_odds, self.prior_log_odds
            ));
        }
        if self.unknown_cost > 252 {
            return bad(format!("map.unknown_cost must be in 0 … 252, got {}", self.unknown_cost));
        }
        Ok(())
    }
}

/// What one scan changed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MapUpdate {
    /// Cells whose state (free, occupied, unknown) changed.
    pub cells_changed: usize,
    /// Cells a path may no longer enter that it could before.
    pub newly_blocked: usize,
    /// Beams skipped for a range that is NaN (dropout, blind zone).
    pub beams_skipped: usize,
    /// Each cell whose state changed and its new state, in cell order.
    pub changes: Vec<(usize, Cell)>,
}

/// A map built from scans, with the cost map and search blocks the planner
/// uses, all kept in step.
#[derive(Clone, Debug)]
pub struct OnlineMap {
    cfg: MapConfig,
    plan: PlanConfig,
    log_odds: Vec<f32>,
    /// Whether a beam ever reached the cell.
    seen: Vec<bool>,
    grid: OccupancyGrid,
    costs: CostMap,
    coarse: Option<CostMap>,
    /// The incremental search, once a plan was asked for.
    search: Option<DStarLite>,
    /// Search nodes whose cost changed since the search last heard.
    changed_nodes: Vec<usize>,
    /// Plans the incremental search could not trace and A* made.
    astar_fallbacks: u64,
}

impl OnlineMap {
    /// A map that starts from `prior`: its free and occupied cells at
    /// ∓`prior_log_odds`, its unknown cells unknown. A prior of only
    /// unknown cells knows the world's bounds and nothing else.
    pub fn new(prior: &OccupancyGrid, cfg: MapConfig, plan: PlanConfig) -> Result<OnlineMap, PlanError> {
        cfg.validate()?;
        plan.validate()?;
        let p = cfg.prior_log_odds as f32;
        let log_odds = prior
            .cells
            .iter()
            .map(|c| match c {
                Cell::Free => -p,
                Cell::Occupied => p,
                Cell::Unknown => 0.0,
            })
            .collect();
        let (w, h) = (prior.width, prior.height);
        let mut costs = CostMap { width: w, height: h, cost: vec![0; w * h] };
        inflate_region(prior, &plan, cfg.unknown_space(), &mut costs, CellRegion::all(prior));
        let factor = search_factor(prior, &plan);
        let coarse = (factor > 1).then(|| costs.coarsen(factor));
        Ok(OnlineMap {
            seen: vec![false; w * h],
            log_odds,
            grid: prior.clone(),
            costs,
            coarse,
            cfg,
            plan,
            search: None,
            changed_nodes: Vec::new(),
            astar_fallbacks: 0,
        })
    }

    /// The map as known now: free, occupied or unknown per cell.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The inflated costs of [`OnlineMap::grid`], unknown cells at `unknown_cost`.
    pub fn costs(&self) -> &CostMap {
        &self.costs
    }

    /// Whether a beam ever reached cell index `k`.
    pub fn seen(&self, k: usize) -> bool {
        self.seen[k]
    }

    /// Folds one scan in: beams from `origin` (m) at world angles (rad) with
    /// their ranges (m). A finite range marks the cells before it free and
    /// the one it ends in occupied; an infinite one (no return within
    /// `max_range_m`) marks free up to `max_range_m`; a NaN is skipped.
    pub fn integrate(&mut self, origin: [f64; 2], beams: impl IntoIterator<Item = (f64, f64)>, max_range_m: f64) -> MapUpdate {
        let mut update = MapUpdate::default();
        let mut touched = CellRegion { lo: [usize::MAX, usize::MAX], hi: [0, 0] };
        let (hit, miss, clamp) = (self.cfg.hit_log_odds as f32, self.cfg.miss_log_odds as f32, self.cfg.clamp_log_odds as f32);
        let (mut changed, mut ray): (Vec<usize>, Vec<usize>) = (Vec::new(), Vec::new());
        for (angle, range) in beams {
            if range.is_nan() || range < 0.0 {
                update.beams_skipped += 1;
                continue;
            }
            let (reach, ends_in_hit) = if range.is_finite() { (range, true) } else { (max_range_m, false) };
            if !reach.is_finite() {
                update.beams_skipped += 1;
                continue;
            }
            let dir = [angle.cos(), angle.sin()];
            // The hit lies on the obstacle's surface: half a cell further
            // on is inside it, whichever side the noise put the reading.
            let end_m = if ends_in_hit { reach + 0.5 * self.grid.resolution_m } else { reach };
            let end = [origin[0] + dir[0] * end_m, origin[1] + dir[1] * end_m];
            let end_cell = self.grid.world_to_cell(end[0], end[1]).map(|(i, j)| j * self.grid.width + i);
            ray.clear();
            traverse(&self.grid, origin, end, |k| ray.push(k));
            for &k in &ray {
                let delta = if ends_in_hit && Some(k) == end_cell { hit } else { miss };
                self.log_odds[k] = (self.log_odds[k] + delta).clamp(-clamp, clamp);
                self.seen[k] = true;
                changed.push(k);
            }
        }
        changed.sort_unstable();
        changed.dedup();
        for k in changed {
            let state = self.state_of(k);
            if state != self.grid.cells[k] {
                self.grid.cells[k] = state;
                update.cells_changed += 1;
                update.changes.push((k, state));
                let (i, j) = (k % self.grid.width, k / self.grid.width);
                touched = touched.union(CellRegion::cell(i, j));
            }
        }
        if update.cells_changed > 0 {
            update.newly_blocked = self.reinflate(touched);
        }
        update
    }

    /// The state a cell's log-odds says.
    fn state_of(&self, k: usize) -> Cell {
        let l = self.log_odds[k] as f64;
        if l > self.cfg.occupied_above {
            Cell::Occupied
        } else if l < self.cfg.free_below {
            Cell::Free
        } else {
            Cell::Unknown
        }
    }

    /// Recomputes the costs around `changed` (and the search blocks over
    /// them); returns how many cells became impassable.
    fn reinflate(&mut self, changed: CellRegion) -> usize {
        let reach = inflation_reach_cells(&self.plan, self.grid.resolution_m);
        let region = changed.grown(reach, self.grid.width, self.grid.height);
        let before: Vec<u8> = region_cells(region, self.grid.width).map(|k| self.costs.cost[k]).collect();
        let factor = search_factor(&self.grid, &self.plan);
        let blocks = CellRegion {
            lo: [region.lo[0] / factor, region.lo[1] / factor],
            hi: [region.hi[0].div_ceil(factor), region.hi[1].div_ceil(factor)],
        };
        let coarse_before: Vec<u8> = match &self.coarse {
            Some(coarse) => region_cells(blocks, coarse.width).map(|b| coarse.cost[b]).collect(),
            None => Vec::new(),
        };
        inflate_region(&self.grid, &self.plan, self.cfg.unknown_space(), &mut self.costs, region);
        let fine_cells = || region_cells(region, self.grid.width).zip(before.iter().copied());
        match &mut self.coarse {
            Some(coarse) => {
                self.costs.coarsen_region(factor, coarse, region);
                let changed =
                    region_cells(blocks, coarse.width).zip(coarse_before).filter(|&(b, was)| coarse.cost[b] != was).map(|(b, _)| b);
                self.changed_nodes.extend(changed);
            }
            None => {
                let changed: Vec<usize> = fine_cells().filter(|&(k, was)| self.costs.cost[k] != was).map(|(k, _)| k).collect();
                self.changed_nodes.extend(changed);
            }
        }
        fine_cells().filter(|&(k, was)| was < INSCRIBED && self.costs.cost[k] >= INSCRIBED).count()
    }

    /// A plan from `start` to `goal` on the map as known now, by D* Lite:
    /// the search of the last plan to the same goal, repaired where costs
    /// changed since, and rebased on the new start.
    pub fn plan(&mut self, start: (f64, f64), goal: (f64, f64)) -> Result<Plan, PlanError> {
        let map = SearchMap { grid: &self.grid, costs: &self.costs, coarse: self.coarse.as_ref() };
        let ends = SearchEnds::of(map, start, goal, &self.plan)?;
        let graph = map.graph();
        let search = match &mut self.search {
            Some(search) if search.goal() == ends.goal_node => {
                search.costs_changed(graph, &self.changed_nodes);
                search.move_start(ends.start_node);
                search
            }
            _ => self.search.insert(DStarLite::new(graph, ends.start_node, ends.goal_node, self.plan.cost_weight)),
        };
        self.changed_nodes.clear();
        let nodes = match search.path(graph) {
            Some((nodes, _)) => nodes,
            // No path, or one the search cannot trace down (counted: the
            // tests expect none): A* decides.
            None => {
                let found = astar_cells(graph, ends.start_node, ends.goal_node, self.plan.cost_weight);
                self.astar_fallbacks += u64::from(found.is_some());
                found.ok_or_else(|| ends.unreachable(&self.plan))?.0
            }
        };
        Ok(ends.plan(map, &nodes, &self.plan))
    }

    /// Plans that the incremental search could not trace and A* made.
    pub fn astar_fallbacks(&self) -> u64 {
        self.astar_fallbacks
    }

    /// [`OnlineMap::plan`] by a fresh A* search, without the incremental
    /// search (the reference it is tested and timed against).
    pub fn plan_astar(&self, start: (f64, f64), goal: (f64, f64)) -> Result<Plan, PlanError> {
        plan_search(SearchMap { grid: &self.grid, costs: &self.costs, coarse: self.coarse.as_ref() }, start, goal, &self.plan)
    }

    /// [`OnlineMap::plan`] with every cell that the prior calls occupied
    /// and no beam has reached made passable at the highest cost, as is
    /// the space it blocks: the way on when a stale map closes every route
    /// (the robot goes to look). Crossing a doubted wall so costs about
    /// four times the width of its inflated band, so the plan doubts as
    /// few walls as it can.
    pub fn plan_doubting_prior(&self, start: (f64, f64), goal: (f64, f64)) -> Result<Plan, PlanError> {
        let mut doubted = self.grid.clone();
        for (k, c) in doubted.cells.iter_mut().enumerate() {
            if *c == Cell::Occupied && !self.seen[k] {
                *c = Cell::Unknown;
            }
        }
        let mut costs = CostMap { width: doubted.width, height: doubted.height, cost: vec![0; doubted.cells.len()] };
        inflate_region(&doubted, &self.plan, self.cfg.unknown_space(), &mut costs, CellRegion::all(&doubted));
        for (cost, &believed) in costs.cost.iter_mut().zip(&self.costs.cost) {
            if *cost < INSCRIBED && believed >= INSCRIBED {
                *cost = 252;
            }
        }
        let factor = search_factor(&doubted, &self.plan);
        let coarse = (factor > 1).then(|| costs.coarsen(factor));
        plan_search(SearchMap { grid: &doubted, costs: &costs, coarse: coarse.as_ref() }, start, goal, &self.plan)
    }

    /// Whether a plan may still go through every point of `path` (on the
    /// search blocks it was planned on; its last point, the goal, on its cell).
    pub fn path_clear(&self, path: &[(f64, f64)]) -> bool {
        let factor = search_factor(&self.grid, &self.plan);
        let last = path.len().saturating_sub(1);
        path.iter().enumerate().all(|(n, &(x, y))| {
            let Some((i, j)) = self.grid.world_to_cell(x, y) else { return false };
            match &self.coarse {
                Some(coarse) if n < last => coarse.passable((j / factor) * coarse.width + i / factor),
                _ => self.costs.passable(j * self.grid.width + i),
            }
        })
    }

    /// How the cells a beam reached compare with `truth` (the same grid's
    /// true cells): how many are known (free or occupied) and the fraction
    /// of those whose state is the true one.
    pub fn accuracy(&self, truth: &OccupancyGrid) -> MapAccuracy {
        let (mut observed, mut right) = (0usize, 0usize);
        for (k, &seen) in self.seen.iter().enumerate() {
            let state = self.grid.cells[k];
            if seen && state != Cell::Unknown {
                observed += 1;
                let true_state = if truth.cells[k] == Cell::Free { Cell::Free } else { Cell::Occupied };
                right += usize::from(state == true_state);
            }
        }
        MapAccuracy { cells_observed: observed, accuracy: if observed == 0 { 1.0 } else { right as f64 / observed as f64 } }
    }
}

/// How a built map compares with the true world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MapAccuracy {
    /// Cells a beam reached whose state is known.
    pub cells_observed: usize,
    /// The fraction of them whose state is the true one (1 when none).
    pub accuracy: f64,
}

/// Row-major indices of the cells of `region`.
fn region_cells(region: CellRegion, width: usize) -> impl Iterator<Item = usize> + Clone {
    (region.lo[1]..region.hi[1]).flat_map(move |j| (region.lo[0]..region.hi[0]).map(move |i| j * width + i))
}

/// Visits the cells a segment from `from` to `to` (world, m) passes
/// through, in order, both ends' cells included, stopping where it leaves
/// the grid (Amanatides & Woo's traversal).
pub fn traverse(grid: &OccupancyGrid, from: [f64; 2], to: [f64; 2], mut visit: impl FnMut(usize)) {
    let res = grid.resolution_m;
    let local = |k: usize, v: f64| (v - grid.origin[k]) / res;
    let (fx, fy, tx, ty) = (local(0, from[0]), local(1, from[1]), local(0, to[0]), local(1, to[1]));
    let (mut i, mut j) = (fx.floor() as i64, fy.floor() as i64);
    let (end_i, end_j) = (tx.floor() as i64, ty.floor() as i64);
    let (dx, dy) = (tx - fx, ty - fy);
    let axis = |d: f64, f: f64, cell: i64| -> (i64, f64, f64) {
        if d > 0.0 {
            (1, ((cell + 1) as f64 - f) / d, 1.0 / d)
        } else if d < 0.0 {
            (-1, (f - cell as f64) / -d, -1.0 / d)
        } else {
            (0, f64::INFINITY, f64::INFINITY)
        }
    };
    let ((si, mut ti, dti), (sj, mut tj, dtj)) = (axis(dx, fx, i), axis(dy, fy, j));
    let steps = (end_i - i).abs() + (end_j - j).abs();
    for _ in 0..=steps {
        if i < 0 || j < 0 || i >= grid.width as i64 || j >= grid.height as i64 {
            return;
        }
        visit(j as usize * grid.width + i as usize);
        if ti < tj {
            i += si;
            ti += dti;
        } else {
            j += sj;
            tj += dtj;
        }
    }
}

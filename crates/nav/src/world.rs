//! Worlds to navigate: planner geometry as simulator walls, mazes and map
//! files as one [`World`], random start/goal pairs in it.

use std::path::Path;

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use slither_plan::{
    Cell, CellRegion, CostMap, FreeComponents, Maze, MazeConfig, MazeSize, OccupancyGrid, PlanConfig, inflate, plan_on, read_map,
};
use slither_sim::WallBox;
pub use slither_task::maze_walls;

/// The world's settings beside the navigator's: wall height, maze cell
/// size and clutter (`--wall-height`, `--cell`, `--clutter`, `[world]` in
/// a params file).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldSettings {
    /// Height of the walls, m (SPEC §5: 1.0).
    pub wall_height_m: f64,
    /// Side of a maze cell, m (SPEC §10: 3.0; the body is 1.8 m long).
    pub cell_m: f64,
    /// Rocks per 100 m² of free floor (SPEC §10: 0, none).
    pub clutter_per_100m2: f64,
}

impl Default for WorldSettings {
    fn default() -> Self {
        let maze = MazeConfig::default();
        WorldSettings { wall_height_m: maze.wall_height_m, cell_m: maze.cell_m, clutter_per_100m2: 0.0 }
    }
}

/// The clutter density of SPEC §10's suite when none is named: rocks per
/// 100 m² of free floor (about one per 3 m maze cell every three cells).
pub const DEFAULT_CLUTTER_PER_100M2: f64 = 4.0;
/// The most rocks per 100 m² a world may ask for.
pub const MAX_CLUTTER_PER_100M2: f64 = 50.0;
/// Rock radii, m (SPEC §10).
pub const ROCK_RADIUS_M: (f64, f64) = (0.1, 0.4);
/// Rock height, m (SPEC §10).
pub const ROCK_HEIGHT_M: f64 = 1.0;
/// Rocks keep this far from every maze cell centre, m: start and goal are
/// cell centres, and the body is laid out there.
pub const ROCK_CLEAR_OF_CELL_CENTRES_M: f64 = 0.6;
/// Tries per rock before the density is judged not to fit.
pub const ROCK_TRIES: usize = 40;

impl WorldSettings {
    /// A maze's geometry with these settings.
    pub fn maze(&self) -> MazeConfig {
        MazeConfig { cell_m: self.cell_m, wall_height_m: self.wall_height_m, ..MazeConfig::default() }
    }

    /// Checks both, naming the bad one and its range.
    pub fn validate(&self) -> crate::Result<()> {
        let wall = MazeConfig::default().wall_thickness_m;
        if !(self.cell_m.is_finite() && self.cell_m > wall) {
            return Err(crate::error::input!(
                "a maze cell must be a finite number of metres larger than the {wall} m walls, got {}",
                self.cell_m
            ));
        }
        if !(self.wall_height_m.is_finite() && self.wall_height_m > 0.0) {
            return Err(crate::error::input!("the wall height must be a finite number of metres > 0, got {}", self.wall_height_m));
        }
        let d = self.clutter_per_100m2;
        if !(d.is_finite() && (0.0..=MAX_CLUTTER_PER_100M2).contains(&d)) {
            return Err(crate::error::input!("the clutter must be 0 to {MAX_CLUTTER_PER_100M2} rocks per 100 m² of free floor, got {d}"));
        }
        Ok(())
    }
}

/// A map to navigate: its occupancy grid, the simulator's walls, and for a
/// maze the maze itself.
#[derive(Clone, Debug)]
pub struct World {
    /// What the planner sees.
    pub grid: OccupancyGrid,
    /// What the robot touches.
    pub walls: Vec<WallBox>,
    /// The maze, when the world is one.
    pub maze: Option<Maze>,
    /// A name for people ("5×4 maze, seed 3", a map file's path).
    pub label: String,
    /// Where it came from, for provenance.
    pub source: WorldSource,
    /// The inflated cost map for the planner settings it was made with.
    costs: std::sync::OnceLock<(PlanConfig, std::sync::Arc<CostMap>)>,
}

/// Where a world came from, as provenance records it (JSON: an object
/// whose `kind` names the variant).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum WorldSource {
    /// A Kruskal maze (SPEC §5).
    Maze {
        /// Cells across.
        width: usize,
        /// Cells up.
        height: usize,
        /// Its name for people.
        label: String,
        /// Cell side, m.
        cell_m: f64,
        /// Wall height, m.
        wall_height_m: f64,
        /// The seed it was drawn with (None: a maze given whole).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        seed: Option<u64>,
        /// Rocks per 100 m² of free floor (SPEC §10), when any.
        #[serde(default, skip_serializing_if = "no_clutter")]
        clutter_per_100m2: f64,
    },
    /// A ROS map file.
    Map {
        /// The YAML file.
        path: String,
        /// SHA-256 of the YAML file.
        yaml_sha256: String,
        /// SHA-256 of the image it names.
        image_sha256: String,
        /// Wall height, m.
        wall_height_m: f64,
        /// Rocks per 100 m² of free floor (SPEC §10), when any.
        #[serde(default, skip_serializing_if = "no_clutter")]
        clutter_per_100m2: f64,
    },
    /// An occupancy grid given whole.
    Grid {
        /// Its name for people.
        label: String,
        /// Wall height, m.
        wall_height_m: f64,
        /// Rocks per 100 m² of free floor (SPEC §10), when any.
        #[serde(default, skip_serializing_if = "no_clutter")]
        clutter_per_100m2: f64,
    },
    /// A fresh maze per episode, sides from `sides[0]` to `sides[1]` (eval).
    Mazes {
        /// Smallest and largest side, cells.
        sides: [usize; 2],
        /// Wall height, m.
        wall_height_m: f64,
        /// Cell side, m.
        #[serde(default = "default_cell_m")]
        cell_m: f64,
        /// Rocks per 100 m² of free floor (SPEC §10), when any.
        #[serde(default, skip_serializing_if = "no_clutter")]
        clutter_per_100m2: f64,
    },
    /// SPEC §4's local task on open ground (eval --local).
    Local {
        /// The task in words.
        task: String,
    },
}

fn no_clutter(per_100m2: &f64) -> bool {
    *per_100m2 == 0.0
}

impl WorldSource {
    /// Records `per_100m2` rocks per 100 m² (a world made of a maze, a map
    /// or a grid; the others have none).
    pub(crate) fn set_clutter(&mut self, per_100m2: f64) {
        match self {
            WorldSource::Maze { clutter_per_100m2, .. }
            | WorldSource::Map { clutter_per_100m2, .. }
            | WorldSource::Grid { clutter_per_100m2, .. }
            | WorldSource::Mazes { clutter_per_100m2, .. } => *clutter_per_100m2 = per_100m2,
            WorldSource::Local { .. } => {}
        }
    }
}

/// A global plan made in a [`World`], with the cost map it was made on.
#[derive(Clone, Debug)]
pub struct Route {
    /// The A* path and its waypoints.
    pub plan: slither_plan::Plan,
    /// The inflated cost map (the world's cached one).
    pub costs: std::sync::Arc<CostMap>,
    /// Time A* took, ms.
    pub plan_ms: f64,
}

impl Route {
    /// One line for people: length, start, goal, waypoints, time.
    pub fn text(&self) -> String {
        let p = &self.plan;
        let (s, g) = (p.start, p.goal);
        format!(
            "plan: {:.1} m from ({:.2}, {:.2}) to ({:.2}, {:.2}), {} waypoints, {:.1} ms",
            p.length_m,
            s.0,
            s.1,
            g.0,
            g.1,
            p.waypoints.len(),
            self.plan_ms
        )
    }

    /// `slither plan --json`'s object: start, goal, length, waypoints, time.
    pub fn summary_json(&self) -> serde_json::Value {
        let p = &self.plan;
        serde_json::json!({"start": p.start, "goal": p.goal, "path_length_m": p.length_m, "waypoints": p.waypoints, "plan_ms": self.plan_ms})
    }
}

fn default_cell_m() -> f64 {
    MazeConfig::default().cell_m
}

impl World {
    /// The world a maze size or a map file names, the maze and its clutter
    /// drawn with `seed` (rocks keep clear of the planner's clearance `plan`
    /// and of the given start and goal, `keep_clear`).
    pub fn of(
        maze: Option<MazeSize>,
        map: Option<&Path>,
        seed: u64,
        settings: &WorldSettings,
        plan: &PlanConfig,
        keep_clear: &[(f64, f64)],
    ) -> crate::Result<World> {
        let world = match (maze, map) {
            (Some(size), _) => World::maze_with(size.width, size.height, seed, settings.maze()),
            (None, Some(path)) => World::map(path, settings.wall_height_m)?,
            (None, None) => return Err(crate::error::input!("give a maze size (WxH) or a map file (YAML)")),
        };
        world.with_clutter(settings.clutter_per_100m2, seed, plan, keep_clear)
    }

    /// This world with `per_100m2` rocks per 100 m² of its free floor (SPEC
    /// §10): vertical cylinders of radius 0.1–0.4 m and 1 m tall, at random
    /// places drawn from `seed`, each on free floor. They keep
    /// [`ROCK_CLEAR_OF_CELL_CENTRES_M`] plus their radius from a maze's cell
    /// centres, where start and goal go, and from the points `keep_clear`
    /// (a start and goal given). A rock is kept only if the free space around it
    /// stays connected under the planner's clearance (`plan`), so no rock cuts
    /// a route; a density that does not fit in [`ROCK_TRIES`] tries a rock is
    /// refused in one line.
    pub fn with_clutter(mut self, per_100m2: f64, seed: u64, plan: &PlanConfig, keep_clear: &[(f64, f64)]) -> crate::Result<World> {
        if !(per_100m2.is_finite() && (0.0..=MAX_CLUTTER_PER_100M2).contains(&per_100m2)) {
            return Err(crate::error::input!(
                "the clutter must be 0 to {MAX_CLUTTER_PER_100M2} rocks per 100 m² of free floor, got {per_100m2}"
            ));
        }
        if per_100m2 == 0.0 {
            return Ok(self);
        }
        let res = self.grid.resolution_m;
        let free: Vec<usize> = (0..self.grid.cells.len()).filter(|&k| self.grid.cells[k] == Cell::Free).collect();
        let wanted = (per_100m2 * free.len() as f64 * res * res / 100.0).round() as usize;
        let mut search = SearchBlocks::new(&self.grid, plan);
        let mut centres: Vec<(f64, f64)> = match &self.maze {
            Some(m) => (0..m.width * m.height).map(|k| m.cell_centre(k % m.width, k / m.width)).collect(),
            None => Vec::new(),
        };
        centres.extend_from_slice(keep_clear);
        let mut rng = StdRng::seed_from_u64(seed ^ 0xC1077E4);
        let (mut placed, mut tries) = (0, 0);
        while placed < wanted && tries < ROCK_TRIES * wanted {
            tries += 1;
            let k = free[rng.random_range(0..free.len())];
            let (x, y) = self.grid.cell_centre(k % self.grid.width, k / self.grid.width);
            let centre = [x + rng.random_range(-0.5..0.5) * res, y + rng.random_range(-0.5..0.5) * res];
            let radius = rng.random_range(ROCK_RADIUS_M.0..=ROCK_RADIUS_M.1);
            let clear = |&(cx, cy): &(f64, f64)| (cx - centre[0]).hypot(cy - centre[1]) >= ROCK_CLEAR_OF_CELL_CENTRES_M + radius;
            if !centres.iter().all(clear) || !self.disc_is_free(centre, radius) {
                continue;
            }
            if search.place_keeping_connected(&mut self.grid, plan, centre, radius) {
                self.walls.push(WallBox::rock(centre, radius, ROCK_HEIGHT_M));
                placed += 1;
            }
        }
        if placed < wanted {
            return Err(crate::error::input!(
                "clutter {per_100m2} per 100 m²: only {placed} of {wanted} rocks fit in {} without cutting its free floor apart; ask for fewer",
                self.label
            ));
        }
        self.costs = Default::default();
        self.label = format!("{}, {per_100m2} rocks per 100 m²", self.label);
        self.source.set_clutter(per_100m2);
        Ok(self)
    }

    /// Whether every cell whose centre lies in the disc is free.
    fn disc_is_free(&self, centre: [f64; 2], radius: f64) -> bool {
        let g = &self.grid;
        let r = disc_cells(g, centre, radius);
        (r.lo[1]..r.hi[1]).all(|j| {
            (r.lo[0]..r.hi[0]).all(|i| {
                let (x, y) = g.cell_centre(i, j);
                // The test `fill_disc` makes, so the two agree on the rim.
                (x - centre[0]).powi(2) + (y - centre[1]).powi(2) > radius * radius || g.get(i, j) == Cell::Free
            })
        })
    }

    /// The global plan from [`World::endpoints`]' start and goal (a maze's
    /// corners, a map's random pair, unless given) on the cached cost map.
    pub fn route(&self, seed: u64, plan: &PlanConfig, start: Option<(f64, f64)>, goal: Option<(f64, f64)>) -> crate::Result<Route> {
        let ends = self.endpoints(seed, plan, start, goal, true)?;
        let costs = self.costs(plan);
        let started = std::time::Instant::now();
        let p = plan_on(&self.grid, &costs, ends.start, ends.goal, plan)?;
        Ok(Route { plan: p, costs, plan_ms: started.elapsed().as_secs_f64() * 1e3 })
    }

    /// A `width` × `height` Kruskal maze (SPEC §5) of 3 m cells with walls `wall_height_m` tall.
    pub fn maze(width: usize, height: usize, seed: u64, wall_height_m: f64) -> World {
        World::maze_with(width, height, seed, MazeConfig { wall_height_m, ..MazeConfig::default() })
    }

    /// A `width` × `height` Kruskal maze with the geometry `config`.
    pub fn maze_with(width: usize, height: usize, seed: u64, config: MazeConfig) -> World {
        let maze = Maze::kruskal(width, height, seed, config);
        let mut world = World::from_maze(maze, World::maze_label(width, height, seed));
        if let WorldSource::Maze { seed: kept, .. } = &mut world.source {
            *kept = Some(seed);
        }
        world
    }

    /// How a maze world is named for people ("5×4 maze, seed 3").
    pub fn maze_label(width: usize, height: usize, seed: u64) -> String {
        format!("{width}×{height} maze, seed {seed}")
    }

    /// A world made of an existing maze.
    pub fn from_maze(maze: Maze, label: String) -> World {
        let source = WorldSource::Maze {
            width: maze.width,
            height: maze.height,
            label: label.clone(),
            cell_m: maze.config.cell_m,
            wall_height_m: maze.config.wall_height_m,
            seed: None,
            clutter_per_100m2: 0.0,
        };
        World {
            grid: OccupancyGrid::from_maze(&maze, 0.1),
            walls: maze_walls(&maze),
            label,
            maze: Some(maze),
            source,
            costs: Default::default(),
        }
    }

    /// A ROS map file (YAML + image); occupied and unknown cells become walls.
    pub fn map(yaml_path: &Path, wall_height_m: f64) -> crate::Result<World> {
        let (grid, yaml, image) = read_map(yaml_path)?;
        let mut world = World::from_grid(grid, wall_height_m, yaml_path.display().to_string());
        world.source = WorldSource::Map {
            path: yaml_path.display().to_string(),
            yaml_sha256: crate::digest::sha256_hex(&yaml),
            image_sha256: crate::digest::sha256_hex(&image),
            wall_height_m,
            clutter_per_100m2: 0.0,
        };
        Ok(world)
    }

    /// A world made of an occupancy grid.
    pub fn from_grid(grid: OccupancyGrid, wall_height_m: f64, label: String) -> World {
        let source = WorldSource::Grid { label: label.clone(), wall_height_m, clutter_per_100m2: 0.0 };
        World { walls: grid_walls(&grid, wall_height_m), grid, maze: None, label, source, costs: Default::default() }
    }

    /// The same world with other simulator walls (the planner's grid stays).
    pub fn with_walls(mut self, walls: Vec<WallBox>) -> World {
        self.walls = walls;
        self
    }

    /// The planner's inflated cost map for `plan`: computed on first use
    /// and kept, so endpoints, the first plan and every replan share one
    /// (other settings than the first compute a fresh one).
    pub fn costs(&self, plan: &PlanConfig) -> std::sync::Arc<CostMap> {
        if let Some((kept, costs)) = self.costs.get()
            && kept == plan
        {
            return costs.clone();
        }
        let costs = std::sync::Arc::new(inflate(&self.grid, plan));
        let _ = self.costs.set((plan.clone(), costs.clone()));
        costs
    }

    /// Random distinct start and goal for `seed`: maze cell centres, or cell
    /// centres of one connected part of a map's inflated free space (the
    /// largest; SLAM maps often have several), drawn until the planner joins
    /// them (`rejected` counts the draws it could not).
    pub fn random_endpoints(&self, seed: u64, plan: &PlanConfig) -> crate::Result<Endpoints> {
        self.endpoints(seed, plan, None, None, false)
    }

    /// A maze's start and goal: as given, else its corner cells (`corners`)
    /// or two distinct random cells at least `plan.min_endpoint_distance_m`
    /// apart along the plan (any two cells are, where cells are that wide).
    fn maze_endpoints(
        &self,
        m: &Maze,
        rng: &mut StdRng,
        plan: &PlanConfig,
        start: Option<(f64, f64)>,
        goal: Option<(f64, f64)>,
        corners: bool,
    ) -> crate::Result<Endpoints> {
        let n = m.width * m.height;
        if n < 2 {
            return Err(crate::error::input!("a maze needs at least 2 cells to have a start and a goal"));
        }
        let clear_m = plan.robot_half_width_m + plan.margin_m;
        let corridor_m = m.config.cell_m - m.config.wall_thickness_m;
        if corridor_m <= 2.0 * clear_m {
            return Err(crate::error::input!(
                "a {} m cell leaves {corridor_m:.2} m between walls, no more than the {:.2} m the planner keeps clear ({clear_m:.2} m a side: plan.robot_half_width_m + plan.margin_m); use cells over {:.2} m",
                m.config.cell_m,
                2.0 * clear_m,
                2.0 * clear_m + m.config.wall_thickness_m
            ));
        }
        let centre = |k: usize| m.cell_centre(k % m.width, k / m.width);
        let mut too_close = 0;
        loop {
            let (s, g) = if corners {
                (0, n - 1)
            } else {
                let s = rng.random_range(0..n);
                let g = rng.random_range(0..n - 1);
                (s, if g >= s { g + 1 } else { g })
            };
            let ends = Endpoints { start: start.unwrap_or(centre(s)), goal: goal.unwrap_or(centre(g)), rejected: 0, too_close };
            let min_m = plan.min_endpoint_distance_m;
            if corners || (start.is_some() && goal.is_some()) || m.config.cell_m >= min_m {
                return Ok(ends);
            }
            let far = plan_on(&self.grid, &self.costs(plan), ends.start, ends.goal, plan).is_ok_and(|p| p.length_m >= min_m);
            if far || too_close >= 100 {
                return if far {
                    Ok(ends)
                } else {
                    Err(crate::error::input!("{}: no two cells {min_m} m apart along the plan in 100 draws", self.label))
                };
            }
            too_close += 1;
        }
    }

    /// The one rule for start and goal that plan, navigate, eval, demo and
    /// Python share: a given point is kept as it is (an explicit pair that
    /// cannot be joined then fails `unreachable` when navigating); a missing
    /// one is the maze's corner cell (`corners`) or a random cell centre; on
    /// a map, a missing goal is drawn from the part of the free space that
    /// holds the start, a missing start from the part holding the goal, and
    /// two missing ones from the largest part.
    pub fn endpoints(
        &self,
        seed: u64,
        plan: &PlanConfig,
        start: Option<(f64, f64)>,
        goal: Option<(f64, f64)>,
        corners: bool,
    ) -> crate::Result<Endpoints> {
        let mut rng = StdRng::seed_from_u64(seed ^ 0x57A2_7600);
        if let Some(m) = &self.maze {
            return self.maze_endpoints(m, &mut rng, plan, start, goal, corners);
        }
        let costs = self.costs(plan);
        let parts = FreeComponents::of(&costs);
        let largest = parts.largest().ok_or_else(|| {
            crate::error::input!(
                "{}: no free space is left once obstacles are inflated by {:.2} m (the robot's half-width plus margin); check the map or lower the margin",
                self.label,
                plan.robot_half_width_m + plan.margin_m
            )
        })?;
        if let (Some(start), Some(goal)) = (start, goal) {
            return Ok(Endpoints { start, goal, rejected: 0, too_close: 0 });
        }
        let part_of = |p: (f64, f64)| {
            self.grid.world_to_cell(p.0, p.1).map(|(i, j)| parts.label[j * self.grid.width + i]).filter(|&l| l != FreeComponents::BLOCKED)
        };
        let given = start.or(goal);
        let part = given.and_then(part_of).unwrap_or(largest);
        let cells = parts.cells(part);
        self.draw_pair(&cells, &costs, plan, start, goal, &mut rng)
    }

    /// A random pair of cell centres of `cells` (or the one given), at
    /// least `plan.min_endpoint_distance_m` apart along a plan that joins them.
    fn draw_pair(
        &self,
        cells: &[usize],
        costs: &CostMap,
        plan: &PlanConfig,
        start: Option<(f64, f64)>,
        goal: Option<(f64, f64)>,
        rng: &mut StdRng,
    ) -> crate::Result<Endpoints> {
        let centre = |k: usize| self.grid.cell_centre(k % self.grid.width, k / self.grid.width);
        let min_m = plan.min_endpoint_distance_m;
        let (w, h) = part_extent(&self.grid, cells);
        if w.hypot(h) < min_m {
            return Err(crate::error::input!(
                "{}: the free part to draw endpoints in is {w:.1} m × {h:.1} m, too small for a start and a goal {min_m} m apart (plan.min_endpoint_distance_m)",
                self.label
            ));
        }
        let (mut rejected, mut too_close) = (0, 0);
        for _ in 0..100 {
            let a = centre(cells[rng.random_range(0..cells.len())]);
            let b = centre(cells[rng.random_range(0..cells.len())]);
            let (s, g) = match (start, goal) {
                (Some(s), None) => (s, b),
                (None, Some(g)) => (a, g),
                _ => (a, b),
            };
            if (s.0 - g.0).hypot(s.1 - g.1) < 1e-9 {
                continue;
            }
            // The part is connected on the fine grid; the planner's coarser
            // search can still miss a narrow passage: draw again then, and
            // also when the pair is closer than the minimum along the plan.
            match plan_on(&self.grid, costs, s, g, plan) {
                Ok(p) if p.length_m >= min_m => return Ok(Endpoints { start: s, goal: g, rejected, too_close }),
                Ok(_) => too_close += 1,
                Err(slither_plan::PlanError::Config(e)) => return Err(crate::error::input!("bad planner config: {e}")),
                Err(_) => rejected += 1,
            }
        }
        Err(crate::error::input!(
            "{}: 100 random start/goal pairs in one part of the free space, none joined by the planner at least {min_m} m apart",
            self.label
        ))
    }
}

/// The extent (width, height) of a set of grid cells, m: the span of their
/// centres plus one cell.
fn part_extent(grid: &OccupancyGrid, cells: &[usize]) -> (f64, f64) {
    let (mut lo, mut hi) = ((usize::MAX, usize::MAX), (0, 0));
    for &k in cells {
        let (i, j) = (k % grid.width, k / grid.width);
        lo = (lo.0.min(i), lo.1.min(j));
        hi = (hi.0.max(i), hi.1.max(j));
    }
    let cell = grid.resolution_m;
    ((hi.0 + 1).saturating_sub(lo.0) as f64 * cell, (hi.1 + 1).saturating_sub(lo.1) as f64 * cell)
}

/// A start and a goal, and how many random draws were rejected on the way.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Endpoints {
    /// Start, m.
    pub start: (f64, f64),
    /// Goal, m.
    pub goal: (f64, f64),
    /// Random pairs the planner could not join (0 for mazes and given pairs).
    pub rejected: u32,
    /// Random pairs closer than `plan.min_endpoint_distance_m` along the plan.
    pub too_close: u32,
}

/// The planner's view of a world as rocks are added: its inflated costs
/// and the blocks A* searches (a block is passable when all its cells are),
/// both kept up to date around each rock.
struct SearchBlocks {
    costs: CostMap,
    blocks: CostMap,
    factor: usize,
}

impl SearchBlocks {
    fn new(grid: &OccupancyGrid, plan: &PlanConfig) -> SearchBlocks {
        let factor = slither_plan::search_factor(grid, plan);
        let costs = inflate(grid, plan);
        SearchBlocks { blocks: costs.coarsen(factor), costs, factor }
    }

    /// Writes the rock into `grid` and the costs, and keeps it if every
    /// block it makes impassable has a way round within a few blocks: the
    /// passable blocks beside them stay joined (side steps only, as A*
    /// cuts no corner), so no route through the world is cut. A local test,
    /// sufficient, and cheap for any world size. Otherwise takes it out
    /// again and returns false.
    fn place_keeping_connected(&mut self, grid: &mut OccupancyGrid, plan: &PlanConfig, centre: [f64; 2], radius: f64) -> bool {
        let region = reach_of(grid, plan, centre, radius);
        let f = self.factor;
        let (w, h) = (self.blocks.width, self.blocks.height);
        // The blocks the rock's inflation touches, and a margin to go round.
        let window = CellRegion { lo: [region.lo[0] / f, region.lo[1] / f], hi: [region.hi[0].div_ceil(f), region.hi[1].div_ceil(f)] }
            .grown(3, w, h);
        let inside = |k: usize| (window.lo[0]..window.hi[0]).contains(&(k % w)) && (window.lo[1]..window.hi[1]).contains(&(k / w));
        let was_passable: std::collections::HashSet<usize> = (window.lo[1]..window.hi[1])
            .flat_map(|j| (window.lo[0]..window.hi[0]).map(move |i| j * w + i))
            .filter(|&k| self.blocks.passable(k))
            .collect();
        self.write(grid, plan, centre, radius, Cell::Occupied);
        let sides = |k: usize| {
            let (i, j) = (k % w, k / w);
            [(i > 0).then(|| k - 1), (i + 1 < w).then(|| k + 1), (j > 0).then(|| k - w), (j + 1 < h).then(|| k + w)]
                .into_iter()
                .flatten()
                .filter(move |&n| inside(n))
        };
        let passable = |k: usize| self.blocks.passable(k);
        let cells = (window.lo[1]..window.hi[1]).flat_map(|j| (window.lo[0]..window.hi[0]).map(move |i| j * w + i));
        let rim: Vec<usize> = cells.filter(|&k| passable(k) && sides(k).any(|n| was_passable.contains(&n) && !passable(n))).collect();
        let joined = match rim.first() {
            None => true,
            Some(&first) => {
                let mut seen = std::collections::HashSet::from([first]);
                let mut stack = vec![first];
                while let Some(k) = stack.pop() {
                    for n in sides(k) {
                        if passable(n) && seen.insert(n) {
                            stack.push(n);
                        }
                    }
                }
                rim.iter().all(|k| seen.contains(k))
            }
        };
        if !joined {
            self.write(grid, plan, centre, radius, Cell::Free);
        }
        joined
    }

    /// Sets the rock's cells to `cell` and recomputes the costs and blocks
    /// its inflation reaches.
    fn write(&mut self, grid: &mut OccupancyGrid, plan: &PlanConfig, centre: [f64; 2], radius: f64, cell: Cell) {
        grid.fill_disc(centre, radius, cell);
        let region = reach_of(grid, plan, centre, radius);
        slither_plan::inflate_region(grid, plan, slither_plan::UnknownSpace::Obstacle, &mut self.costs, region);
        self.costs.coarsen_region(self.factor, &mut self.blocks, region);
    }
}

/// The cells around the disc of `radius` about `centre` (its bounding box,
/// clipped to the grid).
fn disc_cells(grid: &OccupancyGrid, centre: [f64; 2], radius: f64) -> CellRegion {
    let at = |v: f64, k: usize, n: usize| (((v - grid.origin[k]) / grid.resolution_m).floor().max(0.0) as usize).min(n);
    CellRegion {
        lo: [at(centre[0] - radius, 0, grid.width), at(centre[1] - radius, 1, grid.height)],
        hi: [(at(centre[0] + radius, 0, grid.width) + 1).min(grid.width), (at(centre[1] + radius, 1, grid.height) + 1).min(grid.height)],
    }
}

/// The cells whose cost a rock there may change: the disc's cells grown by
/// the inflation's reach.
fn reach_of(grid: &OccupancyGrid, plan: &PlanConfig, centre: [f64; 2], radius: f64) -> CellRegion {
    let reach = slither_plan::planner::inflation_reach_cells(plan, grid.resolution_m);
    disc_cells(grid, centre, radius).grown(reach, grid.width, grid.height)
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
        done.push(WallBox::block(
            [grid.origin[0] + span.0 as f64 * res, grid.origin[1] + rows.0 as f64 * res],
            [grid.origin[0] + span.1 as f64 * res, grid.origin[1] + (rows.1 + 1) as f64 * res],
            height_m,
        ));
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

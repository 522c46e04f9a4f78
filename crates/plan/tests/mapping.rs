//! Online mapping (SPEC §9): scans in, the map and its costs out.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use slither_plan::mapping::traverse;
use slither_plan::{
    Cell, CellRegion, CostMap, MapConfig, OccupancyGrid, OnlineMap, PlanConfig, Rect, UnknownSpace, inflate, inflate_region, load_map,
    save_map,
};

/// The distance from `o` along unit `d` to the nearest of `rects`, if any.
fn ray_to_rects(o: [f64; 2], d: [f64; 2], rects: &[Rect]) -> Option<f64> {
    let mut best: Option<f64> = None;
    for r in rects {
        let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
        for k in 0..2 {
            if d[k].abs() < 1e-12 {
                if o[k] < r.min[k] || o[k] > r.max[k] {
                    t1 = -1.0;
                }
                continue;
            }
            let (a, b) = ((r.min[k] - o[k]) / d[k], (r.max[k] - o[k]) / d[k]);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
        if t0 <= t1 && best.is_none_or(|b| t0 < b) {
            best = Some(t0);
        }
    }
    best
}

/// A 360° scan of `beams` beams from `o` against `rects`, ranges capped at
/// `max_m` (beyond: infinite, as the sensor reports no return).
fn scan(o: [f64; 2], rects: &[Rect], beams: usize, max_m: f64) -> Vec<(f64, f64)> {
    (0..beams)
        .map(|k| {
            let a = -std::f64::consts::PI + k as f64 * std::f64::consts::TAU / beams as f64;
            let r = ray_to_rects(o, [a.cos(), a.sin()], rects).filter(|&r| r <= max_m).unwrap_or(f64::INFINITY);
            (a, r)
        })
        .collect()
}

/// A 6 m × 4 m room with 0.2 m walls, its inside from (1, 1) to (7, 5), in an 8 m × 6 m grid.
fn room() -> (Vec<Rect>, OccupancyGrid) {
    let rects = vec![
        Rect { min: [0.8, 0.8], max: [7.2, 1.0] },
        Rect { min: [0.8, 5.0], max: [7.2, 5.2] },
        Rect { min: [0.8, 0.8], max: [1.0, 5.2] },
        Rect { min: [7.0, 0.8], max: [7.2, 5.2] },
    ];
    let mut truth = OccupancyGrid::new(80, 60, 0.1, [0.0, 0.0]);
    for r in &rects {
        truth.fill_rect(r, Cell::Occupied);
    }
    (rects, truth)
}

fn unknown_like(grid: &OccupancyGrid) -> OccupancyGrid {
    let mut g = grid.clone();
    g.cells.fill(Cell::Unknown);
    g
}

#[test]
fn scans_of_a_room_reproduce_its_walls() {
    let (rects, truth) = room();
    let mut map = OnlineMap::new(&unknown_like(&truth), MapConfig::default(), PlanConfig::default()).unwrap();
    for _ in 0..3 {
        for o in [[2.0, 2.0], [4.0, 3.0], [6.0, 4.0], [2.5, 4.2], [6.2, 1.8]] {
            map.integrate(o, scan(o, &rects, 720, 8.0), 8.0);
        }
    }
    let (w, grid) = (truth.width, map.grid());
    // Every wall cell that faces the inside is occupied in the built map …
    let mut faces = 0;
    for j in 1..truth.height - 1 {
        for i in 1..w - 1 {
            let k = j * w + i;
            let inside = |k: usize| {
                truth.cells[k] == Cell::Free && {
                    let (x, y) = truth.cell_centre(k % w, k / w);
                    (1.0..7.0).contains(&x) && (1.0..5.0).contains(&y)
                }
            };
            if truth.cells[k] == Cell::Occupied && [k - 1, k + 1, k - w, k + w].into_iter().any(inside) {
                faces += 1;
                assert_eq!(grid.cells[k], Cell::Occupied, "wall cell ({i}, {j}) not mapped");
            }
        }
    }
    assert!(faces > 150, "{faces} wall faces");
    // … the inside is free, and what lies behind the walls stays unknown.
    for j in 0..truth.height {
        for i in 0..w {
            let (x, y) = truth.cell_centre(i, j);
            if (1.1..6.9).contains(&x) && (1.1..4.9).contains(&y) {
                assert_eq!(grid.get(i, j), Cell::Free, "inside cell ({i}, {j})");
            }
            if !(0.7..7.3).contains(&x) || !(0.7..5.3).contains(&y) {
                assert_eq!(grid.get(i, j), Cell::Unknown, "outside cell ({i}, {j}) was seen through a wall");
            }
        }
    }
    let acc = map.accuracy(&truth);
    assert!(acc.accuracy >= 0.99 && acc.cells_observed > 2000, "{acc:?}");
}

#[test]
fn a_moved_obstacle_clears_its_old_cells() {
    let (mut rects, truth) = room();
    let mut map = OnlineMap::new(&unknown_like(&truth), MapConfig::default(), PlanConfig::default()).unwrap();
    let o = [2.0, 3.0];
    let post = |x: f64| Rect { min: [x, 2.8], max: [x + 0.4, 3.2] };
    rects.push(post(4.0));
    for _ in 0..10 {
        map.integrate(o, scan(o, &rects, 720, 8.0), 8.0);
    }
    let cell = |map: &OnlineMap, x: f64, y: f64| {
        let (i, j) = map.grid().world_to_cell(x, y).unwrap();
        map.grid().get(i, j)
    };
    assert_eq!(cell(&map, 4.05, 3.0), Cell::Occupied);
    assert!(!map.path_clear(&[(4.2, 3.0)]));
    // The post moves 1.5 m to the side: the old place is seen through again.
    rects.pop();
    rects.push(Rect { min: [4.0, 4.3], max: [4.4, 4.7] });
    for _ in 0..20 {
        map.integrate(o, scan(o, &rects, 720, 8.0), 8.0);
    }
    assert_eq!(cell(&map, 4.05, 3.0), Cell::Free, "the old place is still occupied");
    assert_eq!(cell(&map, 4.05, 4.5), Cell::Occupied, "the new place is not mapped");
    assert!(map.path_clear(&[(4.2, 3.0)]));
}

#[test]
fn nan_beams_are_never_written_and_infinite_ones_only_clear() {
    let (_, truth) = room();
    let mut map = OnlineMap::new(&unknown_like(&truth), MapConfig::default(), PlanConfig::default()).unwrap();
    let o = [4.0, 3.0];
    let nans: Vec<(f64, f64)> = (0..36).map(|k| (k as f64 * 0.17, f64::NAN)).collect();
    let update = map.integrate(o, nans, 4.0);
    assert_eq!(update.beams_skipped, 36);
    assert_eq!(update.cells_changed, 0);
    assert!((0..truth.cells.len()).all(|k| !map.seen(k)));
    for _ in 0..3 {
        map.integrate(o, (0..36).map(|k| (k as f64 * 0.17, f64::INFINITY)), 2.0);
    }
    assert!(map.grid().cells.iter().all(|&c| c != Cell::Occupied));
    let (i, j) = map.grid().world_to_cell(5.5, 3.0).unwrap();
    assert_eq!(map.grid().get(i, j), Cell::Free);
    let (i, j) = map.grid().world_to_cell(6.5, 3.0).unwrap();
    assert_eq!(map.grid().get(i, j), Cell::Unknown, "cleared beyond max range");
}

#[test]
fn plans_go_through_unknown_space_and_around_what_is_seen() {
    let (rects, truth) = room();
    let mut map = OnlineMap::new(&unknown_like(&truth), MapConfig::default(), PlanConfig::default()).unwrap();
    let (start, goal) = ((2.0, 3.0), (6.0, 3.0));
    let first = map.plan(start, goal).unwrap();
    assert!(first.length_m < 4.5, "{}", first.length_m);
    // A wall across the room, seen from the start, cuts the straight path.
    let mut walls = rects.clone();
    walls.push(Rect { min: [3.9, 1.0], max: [4.1, 3.6] });
    for _ in 0..4 {
        map.integrate([2.0, 3.0], scan([2.0, 3.0], &walls, 720, 8.0), 8.0);
    }
    assert!(!map.path_clear(&first.path));
    let detour = map.plan(start, goal).unwrap();
    assert!(map.path_clear(&detour.path));
    assert!(detour.length_m > first.length_m + 1.0, "{} vs {}", detour.length_m, first.length_m);
}

#[test]
fn costs_and_blocks_updated_around_changes_equal_a_full_inflation() {
    let cfg = PlanConfig::default();
    let mut rng = StdRng::seed_from_u64(11);
    for unknown in [UnknownSpace::Obstacle, UnknownSpace::Passable(42)] {
        let mut grid = OccupancyGrid::new(120, 90, 0.1, [0.0, 0.0]);
        for c in grid.cells.iter_mut() {
            let u: f64 = rng.random();
            *c = if u < 0.02 {
                Cell::Occupied
            } else if u < 0.1 {
                Cell::Unknown
            } else {
                Cell::Free
            };
        }
        let full = |g: &OccupancyGrid| {
            let mut costs = CostMap { width: g.width, height: g.height, cost: vec![0; g.cells.len()] };
            inflate_region(g, &cfg, unknown, &mut costs, CellRegion::all(g));
            costs
        };
        if unknown == UnknownSpace::Obstacle {
            assert_eq!(full(&grid).cost, inflate(&grid, &cfg).cost);
        }
        let mut costs = full(&grid);
        let mut coarse = costs.coarsen(2);
        for _ in 0..30 {
            let (i, j) = (rng.random_range(0..grid.width - 5), rng.random_range(0..grid.height - 5));
            let mut changed = CellRegion::cell(i, j);
            for d in 0..5 {
                let k = (j + d) * grid.width + i + d;
                grid.cells[k] = [Cell::Free, Cell::Occupied, Cell::Unknown][rng.random_range(0..3)];
                changed = changed.union(CellRegion::cell(i + d, j + d));
            }
            let reach = slither_plan::planner::inflation_reach_cells(&cfg, grid.resolution_m);
            let region = changed.grown(reach, grid.width, grid.height);
            inflate_region(&grid, &cfg, unknown, &mut costs, region);
            assert_eq!(costs.cost, full(&grid).cost, "{unknown:?}");
            // The A* blocks over them, too.
            costs.coarsen_region(2, &mut coarse, region);
            assert_eq!(coarse.cost, costs.coarsen(2).cost, "{unknown:?} blocks");
        }
    }
}

#[test]
fn traversal_visits_each_cell_once_in_order() {
    let grid = OccupancyGrid::new(20, 20, 0.1, [0.0, 0.0]);
    let mut cells = Vec::new();
    traverse(&grid, [0.05, 0.05], [0.95, 0.35], |k| cells.push(k));
    assert_eq!(cells.first(), Some(&0));
    assert_eq!(cells.last(), Some(&(3 * 20 + 9)));
    assert_eq!(cells.len(), 9 + 3 + 1);
    for pair in cells.windows(2) {
        let (a, b) = ((pair[0] % 20, pair[0] / 20), (pair[1] % 20, pair[1] / 20));
        assert_eq!(a.0.abs_diff(b.0) + a.1.abs_diff(b.1), 1, "{a:?} → {b:?}");
    }
    // A segment that leaves the grid stops at its edge.
    let mut out = Vec::new();
    traverse(&grid, [1.95, 1.0], [3.0, 1.0], |k| out.push(k));
    assert_eq!(out, vec![10 * 20 + 19]);
}

#[test]
fn a_built_map_saves_trinary_and_loads_back() {
    let (rects, truth) = room();
    let mut map = OnlineMap::new(&unknown_like(&truth), MapConfig::default(), PlanConfig::default()).unwrap();
    for _ in 0..3 {
        map.integrate([4.0, 3.0], scan([4.0, 3.0], &rects, 360, 3.0), 3.0);
    }
    let dir = std::env::temp_dir().join(format!("slither-map-built-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let yaml = save_map(map.grid(), &dir, "map_built").unwrap();
    let pgm = std::fs::read(dir.join("map_built.pgm")).unwrap();
    assert!(pgm.contains(&205) && pgm.contains(&254) && pgm.contains(&0), "not trinary");
    let back = load_map(&yaml).unwrap();
    assert_eq!(back.cells, map.grid().cells);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bad_map_settings_are_refused_with_their_range() {
    let bad =
        |cfg: MapConfig| OnlineMap::new(&OccupancyGrid::new(4, 4, 0.1, [0.0, 0.0]), cfg, PlanConfig::default()).unwrap_err().to_string();
    assert!(bad(MapConfig { miss_log_odds: 0.4, ..MapConfig::default() }).contains("miss_log_odds must be < 0"));
    assert!(bad(MapConfig { hit_log_odds: f64::NAN, ..MapConfig::default() }).contains("hit_log_odds must be a finite number"));
    assert!(bad(MapConfig { unknown_cost: 253, ..MapConfig::default() }).contains("0 … 252"));
    assert!(bad(MapConfig { prior_log_odds: 9.0, ..MapConfig::default() }).contains("prior_log_odds must be in"));
}

#[test]
fn a_stale_map_that_closes_every_route_is_doubted_where_no_beam_has_looked() {
    // The room, with two walls across it in the prior that the world does not have.
    let (_, truth) = room();
    let mut prior = truth.clone();
    prior.fill_rect(&Rect { min: [3.0, 1.0], max: [3.1, 5.0] }, Cell::Occupied);
    prior.fill_rect(&Rect { min: [5.0, 1.0], max: [5.1, 5.0] }, Cell::Occupied);
    let map = OnlineMap::new(&prior, MapConfig::default(), PlanConfig::default()).unwrap();
    let (start, goal) = ((2.0, 3.0), (6.0, 3.0));
    assert!(matches!(map.plan_astar(start, goal), Err(slither_plan::PlanError::Unreachable(_))));
    let doubting = map.plan_doubting_prior(start, goal).unwrap();
    // Through both walls, as straight as the room allows.
    assert!(doubting.length_m < 4.6, "{}", doubting.length_m);
    // A goal between the walls: one wall is doubted, not two.
    let between = map.plan_doubting_prior(start, (4.0, 3.0)).unwrap();
    assert!(between.path.iter().all(|p| p.0 < 5.0), "crossed the second wall");
    // Walls a beam has seen are not doubted.
    let mut seen = OnlineMap::new(&prior, MapConfig::default(), PlanConfig::default()).unwrap();
    let mut walls = vec![Rect { min: [3.0, 1.0], max: [3.1, 5.0] }];
    walls.extend(room().0);
    for _ in 0..10 {
        seen.integrate([2.0, 3.0], scan([2.0, 3.0], &walls, 720, 8.0), 8.0);
    }
    assert!(seen.plan_doubting_prior(start, goal).is_err());
}

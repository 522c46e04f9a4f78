//! D* Lite finds paths of A*'s price, before and after costs change and the start moves.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use slither_plan::dstar::DStarLite;
use slither_plan::planner::astar_cells;
use slither_plan::{Cell, CostMap, MapConfig, OccupancyGrid, OnlineMap, PlanConfig};

fn random_costs(rng: &mut StdRng, w: usize, h: usize, blocked: f64) -> CostMap {
    let cost = (0..w * h)
        .map(|_| {
            let u: f64 = rng.random();
            if u < blocked { 254 } else { rng.random_range(0..=252u8) }
        })
        .collect();
    CostMap { width: w, height: h, cost }
}

#[test]
fn prices_equal_astar_as_costs_change_and_the_start_moves() {
    let mut rng = StdRng::seed_from_u64(5);
    let (w, h) = (60, 45);
    let mut compared = 0;
    for _ in 0..20 {
        let mut costs = random_costs(&mut rng, w, h, 0.2);
        let goal = rng.random_range(0..w * h);
        let mut start = rng.random_range(0..w * h);
        costs.cost[goal] = 0;
        costs.cost[start] = 0;
        let mut search = DStarLite::new(&costs, start, goal, 3.0);
        for _ in 0..15 {
            let ours = search.path(&costs);
            let reference = astar_cells(&costs, start, goal, 3.0);
            assert_eq!(ours.as_ref().map(|p| p.1), reference.as_ref().map(|p| p.1), "start {start} goal {goal}");
            if let Some((path, _)) = &ours {
                assert_eq!((path[0], *path.last().unwrap()), (start, goal));
                compared += 1;
                // The robot moves a few cells along the path.
                start = path[path.len().min(4) - 1];
                search.move_start(start);
            }
            // Some cells change cost, some become walls, some open up.
            let mut changed = Vec::new();
            for _ in 0..rng.random_range(1..40) {
                let k = rng.random_range(0..w * h);
                if k != goal && k != start {
                    costs.cost[k] = if rng.random::<f64>() < 0.5 { 254 } else { rng.random_range(0..=252u8) };
                    changed.push(k);
                }
            }
            search.costs_changed(&costs, &changed);
        }
    }
    assert!(compared > 150, "{compared} paths compared");
}

#[test]
fn an_unreachable_goal_has_no_path_and_reopening_finds_it() {
    let mut costs = CostMap { width: 20, height: 10, cost: vec![0; 200] };
    let wall: Vec<usize> = (0..10).map(|j| j * 20 + 10).collect();
    for &k in &wall {
        costs.cost[k] = 255;
    }
    let mut search = DStarLite::new(&costs, 2 * 20 + 2, 5 * 20 + 17, 3.0);
    assert!(search.path(&costs).is_none());
    costs.cost[wall[4]] = 0;
    costs.cost[wall[5]] = 0;
    costs.cost[wall[6]] = 0;
    search.costs_changed(&costs, &wall[4..7]);
    let (path, price) = search.path(&costs).unwrap();
    assert_eq!(Some(price), astar_cells(&costs, 2 * 20 + 2, 5 * 20 + 17, 3.0).map(|p| p.1));
    assert!(path.iter().any(|k| wall[4..7].contains(k)));
}

#[test]
fn an_online_map_plans_as_a_fresh_astar_does() {
    let mut rng = StdRng::seed_from_u64(9);
    let mut truth = OccupancyGrid::new(150, 100, 0.1, [0.0, 0.0]);
    for _ in 0..40 {
        let (i, j) = (rng.random_range(0..140), rng.random_range(0..90));
        for dj in 0..rng.random_range(1..10) {
            for di in 0..rng.random_range(1..10) {
                truth.cells[(j + dj) * 150 + i + di] = Cell::Occupied;
            }
        }
    }
    let mut prior = truth.clone();
    prior.cells.fill(Cell::Unknown);
    let mut map = OnlineMap::new(&prior, MapConfig::default(), PlanConfig::default()).unwrap();
    let goal = (14.0, 9.5);
    let mut at = (0.5, 0.5);
    for step in 0..25 {
        // A scan of a few beams: the true cells along them.
        let beams: Vec<(f64, f64)> = (0..72)
            .map(|b| {
                let a = b as f64 * std::f64::consts::TAU / 72.0;
                let r = (1..40)
                    .map(|t| t as f64 * 0.1)
                    .find(|&r| {
                        truth.world_to_cell(at.0 + r * a.cos(), at.1 + r * a.sin()).is_none_or(|(i, j)| truth.get(i, j) == Cell::Occupied)
                    })
                    .unwrap_or(f64::INFINITY);
                (a, r)
            })
            .collect();
        map.integrate([at.0, at.1], beams, 4.0);
        let (ours, fresh) = (map.plan(at, goal), map.plan_astar(at, goal));
        match (&ours, &fresh) {
            (Ok(a), Ok(b)) => {
                assert!((a.length_m - b.length_m).abs() < 0.5 + 0.05 * b.length_m, "step {step}: {} vs {}", a.length_m, b.length_m);
                at = a.path[a.path.len().min(6) - 1];
            }
            (Err(a), Err(b)) => assert_eq!(a, b),
            _ => panic!("step {step}: {ours:?} vs {fresh:?}"),
        }
    }
    assert_eq!(map.astar_fallbacks(), 0);
}

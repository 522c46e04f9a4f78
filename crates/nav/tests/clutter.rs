//! Clutter (SPEC §10): rocks at the density asked for, on free floor, clear
//! of the cells' centres, drawn from the seed, never cutting a route; a
//! density that does not fit is refused.

use slither_nav::World;
use slither_nav::world::{ROCK_HEIGHT_M, ROCK_RADIUS_M};
use slither_plan::{Cell, MazeConfig, PlanConfig, plan_on};
use slither_sim::{WallBox, WallShape};

fn rocks(world: &World) -> Vec<WallBox> {
    world.walls.iter().copied().filter(|w| w.shape == WallShape::Cylinder).collect()
}

fn maze(side: usize, seed: u64) -> World {
    World::maze_with(side, side, seed, MazeConfig::default())
}

#[test]
fn rocks_come_at_the_density_asked_for_on_free_floor_clear_of_cell_centres() {
    let plan = PlanConfig::default();
    for seed in 0..3 {
        let bare = maze(5, seed);
        let res = bare.grid.resolution_m;
        let free_m2 = bare.grid.cells.iter().filter(|&&c| c == Cell::Free).count() as f64 * res * res;
        let world = bare.clone().with_clutter(10.0, seed, &plan, &[]).unwrap();
        let placed = rocks(&world);
        assert_eq!(placed.len(), (10.0 * free_m2 / 100.0).round() as usize, "seed {seed}");
        let m = world.maze.as_ref().unwrap();
        for r in &placed {
            let (c, radius) = ([0.5 * (r.min[0] + r.max[0]), 0.5 * (r.min[1] + r.max[1])], 0.5 * (r.max[0] - r.min[0]));
            assert!((ROCK_RADIUS_M.0..=ROCK_RADIUS_M.1).contains(&radius) && r.height_m == ROCK_HEIGHT_M);
            for k in 0..m.width * m.height {
                let (x, y) = m.cell_centre(k % m.width, k / m.width);
                assert!((x - c[0]).hypot(y - c[1]) >= 0.6 + radius - 1e-9, "seed {seed}: a rock at {c:?} by cell centre ({x}, {y})");
            }
            // On free floor: the bare maze had no wall under it, and the
            // planner's grid now has the rock.
            let (i, j) = world.grid.world_to_cell(c[0], c[1]).unwrap();
            assert_eq!(bare.grid.get(i, j), Cell::Free);
            assert_eq!(world.grid.get(i, j), Cell::Occupied);
        }
        // The same seed draws the same rocks, another seed others.
        assert_eq!(rocks(&bare.clone().with_clutter(10.0, seed, &plan, &[]).unwrap()), placed);
        assert_ne!(rocks(&maze(5, seed).with_clutter(10.0, seed + 100, &plan, &[]).unwrap()), placed);
    }
}

#[test]
fn dense_rocks_never_cut_a_route_between_any_two_cells() {
    let plan = PlanConfig::default();
    for seed in 0..4 {
        let world = maze(5, seed).with_clutter(50.0, seed, &plan, &[]).unwrap();
        assert!(rocks(&world).len() > 100, "seed {seed}: {} rocks", rocks(&world).len());
        let costs = world.costs(&plan);
        let m = world.maze.as_ref().unwrap();
        let from = m.cell_centre(0, 0);
        for k in 1..m.width * m.height {
            let to = m.cell_centre(k % m.width, k / m.width);
            let p = plan_on(&world.grid, &costs, from, to, &plan);
            assert!(p.is_ok(), "seed {seed}: no route from {from:?} to {to:?}: {:?}", p.err());
        }
    }
}

#[test]
fn rocks_keep_clear_of_a_start_and_goal_given() {
    let plan = PlanConfig::default();
    let given = [(2.2, 1.5), (8.0, 7.2)];
    let world = maze(4, 2).with_clutter(50.0, 2, &plan, &given).unwrap();
    for r in rocks(&world) {
        let (c, radius) = ([0.5 * (r.min[0] + r.max[0]), 0.5 * (r.min[1] + r.max[1])], 0.5 * (r.max[0] - r.min[0]));
        for (x, y) in given {
            assert!((x - c[0]).hypot(y - c[1]) >= 0.6 + radius - 1e-9, "a rock at {c:?} by ({x}, {y})");
        }
    }
    assert!(maze(4, 2).with_clutter(f64::NAN, 2, &plan, &[]).unwrap_err().to_string().contains("0 to 50 rocks"));
}

#[test]
fn no_clutter_is_the_bare_world_and_too_much_is_refused_in_one_line() {
    let plan = PlanConfig::default();
    let bare = maze(4, 1);
    let same = bare.clone().with_clutter(0.0, 1, &plan, &[]).unwrap();
    assert_eq!((same.grid.cells, same.walls, same.label), (bare.grid.cells.clone(), bare.walls.clone(), bare.label.clone()));
    // 1.3 m cells leave no floor 0.6 m + a rock's radius from every centre.
    let narrow = World::maze_with(4, 4, 1, MazeConfig { cell_m: 1.3, ..MazeConfig::default() });
    let e = narrow.with_clutter(50.0, 1, &plan, &[]).unwrap_err().to_string();
    assert!(e.contains("rocks fit") && e.contains("ask for fewer") && !e.contains('\n'), "{e}");
}

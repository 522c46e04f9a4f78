//! Honest worlds: endpoints drawn from one connected part of a
//! map, the large warehouse map, `over_wall` judged on the physical walls.

use std::path::Path;

use slither_nav::{NavConfig, Reason, World, load_policy, navigate};
use slither_plan::{Cell, OccupancyGrid, PlanConfig, Rect};
use slither_sim::WallBox;

/// Two 4 m × 4 m rooms side by side (0.1 m cells) that share no door.
fn two_rooms() -> World {
    let mut grid = OccupancyGrid::new(90, 50, 0.1, [0.0, 0.0]);
    let wall = |x0: f64, y0: f64, x1: f64, y1: f64| Rect { min: [x0, y0], max: [x1, y1] };
    for r in
        [wall(0.0, 0.0, 9.0, 0.2), wall(0.0, 4.8, 9.0, 5.0), wall(0.0, 0.0, 0.2, 5.0), wall(8.8, 0.0, 9.0, 5.0), wall(4.4, 0.0, 4.6, 5.0)]
    {
        grid.fill_rect(&r, Cell::Occupied);
    }
    World::from_grid(grid, 1.0, "two rooms".into())
}

#[test]
fn random_endpoints_on_a_map_come_from_one_connected_part() {
    let world = two_rooms();
    let plan = PlanConfig::default();
    let mut sides = [0, 0];
    for seed in 0..40 {
        let e = world.random_endpoints(seed, &plan).unwrap();
        let left = e.start.0 < 4.5;
        assert_eq!(left, e.goal.0 < 4.5, "seed {seed}: start {:?} and goal {:?} in different rooms", e.start, e.goal);
        assert_eq!(e.rejected, 0, "both rooms are convex: every pair in one joins");
        sides[left as usize] += 1;
    }
    // Equal rooms: the first largest part is always taken.
    assert!(sides[0] == 40 || sides[1] == 40, "{sides:?}");
    // A given start keeps its own room for the goal it draws.
    for (start, left) in [((1.5, 2.5), true), ((7.5, 2.5), false)] {
        for seed in 0..10 {
            let e = world.endpoints(seed, &plan, Some(start), None, false).unwrap();
            assert_eq!(e.start, start);
            assert_eq!(e.goal.0 < 4.5, left, "seed {seed}: goal {:?}", e.goal);
        }
    }
}

#[test]
fn an_explicit_pair_across_rooms_fails_unreachable() {
    let world = two_rooms();
    let e = world.endpoints(0, &PlanConfig::default(), Some((1.5, 2.5)), Some((7.5, 2.5)), false).unwrap();
    let policy = load_policy(None).unwrap();
    let o = navigate(&NavConfig::default(), &world, e.start, e.goal, &policy).unwrap();
    assert_eq!(o.summary.reason, Reason::Unreachable);
    assert!(!o.summary.reached);
}

#[test]
fn a_map_with_no_free_space_after_inflation_is_a_one_line_error() {
    // A 1 m corridor-free box: 0.4 m of free space, less than the inflation.
    let mut grid = OccupancyGrid::new(20, 20, 0.1, [0.0, 0.0]);
    grid.fill_rect(&Rect { min: [0.0, 0.0], max: [2.0, 0.8] }, Cell::Occupied);
    grid.fill_rect(&Rect { min: [0.0, 1.2], max: [2.0, 2.0] }, Cell::Occupied);
    let world = World::from_grid(grid, 1.0, "narrow".into());
    let e = world.random_endpoints(0, &PlanConfig::default()).unwrap_err().to_string();
    assert!(e.contains("no free space is left"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
}

#[test]
fn the_warehouse_map_loads_and_its_random_endpoints_all_join() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/warehouse.yaml");
    let world = World::map(&path, 1.0).unwrap();
    let (w, h) = world.grid.extent_m();
    assert!((w - 64.0).abs() < 1e-6 && (h - 44.0).abs() < 1e-6, "{w} × {h} m");
    let plan = PlanConfig::default();
    for seed in 0..12 {
        let e = world.random_endpoints(seed, &plan).unwrap();
        // Never inside an office (y > 33 m between x 4-14 or 40-52 m).
        for p in [e.start, e.goal] {
            let in_office = p.1 > 33.0 && ((4.0..14.0).contains(&p.0) || (40.0..52.0).contains(&p.0));
            assert!(!in_office, "seed {seed}: {p:?} is in a closed office");
        }
        slither_plan::plan(&world.grid, e.start, e.goal, &plan).unwrap();
    }
}

#[test]
fn a_body_that_gets_over_a_low_wall_fails_over_wall() {
    // Open ground for the planner, but the simulator has a 4 cm kerb across
    // the route: the gait lifts the body over it, which SPEC §5 counts as a
    // failure, however low the wall.
    let grid = OccupancyGrid::new(120, 60, 0.1, [0.0, 0.0]);
    let kerb = WallBox::block([5.0, 0.0], [5.1, 6.0], 0.04);
    let policy = load_policy(None).unwrap();
    let o = navigate(&NavConfig::default(), &open_floor(grid.clone()).with_walls(vec![kerb]), (2.0, 3.0), (9.0, 3.0), &policy).unwrap();
    assert_eq!(o.summary.reason, Reason::OverWall, "{}", o.summary.detail);
    assert!(!o.summary.reached);
    assert!(o.summary.samples_over_walls >= 1);
    assert_eq!(o.summary.wall_height_m, Some(0.04));
    assert_eq!(o.summary_json()["reason"], "over_wall");
    // The same route with a 1 m wall in the way of nothing: reached, no contact.
    let o = navigate(&NavConfig::default(), &open_floor(grid.clone()), (2.0, 3.0), (9.0, 3.0), &policy).unwrap();
    assert!(o.summary.reached, "{}", o.summary.detail);
    assert_eq!(o.summary.max_wall_penetration_m, 0.0);
}

#[test]
fn a_body_longer_than_the_corridor_is_wide_spawns_clear_of_the_walls() {
    // A 1.4 m corridor: lying across the first leg (the usual start) would put
    // both ends of the 1.8 m body inside the walls; the spawn turns it instead.
    let mut grid = OccupancyGrid::new(120, 34, 0.1, [0.0, 0.0]);
    grid.fill_rect(&Rect { min: [0.0, 0.0], max: [12.0, 1.0] }, Cell::Occupied);
    grid.fill_rect(&Rect { min: [0.0, 2.4], max: [12.0, 3.4] }, Cell::Occupied);
    let world = World::from_grid(grid, 1.0, "corridor".into());
    let policy = load_policy(None).unwrap();
    let o = navigate(&NavConfig::default(), &world, (1.5, 1.7), (10.0, 1.7), &policy).unwrap();
    assert_ne!(o.summary.reason, Reason::Diverged, "{}", o.summary.detail);
    let first = &o.record.trajectory[0];
    let spread = first.links.iter().map(|p| (p[1] as f64 - 1.7).abs()).fold(0.0, f64::max);
    assert!(spread < 0.7, "the body lies within the corridor, not across it: {spread} m");
    assert!(o.summary.max_wall_penetration_m < 0.01, "{}", o.summary.max_wall_penetration_m);
}

/// A local policy that never moves (ω = 0: the CPGs hold still).
struct Motionless;

impl slither_nav::LocalPolicy for Motionless {
    fn act(&self, _obs: &[f32]) -> Vec<f32> {
        vec![0.0; 7]
    }
}

#[test]
fn a_robot_that_never_moves_fails_stuck_after_max_replans_in_a_row() {
    let grid = OccupancyGrid::new(100, 60, 0.1, [0.0, 0.0]);
    let cfg = NavConfig { max_replans: 3, ..NavConfig::default() };
    let o = navigate(&cfg, &open_floor(grid.clone()), (2.0, 3.0), (8.0, 3.0), &Motionless).unwrap();
    assert_eq!(o.summary.reason, Reason::Stuck, "{}", o.summary.detail);
    assert_eq!(o.summary.replans, 3);
    assert!(o.summary.detail.contains("3 replans"), "{}", o.summary.detail);
    // Stalls of 30 s each, plus one 2 s recovery per replan, before giving up.
    assert!(o.summary.sim_time_s > 4.0 * cfg.stall_s, "{}", o.summary.sim_time_s);
}

#[test]
fn navigation_runs_the_task_the_policy_was_trained_on() {
    use slither_learn::checkpoint::Policy;
    let shipped = load_policy(None).unwrap();
    // The shipped policy decides at 5 Hz: its runs hold each action 0.2 s.
    let cfg = slither_nav::nav_config_for(&shipped).unwrap();
    assert_eq!((cfg.local.decision_s, cfg.local.episode_decisions), (0.2, 800));
    assert_eq!(NavConfig { local: NavConfig::default().local, ..cfg.clone() }, NavConfig::default(), "only the task differs");
    // The 0.5 Hz policy was trained on the default task.
    let previous =
        Policy::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../policies/local-nav-0.5hz.safetensors"))).unwrap();
    assert_eq!(slither_nav::nav_config_for(&previous).unwrap(), NavConfig::default(), "trained on the defaults");
    // The confined-space baseline takes the scan's 8 sector minima as well.
    let confined = load_policy(Some(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../policies/confined.safetensors")))).unwrap();
    let layout = slither_nav::nav_config_for(&confined).unwrap().local.observation;
    assert_eq!((layout.to_string().as_str(), layout.dim()), ("paper-21+sectors-8", 29));
    // A policy whose header records a 1 s decision period navigates with it.
    let mut changed: Policy = shipped.clone();
    changed.header.extra["config"]["env"]["decision_s"] = 1.0.into();
    assert_eq!(slither_nav::nav_config_for(&changed).unwrap().local.decision_s, 1.0);
    // A header this build cannot read is an error naming the cause.
    changed.header.extra["config"]["env"]["decision_s"] = "fast".into();
    let e = slither_nav::nav_config_for(&changed).unwrap_err().to_string();
    assert!(e.contains("environment config") && e.lines().count() == 1, "{e}");
}

#[test]
fn time_limit_recovery_and_replan_paths_with_a_stub_policy() {
    let grid = OccupancyGrid::new(100, 60, 0.1, [0.0, 0.0]);
    // Time limit: 20 s plus nothing per metre, stalls never declared.
    let cfg = NavConfig { time_base_s: 20.0, time_per_m_s: 0.0, stall_s: 1e6, ..NavConfig::default() };
    let o = navigate(&cfg, &open_floor(grid.clone()), (2.0, 3.0), (8.0, 3.0), &Motionless).unwrap();
    assert_eq!(o.summary.reason, Reason::TimeLimit, "{}", o.summary.detail);
    assert!((o.summary.sim_time_s - 20.0).abs() <= 2.0 + 1e-9, "stops at the first decision past the limit: {}", o.summary.sim_time_s);
    assert_eq!(o.summary.replans, 0);
    // Recovery and replan: each stall drives the body with a fixed sidewinding
    // gait for one decision (the stub itself never moves it), then plans again.
    let cfg = NavConfig { max_replans: 2, ..NavConfig::default() };
    let o = navigate(&cfg, &open_floor(grid.clone()), (2.0, 3.0), (8.0, 3.0), &Motionless).unwrap();
    assert_eq!(o.summary.replans, 2);
    assert_eq!(o.record.plans.len(), 3, "the first plan and one per replan");
    assert!(o.summary.travelled_m > 0.5, "the recoveries moved the body: {} m", o.summary.travelled_m);
    assert_eq!(o.summary.reason, Reason::Stuck);
}

/// A world of `grid` with no simulator walls (an open floor).
fn open_floor(grid: OccupancyGrid) -> World {
    World::from_grid(grid, 1.0, "open floor".into()).with_walls(vec![])
}

#[test]
fn map_obstacles_become_few_boxes_covering_exactly_the_occupied_cells() {
    use slither_plan::{Cell, OccupancyGrid};
    let mut grid = OccupancyGrid::new(30, 20, 0.1, [1.0, -2.0]);
    for j in 0..20 {
        for i in 0..30 {
            let border = i == 0 || j == 0 || i == 29 || j == 19;
            let wall = (10..12).contains(&i) && j < 14;
            let blob = (20..25).contains(&i) && (5..9).contains(&j);
            if border || wall || blob {
                grid.cells[j * 30 + i] = Cell::Occupied;
            }
        }
    }
    let boxes = slither_nav::grid_walls(&grid, 0.3);
    assert!(boxes.len() <= 8, "{} boxes for a border, a wall and a blob", boxes.len());
    for j in 0..20 {
        for i in 0..30 {
            let (x, y) = grid.cell_centre(i, j);
            let inside = boxes.iter().filter(|b| b.min[0] < x && x < b.max[0] && b.min[1] < y && y < b.max[1]).count();
            let occupied = grid.get(i, j) == Cell::Occupied;
            assert_eq!(inside, occupied as usize, "cell ({i}, {j}) covered {inside} times");
        }
    }
}

#[test]
fn the_shipped_policy_was_trained_randomised_and_runs_on_the_nominal_task() {
    // Its header records the shipped recipe's randomisation, yet navigation
    // and evaluation read a nominal task from it.
    let policy = slither_nav::load_policy(None).unwrap();
    let trained_on = &policy.header.extra["config"]["env"]["randomize"];
    let shipped = slither_task::DomainRandomization::shipped();
    assert_eq!(trained_on["terrains"].as_array().map(Vec::len), Some(shipped.terrains.len()), "{trained_on}");
    assert!(slither_nav::nav_config_for(&policy).unwrap().local.randomize.is_off());
}

/// A walled room of `w` × `h` cells (0.1 m) with a one-cell border.
fn room(w: usize, h: usize) -> World {
    let mut grid = OccupancyGrid::new(w, h, 0.1, [0.0, 0.0]);
    for j in 0..h {
        for i in 0..w {
            if i == 0 || j == 0 || i == w - 1 || j == h - 1 {
                grid.cells[j * w + i] = Cell::Occupied;
            }
        }
    }
    World::from_grid(grid, 1.0, format!("{w}×{h}-cell room"))
}

#[test]
fn random_endpoints_are_at_least_the_minimum_apart_along_the_plan() {
    // A 4 m × 3 m room: a free part about 3 m × 2 m once inflated, where
    // many random pairs lie closer than 2 m.
    let world = room(40, 30);
    let plan = PlanConfig::default();
    assert_eq!(plan.min_endpoint_distance_m, 2.0);
    let mut rejected = 0;
    for seed in 0..20 {
        let e = world.random_endpoints(seed, &plan).unwrap();
        let p = slither_plan::plan_on(&world.grid, &world.costs(&plan), e.start, e.goal, &plan).unwrap();
        assert!(p.length_m >= 2.0, "seed {seed}: {:.2} m of plan", p.length_m);
        assert_eq!(e.rejected, 0, "a convex room: every pair joins");
        rejected += e.too_close;
    }
    assert!(rejected > 0, "the rule rejected short draws");
    // Without the rule the same seeds draw some of those short pairs.
    let lax = PlanConfig { min_endpoint_distance_m: 0.0, ..PlanConfig::default() };
    let short = (0..20).filter(|&s| {
        let e = world.random_endpoints(s, &lax).unwrap();
        slither_plan::plan_on(&world.grid, &world.costs(&lax), e.start, e.goal, &lax).unwrap().length_m < 2.0
    });
    assert!(short.count() > 0);
}

#[test]
fn a_map_too_small_for_the_minimum_is_refused_naming_its_size() {
    // 2 m × 1.5 m inside: about 1 m × 0.5 m of free part after inflation.
    let e = room(22, 17).random_endpoints(1, &PlanConfig::default()).unwrap_err().to_string();
    assert!(e.contains(" m × ") && e.contains("too small") && e.contains("min_endpoint_distance_m") && e.lines().count() == 1, "{e}");
    // A given pair is kept as it is, however close.
    let world = room(40, 30);
    let given = world.endpoints(1, &PlanConfig::default(), Some((1.5, 1.5)), Some((2.0, 1.5)), true).unwrap();
    assert_eq!((given.start, given.goal), ((1.5, 1.5), (2.0, 1.5)));
}

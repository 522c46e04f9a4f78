//! Episodes in whole mazes (`LocalNavConfig::maze`): a maze per episode, the
//! robot in a cell clear of its walls, goals at other cells' centres,
//! reproducible for a seed, and none of it in the local evaluation.

use slither_gait::CpgParams;
use slither_learn::Env;
use slither_task::{FrameKind, LocalNavConfig, LocalNavEnv, MazeEpisodes, ObservationLayout, RANGE_SECTORS};

fn in_mazes() -> LocalNavConfig {
    LocalNavConfig { maze: Some(MazeEpisodes::default()), ..LocalNavConfig::default() }
}

fn sidewind() -> Vec<f32> {
    CpgParams::SIDEWIND.to_action().iter().map(|&a| a as f32).collect()
}

/// The maze's side in cells, from its wall boxes.
fn extent_cells(env: &LocalNavEnv) -> f64 {
    let far = env.robot.sim.walls().iter().fold(0.0f64, |m, w| m.max(w.max[0]).max(w.max[1]));
    (far / MazeEpisodes::default().cell_m).round()
}

#[test]
fn each_episode_is_a_maze_of_the_drawn_side_with_the_robot_clear_of_its_walls() {
    let mut env = LocalNavEnv::new(in_mazes()).unwrap();
    let mut sides = std::collections::BTreeSet::new();
    for seed in 0..40 {
        env.reset(seed);
        let side = extent_cells(&env);
        assert!((4.0..=8.0).contains(&side), "seed {seed}: a {side}-cell maze");
        sides.insert(side as usize);
        let report = env.robot.sim.wall_report();
        assert!(report.max_penetration_m < 1e-3, "seed {seed}: the settled body is {} m into a wall", report.max_penetration_m);
        // The goal is another cell's centre.
        let cell = MazeEpisodes::default().cell_m;
        let o = env.robot.frame(FrameKind::Robot).origin;
        let (gx, gy) = (env.goal.x / cell - 0.5, env.goal.y / cell - 0.5);
        assert!((gx - gx.round()).abs() < 1e-9 && (gy - gy.round()).abs() < 1e-9, "seed {seed}: goal off a cell centre");
        let here = ((o.x / cell).floor(), (o.y / cell).floor());
        assert_ne!((gx.round(), gy.round()), here, "seed {seed}: the goal is in the robot's own cell");
    }
    assert_eq!(sides.len(), 5, "every side from 4 to 8 is drawn: {sides:?}");
}

#[test]
fn maze_episodes_repeat_for_a_seed_and_differ_between_seeds() {
    let run = |seed: u64| {
        let mut env = LocalNavEnv::new(in_mazes()).unwrap();
        let first = env.reset(seed);
        let step = env.step(&sidewind());
        (env.robot.sim.walls().len(), first, step.obs, step.reward)
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5).1, run(6).1);
    // An episode depends on its seed alone, not on the episodes before it.
    let mut used = LocalNavEnv::new(in_mazes()).unwrap();
    for seed in [9, 2, 31] {
        used.reset(seed);
        used.step(&sidewind());
    }
    let first = used.reset(5);
    let step = used.step(&sidewind());
    assert_eq!((used.robot.sim.walls().len(), first, step.obs, step.reward), run(5));
}

#[test]
fn range_features_see_the_maze_walls() {
    let cfg = LocalNavConfig { observation: ObservationLayout::Paper21Sectors8, ..in_mazes() };
    let mut env = LocalNavEnv::new(cfg).unwrap();
    let obs = env.reset(3);
    let ranges = &obs[obs.len() - RANGE_SECTORS..];
    // In a 3 m cell some wall is always within the 4 m reach.
    assert!(ranges.iter().any(|&r| r < 1.0), "{ranges:?}");
}

#[test]
fn the_local_evaluation_stays_on_open_ground() {
    // A policy that reads its range features: in the local evaluation of a
    // maze-trained task no sector ever sees a wall (1 = nothing within reach).
    let cfg = LocalNavConfig { observation: ObservationLayout::Paper21Sectors8, ..in_mazes() };
    let nearest = std::sync::Mutex::new(f32::INFINITY);
    let look = |obs: &[f32]| {
        let seen = obs[obs.len() - RANGE_SECTORS..].iter().copied().fold(f32::INFINITY, f32::min);
        let mut n = nearest.lock().unwrap();
        *n = n.min(seen);
        sidewind()
    };
    slither_task::local_eval(&cfg, &look, 4, 11, 6.0).unwrap();
    assert_eq!(*nearest.lock().unwrap(), 1.0, "a wall in the local evaluation");
    // The same policy in the task's own episodes sees the maze.
    let mut env = LocalNavEnv::new(cfg).unwrap();
    look(&env.reset(11));
    assert!(*nearest.lock().unwrap() < 1.0);
}

#[test]
fn bad_maze_settings_are_refused_by_name() {
    for (maze, names) in [
        (MazeEpisodes { sides: [8, 4], ..MazeEpisodes::default() }, "env.maze.sides"),
        (MazeEpisodes { sides: [1, 4], ..MazeEpisodes::default() }, "env.maze.sides"),
        (MazeEpisodes { cell_m: 0.05, ..MazeEpisodes::default() }, "env.maze.cell_m"),
        (MazeEpisodes { wall_height_m: f64::NAN, ..MazeEpisodes::default() }, "env.maze.wall_height_m"),
    ] {
        let e = LocalNavEnv::new(LocalNavConfig { maze: Some(maze), ..LocalNavConfig::default() }).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(names), "{e}");
    }
    let both = LocalNavConfig { walls: Some(Default::default()), ..in_mazes() };
    assert!(LocalNavEnv::new(both).map(|_| ()).unwrap_err().to_string().contains("exclude each other"));
}

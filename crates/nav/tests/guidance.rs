//! `guidance = "goal_only"`: the baseline that measures the global
//! planner's value. The local policy steers for the final goal alone; the
//! true map's plan still sets the bar (time limit, time per metre).

use slither_nav::{Guidance, Knowledge, NavConfig, World, load_policy, nav_config_for, navigate};

fn setup() -> (slither_learn::checkpoint::Policy, NavConfig) {
    let policy = load_policy(None).unwrap();
    let cfg = nav_config_for(&policy).unwrap();
    (policy, cfg)
}

#[test]
fn goal_only_steers_for_the_goal_and_keeps_the_plans_bar() {
    let (policy, cfg) = setup();
    let world = World::maze(3, 3, 1, 1.0);
    let (start, goal) = ((1.5, 1.5), (7.5, 7.5));
    let planned = navigate(&cfg, &world, start, goal, &policy).unwrap();
    let direct = navigate(&NavConfig { guidance: Guidance::GoalOnly, ..cfg.clone() }, &world, start, goal, &policy).unwrap();
    assert_eq!(direct.summary.waypoints, 1);
    assert!(planned.summary.waypoints > 1);
    assert_eq!(direct.summary.path_length_m, planned.summary.path_length_m, "both measured against the true map's plan");
    // Every plan it steered by, replans included, is the goal alone.
    assert!(direct.record.plans.iter().all(|p| p.len() == 1 && (p[0].x, p[0].y) == direct.summary.goal), "{:?}", direct.record.plans);
    assert!(direct.record.decisions != planned.record.decisions);
}

#[test]
fn goal_only_without_the_map_is_refused() {
    let (policy, cfg) = setup();
    let cfg = NavConfig { guidance: Guidance::GoalOnly, knowledge: Knowledge::None, ..cfg };
    let e = navigate(&cfg, &World::maze(3, 3, 1, 1.0), (1.5, 1.5), (7.5, 7.5), &policy).unwrap_err().to_string();
    assert!(e.contains("needs knowledge full") && e.contains("none"), "{e}");
}

#[test]
fn a_params_file_asking_for_goal_only_without_the_map_is_refused_when_it_loads() {
    let file = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/goal-only.toml"));
    let flags = slither_nav::WorldFlags { knowledge: Some(Knowledge::Stale(2)), ..Default::default() };
    let e = slither_nav::params::load_settings(Some(file), NavConfig::default(), &flags).unwrap_err().to_string();
    assert!(e.contains("needs knowledge full") && e.contains("stale:2"), "{e}");
    let (cfg, _) = slither_nav::params::load_settings(Some(file), NavConfig::default(), &Default::default()).unwrap();
    assert_eq!(cfg.guidance, Guidance::GoalOnly);
}

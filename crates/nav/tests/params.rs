//! `--params FILE.toml` over the defaults and the policy's own local task.

use slither_nav::{NavConfig, WorldFlags, load_params, load_policy};

fn height(h: f64) -> WorldFlags {
    WorldFlags { wall_height_m: Some(h), ..WorldFlags::default() }
}

fn file(name: &str, text: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("slither-params-{name}-{}.toml", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_params_file_sets_planner_navigator_and_world() {
    let policy = load_policy(None).unwrap();
    let (cfg, h) = load_params(None, &policy, &WorldFlags::default()).unwrap();
    let trained = slither_nav::nav_config_for(&policy).unwrap();
    assert_eq!((cfg, h.wall_height_m, h.cell_m), (trained, 1.0, 3.0), "no file: the policy's task and SPEC §5's walls");
    let p = file("ok", "switch_m = 0.6\nmax_replans = 8\n[plan]\nmargin_m = 0.25\n[world]\nwall_height_m = 0.8\ncell_m = 2.0\n");
    let (cfg, h) = load_params(Some(&p), &policy, &WorldFlags::default()).unwrap();
    assert_eq!((cfg.switch_m, cfg.max_replans, cfg.plan.margin_m, h.wall_height_m, h.cell_m), (0.6, 8, 0.25, 0.8, 2.0));
    assert_eq!(cfg.goal_m, NavConfig::default().goal_m, "unset keys keep their defaults");
    // The same height given twice is fine; two different ones are refused.
    assert_eq!(load_params(Some(&p), &policy, &height(0.8)).unwrap().1.wall_height_m, 0.8);
    let e = load_params(Some(&p), &policy, &height(1.0)).unwrap_err().to_string();
    assert!(e.contains("contradicts") && e.lines().count() == 1, "{e}");
}

#[test]
fn a_params_file_that_contradicts_the_policy_or_misspells_a_key_is_refused() {
    let policy = load_policy(None).unwrap();
    for (name, text, expect) in [
        ("local", "[local]\ndecision_s = 1.0\n", "the policy was trained with 0.2"),
        ("typo", "swich_m = 0.6\n", "unknown field `swich_m`"),
        ("world", "[world]\nheight = 1.0\n", "unknown key world.height"),
        ("negative", "stall_s = -1.0\n", "stall_s must be a finite number > 0"),
        ("plan", "[plan]\nwaypoint_min_m = 3.0\nwaypoint_max_m = 2.0\n", "waypoint"),
    ] {
        let e = load_params(Some(&file(name, text)), &policy, &WorldFlags::default()).unwrap_err().to_string();
        assert!(e.contains(expect), "{name}: {e}");
        assert_eq!(e.lines().count(), 1, "{name}: {e}");
    }
    // Restating the policy's own value is no contradiction.
    load_params(Some(&file("same", "[local]\ndecision_s = 0.2\n")), &policy, &WorldFlags::default()).unwrap();
}

#[test]
fn terrain_comes_from_the_params_file_or_the_flag_and_a_bad_spec_is_one_line() {
    let policy = load_policy(None).unwrap();
    let p = file("terrain", "[world]\nterrain = \"rough:0.03\"\n");
    let (cfg, _) = load_params(Some(&p), &policy, &WorldFlags::default()).unwrap();
    assert_eq!(cfg.local.sim.terrain.to_string(), "rough:0.03");
    let flag = WorldFlags { terrain: Some("slope:10".parse().unwrap()), ..WorldFlags::default() };
    assert_eq!(load_params(None, &policy, &flag).unwrap().0.local.sim.terrain.to_string(), "slope:10");
    let e = load_params(Some(&p), &policy, &flag).unwrap_err().to_string();
    assert!(e.contains("contradicts") && e.lines().count() == 1, "{e}");
    // A flag's spec is parsed at the edge, into the type the settings hold.
    let e = "hills:3".parse::<slither_sim::TerrainSpec>().unwrap_err().to_string();
    assert!(e.contains("hills:3") && e.contains("slope:DEG") && e.lines().count() == 1, "{e}");
    let e =
        load_params(Some(&file("bad-terrain", "[world]\nterrain = \"rough\"\n")), &policy, &WorldFlags::default()).unwrap_err().to_string();
    assert!(e.contains("world.") && e.lines().count() == 1, "{e}");
}

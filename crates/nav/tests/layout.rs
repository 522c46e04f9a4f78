//! Observation layouts (SPEC §9): a policy header records the layout its
//! actor observes (the paper's by leaving it out), and a policy whose layout or width this build cannot
//! feed is refused in one line before it runs.

use rand::SeedableRng;
use slither_learn::checkpoint::Policy;
use slither_learn::mlp::{Mlp, Output};
use slither_learn::normalizer::Normalizer;
use slither_nav::load_policy_with_source;
use slither_task::{LocalNavConfig, ObservationLayout};

fn write(policy: &Policy, name: &str) -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!("slither-layout-{}-{name}.safetensors", std::process::id()));
    std::fs::write(&path, policy.to_bytes()).unwrap();
    path
}

fn refusal(path: &std::path::Path) -> String {
    let Err(e) = load_policy_with_source(Some(path)) else { panic!("{} was not refused", path.display()) };
    let e = e.to_string();
    assert_eq!(e.lines().count(), 1, "{e}");
    e
}

#[test]
fn headers_record_the_layout_and_a_missing_one_is_the_papers() {
    // The paper's layout is left out, so paper-21 headers read as before;
    // any other is written.
    let env = serde_json::to_value(LocalNavConfig::default()).unwrap();
    assert!(env.get("observation").is_none(), "{env}");
    let sectors = LocalNavConfig { observation: ObservationLayout::Paper21Sectors8, ..LocalNavConfig::default() };
    assert_eq!(serde_json::to_value(sectors).unwrap()["observation"], "paper-21+sectors-8");
    assert_eq!(ObservationLayout::Paper21.dim(), slither_task::OBS_DIM);
    // The shipped policy predates the key: it observes the paper's 21.
    let (shipped, _) = load_policy_with_source(None).unwrap();
    assert!(shipped.header.extra["config"]["env"].get("observation").is_none());
    assert_eq!(slither_nav::nav_config_for(&shipped).unwrap().local.observation, ObservationLayout::Paper21);
}

#[test]
fn a_layout_this_build_lacks_or_a_width_that_does_not_match_is_refused_in_one_line() {
    let (shipped, _) = load_policy_with_source(None).unwrap();
    let mut other = shipped.clone();
    other.header.extra["config"]["env"]["observation"] = "paper-21+sectors-16".into();
    let path = write(&other, "sectors");
    let e = refusal(&path);
    assert!(e.contains("observation layout \"paper-21+sectors-16\" is not one this build has (paper-21, paper-21+sectors-8)"), "{e}");
    std::fs::remove_file(path).ok();

    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let wide = Mlp::new(&[29, 8, 7], Output::Tanh, 0.1, &mut rng);
    let mut extra = shipped.header.extra.clone();
    extra["config"]["env"]["observation"] = "paper-21".into();
    let path = write(&Policy::new(&wide, &Normalizer::new(29, false), extra), "wide");
    let e = refusal(&path);
    assert!(e.contains("paper-21 observations") && e.contains("29"), "{e}");
    std::fs::remove_file(path).ok();

    // The same actor under the layout that has 29 loads, and its task
    // observes that layout when it navigates.
    let mut extra = shipped.header.extra.clone();
    extra["config"]["env"]["observation"] = "paper-21+sectors-8".into();
    let path = write(&Policy::new(&wide, &Normalizer::new(29, false), extra), "sectors-ok");
    let (policy, _) = load_policy_with_source(Some(&path)).unwrap();
    let cfg = slither_nav::nav_config_for(&policy).unwrap();
    assert_eq!(cfg.local.observation, ObservationLayout::Paper21Sectors8);
    // A policy trained in maze episodes (`configs/end-to-end.toml`) navigates
    // the world it is given: its training worlds are dropped like its randomisation.
    let mut extra = shipped.header.extra.clone();
    extra["config"]["env"]["observation"] = "paper-21+sectors-8".into();
    extra["config"]["env"]["maze"] = serde_json::json!({ "sides": [4, 8], "cell_m": 3.0, "wall_height_m": 1.0 });
    let trained_in_mazes = Policy::new(&wide, &Normalizer::new(29, false), extra);
    let maze_cfg = slither_nav::nav_config_for(&trained_in_mazes).unwrap();
    assert!(maze_cfg.local.maze.is_none());
    assert_eq!(maze_cfg.local, cfg.local);
    let run = slither_nav::navigate(&cfg, &slither_nav::World::maze(3, 3, 1, 1.0), (1.5, 1.5), (7.5, 7.5), &policy).unwrap();
    assert!(!run.record.decisions.is_empty(), "{}", run.summary.detail);
    std::fs::remove_file(path).ok();
}

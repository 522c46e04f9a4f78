//! Each committed recipe trains as its comment says: on a budget of a few
//! decisions, the method, learner, teacher use and update ratio it records
//! show in what the run does and writes.

use slither_learn::checkpoint::{Policy, PolicyKind};
use slither_train::{MetricsRow, TrainConfig, train};

/// The recipe at `path` on a tiny budget: 2 envs, evaluations every 8
/// decisions on 1 short goal, the prior phase and warm-up cut to 8
/// decisions, small minibatches. Returns its rows and best policy.
fn tiny_run(path: &str, decisions: u64) -> (TrainConfig, Vec<MetricsRow>, Policy) {
    let file =
        if std::path::Path::new(path).is_absolute() { path.to_string() } else { format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR")) };
    let text = std::fs::read_to_string(&file).expect(path);
    let mut cfg = TrainConfig::from_toml(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    cfg.rollout.n_envs = 2;
    cfg.rollout.warmup_steps = 8;
    cfg.rollout.teacher_steps = cfg.rollout.teacher_steps.min(4);
    cfg.prior.decisions = 8;
    cfg.prior.teacher_acts = 4;
    cfg.prior.critic_warmup_updates = 4;
    cfg.agent.batch_size = 8;
    cfg.schedule = slither_train::ScheduleConfig {
        max_decisions: decisions,
        eval_every: 8,
        eval_episodes: 1,
        eval_seconds: 2.0,
        ..cfg.schedule.clone()
    };
    let dir = std::env::temp_dir().join(format!("slither-recipe-{}-{}", path.replace('/', "-"), std::process::id()));
    let outcome = train(&cfg, &dir, false, |_| {}).unwrap_or_else(|e| panic!("{path}: {e}"));
    let policy = Policy::load(&outcome.policy_path).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    (cfg, outcome.rows, policy)
}

/// Learner updates per decision between the last two evaluations.
fn update_ratio(rows: &[MetricsRow]) -> f64 {
    let [.., a, b] = rows else { panic!("two evaluations needed") };
    (b.updates - a.updates) as f64 / (b.env_steps - a.env_steps) as f64
}

#[test]
fn plain_rl_recipes_never_ask_the_teacher_and_update_once_per_decision() {
    for (path, method) in [
        ("configs/td3.toml", "td3"),
        ("configs/ddpg.toml", "ddpg"),
        ("configs/ddpg-paper-nets.toml", "ddpg"),
        ("configs/ddpg-paper-lillicrap.toml", "ddpg"),
    ] {
        let (cfg, rows, policy) = tiny_run(path, 24);
        assert!(rows.iter().all(|r| r.labels == 0), "{path}: no teacher labels");
        assert_eq!(update_ratio(&rows), 1.0, "{path}: one learner update per decision");
        assert!(cfg.env.randomize.is_off(), "{path}: the plain task");
        let record = slither_task::RecordedTask::of(&policy.header.extra).unwrap();
        assert_eq!(record.method.as_deref(), Some(method), "{path}");
        assert_eq!(policy.header.kind(), PolicyKind::Continuous, "{path}");
        assert_eq!(policy.header.sizes[1..policy.header.sizes.len() - 1], cfg.agent.actor_hidden, "{path}: the recipe's actor");
    }
    // The paper's network widths (the one thing the first of those recipes takes from the paper).
    for path in ["configs/ddpg-paper-nets.toml", "configs/ddpg-paper-lillicrap.toml"] {
        assert_eq!(tiny_run(path, 16).2.header.sizes, vec![21, 512, 256, 128, 7], "{path}");
    }
}

#[test]
fn the_end_to_end_recipe_trains_in_mazes_and_its_policy_observes_the_scan() {
    let (cfg, rows, policy) = tiny_run("configs/end-to-end.toml", 16);
    assert!(cfg.env.maze.is_some());
    assert!(rows.iter().any(|r| r.labels > 0), "the teacher labels the prior phase, in the mazes");
    assert_eq!(policy.header.sizes[0], 21 + slither_task::RANGE_SECTORS);
    let record = slither_task::RecordedTask::of(&policy.header.extra).unwrap();
    let env = record.env().expect("the header records the task");
    assert_eq!(env.observation, slither_task::ObservationLayout::Paper21Sectors8);
    assert_eq!(env.maze, cfg.env.maze, "the header keeps the training worlds");
}

#[test]
fn the_baseline_recipe_labels_every_decision_and_scores_twelve_gaits() {
    let (_, rows, policy) = tiny_run("configs/dagger-discrete.toml", 24);
    assert!(rows.iter().all(|r| r.labels == r.env_steps), "DAgger labels every decision: {rows:?}");
    assert_eq!(update_ratio(&rows), 2.0, "two learner updates per decision");
    assert_eq!(policy.header.kind(), PolicyKind::Discrete);
    assert_eq!(policy.action_table.as_ref().map(Vec::len), Some(12), "SPEC §4's 12 gaits");
}

#[test]
fn the_shipped_and_terrain_recipes_label_only_their_prior_phase() {
    for path in ["policies/local-nav.toml", "configs/terrain-dr.toml"] {
        let (cfg, rows, policy) = tiny_run(path, 24);
        assert!(rows.iter().all(|r| r.labels == cfg.prior.decisions), "{path}: labels only in the prior phase: {rows:?}");
        // The shipped recipe's 0.2 updates per 0.2 s decision (2 per 2 s),
        // the terrain recipe's 2 per 2 s decision: within one update of it.
        let (first, last) = (&rows[0], &rows[rows.len() - 1]);
        let want = cfg.rollout.updates_per_step as f64 * (last.env_steps - first.env_steps) as f64;
        let got = (last.updates - first.updates) as f64;
        assert!((got - want).abs() < 1.0, "{path}: {got} learner updates, want {want}");
        assert!(!cfg.env.randomize.is_off(), "{path}: randomised episodes");
        assert_eq!(policy.header.kind(), PolicyKind::Continuous, "{path}");
    }
}

#[test]
fn a_recipe_with_range_features_trains_an_actor_as_wide_as_its_layout_and_records_it() {
    let mut text = std::fs::read_to_string(format!("{}/../../policies/local-nav.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    text = text.replace("[env]\n", "[env]\nobservation = \"paper-21+sectors-8\"\n");
    let dir = std::env::temp_dir().join(format!("slither-recipe-sectors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("sectors.toml");
    std::fs::write(&config, text).unwrap();
    let (cfg, rows, policy) = tiny_run(config.to_str().unwrap(), 16);
    assert_eq!(cfg.env.observation, slither_task::ObservationLayout::Paper21Sectors8);
    assert!(!rows.is_empty());
    assert_eq!(policy.header.sizes[0], 29, "{:?}", policy.header.sizes);
    let record = slither_task::RecordedTask::of(&policy.header.extra).unwrap();
    assert_eq!(record.env().map(|e| e.observation), Some(slither_task::ObservationLayout::Paper21Sectors8));
    std::fs::remove_dir_all(dir).ok();
}

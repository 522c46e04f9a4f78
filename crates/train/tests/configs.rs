//! Training configs: what a file means (defaults, versions, refused
//! settings), and that the committed recipes mean what they always did.

use slither_train::{Method, TrainConfig};

fn load(path: &str) -> TrainConfig {
    let text = std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).expect(path);
    TrainConfig::from_toml(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn shipped_recipe_is_the_default_training() {
    let shipped = load("policies/local-nav.toml");
    let default = TrainConfig::default();
    assert_eq!(shipped.method, Method::Rlpd);
    assert_eq!(shipped.rollout.updates_per_step, default.rollout.updates_per_step);
    assert_eq!(toml::to_string(&shipped).unwrap(), toml::to_string(&default).unwrap());
}

#[test]
fn teacher_gaits_take_any_shape_and_older_lag_lists_still_load() {
    use slither_task::{LagSigns, LookaheadTeacher, TeacherGait};
    // A version-1 file's lags become gaits of SPEC §4's amplitudes.
    let old = TrainConfig::from_toml(&fixture("terrain-dr")).unwrap();
    assert_eq!(old.teacher.gaits, vec![TeacherGait::equal_lags(1.0), TeacherGait::equal_lags(1.5)]);
    assert!(!old.to_toml().contains("lags_rad"), "written configs name only teacher.gaits");
    let shaped = TrainConfig::from_toml("[teacher]\ngaits = [[1.5, 0.5, 1.0, 0.5]]").unwrap();
    let g = shaped.teacher.gaits[0];
    assert_eq!((g.amplitude_yaw, g.amplitude_pitch, g.lag_yaw, g.lag_pitch), (1.5, 0.5, 1.0, 0.5));
    // The round trip keeps the shape.
    assert_eq!(TrainConfig::from_toml(&shaped.to_toml()).unwrap().teacher.gaits, shaped.teacher.gaits);
    for (bad, names) in [
        ("version = 1\nteacher_gaits = [[1.5, 0.5, 1.0, 0.5]]\nteacher_lags_rad = [1.0]", "not both"),
        ("[teacher]\ngaits = [[2.0, 0.5, 1.0, 0.5]]", "teacher.gaits"),
        ("[teacher]\ngaits = [[1.0, 0.5, 4.0, 0.5]]", "teacher.gaits"),
        ("[teacher]\ngaits = []", "teacher.gaits"),
        ("teacher_gaits = [[1.5, 0.5, 1.0, 0.5]]", "teacher_gaits"),
    ] {
        let e = TrainConfig::from_toml(bad).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(names), "{bad}: {e}");
    }
    // Each gait: both ω signs, each lag sign, three δ_yaw; the lags carry their sign to both CPGs.
    let teacher = LookaheadTeacher::with_gaits(&shaped.teacher.gaits, LagSigns::Both);
    assert_eq!(teacher.candidates.len(), 2 * 2 * 3);
    let lags: Vec<(f64, f64)> = teacher
        .candidates
        .iter()
        .map(|a| {
            let p = slither_gait::CpgParams::from_action(&a.map(f64::from));
            (p.lag_yaw, p.lag_pitch)
        })
        .collect();
    assert!(
        lags.iter().all(|&(y, p)| (y.abs() - 1.0).abs() < 1e-6 && (p.abs() - 0.5).abs() < 1e-6 && y.signum() == p.signum()),
        "{lags:?}"
    );
    assert_eq!(LookaheadTeacher::with_gaits(&shaped.teacher.gaits, LagSigns::Positive).candidates.len(), 6);
}

/// A committed config as it was written before configs had versions.
fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!("{}/tests/v1/{name}.toml", env!("CARGO_MANIFEST_DIR"))).expect(name)
}

#[test]
fn a_key_left_out_is_the_shipped_recipes_at_any_depth() {
    assert_eq!(TrainConfig::from_toml("").unwrap(), TrainConfig::default());
    // A section given keeps the default's other keys (layer-normed critics, randomisation).
    let cfg = TrainConfig::from_toml("[agent]\nbatch_size = 128\n[env]\ndecision_s = 0.2\n").unwrap();
    assert_eq!(cfg.agent.batch_size, 128);
    assert!(cfg.agent.critic_layer_norm && !cfg.env.randomize.is_off());
    assert_eq!(TrainConfig { agent: TrainConfig::default().agent, ..cfg.clone() }, TrainConfig::default());
    // The committed baselines switch randomisation off in so many words.
    for path in [
        "configs/td3.toml",
        "configs/ddpg.toml",
        "configs/ddpg-paper-nets.toml",
        "configs/ddpg-paper-lillicrap.toml",
        "configs/dagger-discrete.toml",
    ] {
        assert!(load(path).env.randomize.is_off(), "{path}");
    }
    assert!(!load("configs/terrain-dr.toml").env.randomize.is_off());
    assert!(!load("policies/local-nav.toml").env.randomize.is_off());
}

#[test]
fn committed_configs_mean_what_they_meant_before_versions() {
    for (name, path) in [
        ("td3", "configs/td3.toml"),
        ("ddpg", "configs/ddpg.toml"),
        ("ddpg-paper", "configs/ddpg-paper-nets.toml"),
        ("dagger-discrete", "configs/dagger-discrete.toml"),
        ("terrain-dr", "configs/terrain-dr.toml"),
        ("local-nav", "configs/decision-rate-0.5hz.toml"),
    ] {
        let v1 = TrainConfig::from_toml(&fixture(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(v1, load(path), "{path} against its version-1 text");
        // What a run records as config.toml reads back as itself.
        assert_eq!(TrainConfig::from_toml(&v1.to_toml()).unwrap(), v1, "{name}");
    }
}

#[test]
fn a_version_2_file_keeps_the_05_hz_recipe_it_was_laid_over() {
    // Version 2's left-out keys meant the 0.5 Hz recipe; version 3's mean
    // the 5 Hz one, which is the ablation's 5 Hz config written out.
    let v2_empty = TrainConfig::from_toml("version = 2").unwrap();
    assert_eq!(v2_empty, load("configs/decision-rate-0.5hz.toml"));
    assert_eq!((v2_empty.env.decision_s, v2_empty.schedule.max_decisions), (2.0, 40_000));
    assert_eq!(load("configs/decision-rate-5hz.toml"), TrainConfig::default());
    assert_eq!(TrainConfig::default().env.decision_s, 0.2);
    // A version-2 file's own keys still win over the 0.5 Hz recipe.
    let given = TrainConfig::from_toml("version = 2\n[env]\ndecision_s = 1.0\n[schedule]\nmax_decisions = 7").unwrap();
    assert_eq!((given.env.decision_s, given.env.episode_decisions, given.schedule.max_decisions), (1.0, 80, 7));
    // Every run committed under docs/learning recorded its full config in
    // version 2, and reads back as the run it was.
    let dir = format!("{}/../../docs/learning", env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path().join("config.toml");
        let Ok(text) = std::fs::read_to_string(&path) else { continue };
        if text.starts_with("version = 2") {
            let cfg = TrainConfig::from_toml(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let written: toml::Table = toml::from_str(&text).unwrap();
            let as_v3: toml::Table = toml::from_str(&cfg.to_toml()).unwrap();
            for (key, value) in written.iter().filter(|(k, _)| *k != "version") {
                assert_eq!(Some(value), as_v3.get(key), "{}: [{key}]", path.display());
            }
            n += 1;
        }
    }
    assert!(n >= 20, "found {n} recorded runs in {dir}");
}

#[test]
fn a_setting_another_one_would_overwrite_is_refused() {
    for (text, names) in [
        ("method = \"td3\"\n[agent]\nalgo = \"ddpg\"", "contradicts method td3"),
        ("method = \"ddpg\"", "contradicts method ddpg"),
        ("[rollout]\nteacher_steps = 300", "prior.teacher_acts"),
        ("method = \"bc\"\n[rollout]\nteacher_steps = 300", "acts throughout"),
        ("method = \"td3\"\ndiscrete_head = true", "bc and dagger only"),
        ("method = \"dagger-td3bc\"\n[agent]\nbc_alpha = 0.0", "bc_alpha must be > 0"),
        ("version = 4", "versions 1 to 3"),
    ] {
        let e = TrainConfig::from_toml(text).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(names) && e.lines().count() == 1, "{text}: {e}");
    }
    // The command line's method brings its learner along.
    let cfg = TrainConfig::default().with_method(Method::Ddpg);
    assert_eq!(cfg.agent.algo, slither_learn::Algo::Ddpg);
    cfg.validate().unwrap();
}

#[test]
fn an_empty_file_is_the_default_for_every_config_type() {
    fn empty_is_default<T: serde::de::DeserializeOwned + Default + PartialEq + std::fmt::Debug>(what: &str) {
        assert_eq!(toml::from_str::<T>("").unwrap_or_else(|e| panic!("{what}: {e}")), T::default(), "{what}");
    }
    empty_is_default::<slither_task::LocalNavConfig>("LocalNavConfig");
    empty_is_default::<slither_task::DomainRandomization>("DomainRandomization");
    empty_is_default::<slither_task::RewardWeights>("RewardWeights");
    empty_is_default::<slither_task::ArenaWalls>("ArenaWalls");
    empty_is_default::<slither_gait::GaitConfig>("GaitConfig");
    empty_is_default::<slither_learn::AgentConfig>("AgentConfig");
    empty_is_default::<slither_learn::LoopConfig>("LoopConfig");
    empty_is_default::<slither_train::ScheduleConfig>("ScheduleConfig");
    empty_is_default::<slither_train::PriorConfig>("PriorConfig");
    empty_is_default::<slither_train::TeacherConfig>("TeacherConfig");
    empty_is_default::<slither_sim::SimConfig>("SimConfig");
    assert_eq!(TrainConfig::from_toml("").unwrap(), TrainConfig::default(), "TrainConfig");
}

#[test]
fn the_shipped_recipe_randomises_a_plain_task_does_not() {
    // SPEC §8: on in the shipped recipe, off in a plain task.
    let recipe = slither_train::TrainConfig::default();
    assert_eq!(recipe.env.randomize, slither_task::DomainRandomization::shipped());
    let r = &recipe.env.randomize;
    assert!(r.friction_scale.is_some() && r.mass_scale.is_some() && r.torque_limit_nm.is_some() && r.terrains.len() > 1);
    assert!(slither_task::LocalNavConfig::default().randomize.is_off());
}

#[test]
fn every_committed_training_config_loads() {
    // configs/ also holds navigator params files (`--params`); a training
    // config names its method.
    let dir = format!("{}/../../configs", env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        if path.extension().is_some_and(|e| e == "toml") && text.lines().any(|l| l.starts_with("method = ")) {
            load(&format!("configs/{}", path.file_name().unwrap().to_string_lossy()));
            n += 1;
        }
    }
    assert!(n >= 10, "found {n} training configs in {dir}");
}

#[test]
fn the_decision_rate_configs_are_the_05_hz_recipe_per_simulated_second() {
    // The ablation's base: the recipe shipped until 2026-12-24.
    let shipped = load("configs/decision-rate-0.5hz.toml");
    let per_second = |c: &TrainConfig| {
        let d = c.env.decision_s;
        [
            c.env.episode_decisions as f64 * d,
            (c.agent.gamma as f64).powf(1.0 / d),
            c.rollout.updates_per_step as f64 / d,
            c.schedule.max_decisions as f64 * d,
            c.schedule.eval_every as f64 * d,
            c.env.reward.proximity / d,
            c.env.reward.smoothness / d,
        ]
    };
    let want = per_second(&shipped);
    for (hz, horizon) in [("0.25", 1), ("1", 2), ("2", 4), ("5", 10)] {
        let cfg = load(&format!("configs/decision-rate-{hz}hz.toml"));
        assert!((1.0 / cfg.env.decision_s - hz.parse::<f64>().unwrap()).abs() < 1e-9, "{hz} Hz");
        for (k, (got, want)) in per_second(&cfg).iter().zip(&want).enumerate() {
            assert!((got - want).abs() <= 1e-5 * want.abs(), "{hz} Hz, quantity {k}: {got} against the shipped {want}");
        }
        // The teacher: the shipped labels, each looking about 2 s ahead.
        assert_eq!(cfg.teacher.horizon, horizon, "{hz} Hz");
        assert_eq!((cfg.prior.decisions, cfg.prior.teacher_acts), (shipped.prior.decisions, shipped.prior.teacher_acts));
        assert!(cfg.rollout.buffer_size as u64 >= cfg.schedule.max_decisions.min(shipped.rollout.buffer_size as u64));
        // Nothing else differs from the shipped recipe.
        let same = TrainConfig {
            env: slither_task::LocalNavConfig {
                decision_s: shipped.env.decision_s,
                episode_decisions: shipped.env.episode_decisions,
                reward: shipped.env.reward.clone(),
                ..cfg.env.clone()
            },
            agent: slither_learn::AgentConfig { gamma: shipped.agent.gamma, ..cfg.agent.clone() },
            rollout: slither_learn::LoopConfig {
                updates_per_step: shipped.rollout.updates_per_step,
                buffer_size: shipped.rollout.buffer_size,
                ..cfg.rollout.clone()
            },
            schedule: slither_train::ScheduleConfig {
                max_decisions: shipped.schedule.max_decisions,
                eval_every: shipped.schedule.eval_every,
                max_minutes: shipped.schedule.max_minutes,
                ..cfg.schedule.clone()
            },
            teacher: slither_train::TeacherConfig { horizon: shipped.teacher.horizon, ..cfg.teacher.clone() },
            ..cfg.clone()
        };
        assert_eq!(same, shipped, "{hz} Hz differs from the shipped recipe in more than its rate's scaling");
    }
}

#[test]
fn the_lillicrap_config_is_the_ddpg_papers_settings_on_the_papers_networks() {
    use slither_learn::{Algo, NoiseKind};
    let nets = load("configs/ddpg-paper-nets.toml");
    let paper = load("configs/ddpg-paper-lillicrap.toml");
    let a = &paper.agent;
    assert_eq!(a.algo, Algo::Ddpg);
    assert_eq!((a.actor_hidden.as_slice(), a.critic_hidden.as_slice()), (&[512, 256, 128][..], &[512, 512, 256][..]));
    assert_eq!((a.actor_lr, a.critic_lr, a.tau, a.batch_size), (1e-4, 1e-3, 1e-3, 64));
    assert_eq!((a.critic_weight_decay, a.critic_action_layer, a.last_layer_scale), (1e-2, 1, 3e-3));
    assert!(!a.critic_layer_norm && a.bc_alpha == 0.0);
    assert_eq!(paper.rollout.buffer_size, 1_000_000);
    assert_eq!(paper.rollout.noise, NoiseKind::Ou { sigma: 0.2, theta: 0.15 });
    assert_eq!(paper.rollout.updates_per_step, 1.0);
    // The task is the same as the other file's: only the learner differs.
    assert_eq!(paper.env, nets.env);
    assert_eq!(paper.agent.gamma, nets.agent.gamma);
    // The other file keeps slither's settings: no decay, the action at the input.
    assert_eq!((nets.agent.critic_weight_decay, nets.agent.critic_action_layer), (0.0, 0));
}

#[test]
fn the_end_to_end_configs_are_their_recipes_in_whole_mazes_with_range_features() {
    // The arm on the shipped recipe, and on the 0.5 Hz one shipped until 2026-12-24.
    for (recipe, arm) in
        [("policies/local-nav.toml", "configs/end-to-end.toml"), ("configs/decision-rate-0.5hz.toml", "configs/end-to-end-0.5hz.toml")]
    {
        let shipped = load(recipe);
        let e2e = load(arm);
        assert_eq!(e2e.env.observation, slither_task::ObservationLayout::Paper21Sectors8, "{arm}");
        assert_eq!(e2e.env.maze, Some(slither_task::MazeEpisodes { sides: [4, 8], cell_m: 3.0, wall_height_m: 1.0 }), "{arm}");
        // Nothing else differs: the recipe and its budget are the shipped ones.
        let same = TrainConfig {
            env: slither_task::LocalNavConfig { observation: shipped.env.observation, maze: None, ..e2e.env.clone() },
            ..e2e.clone()
        };
        assert_eq!(same, shipped, "{arm}");
    }
}

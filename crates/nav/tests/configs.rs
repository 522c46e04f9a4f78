//! The committed training recipes parse and say what their comments claim.

use slither_nav::{Method, TrainConfig};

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
fn rl_recipes_use_one_update_per_decision() {
    for (path, method) in
        [("configs/td3.toml", Method::Td3), ("configs/ddpg.toml", Method::Ddpg), ("configs/ddpg-paper.toml", Method::Ddpg)]
    {
        let cfg = load(path);
        assert_eq!(cfg.method, method, "{path}");
        assert_eq!(cfg.rollout.updates_per_step, 1.0, "{path}");
        assert_eq!(cfg.rollout.n_step, 1, "{path}");
        assert!(!cfg.agent.critic_layer_norm, "{path}: plain critics");
        assert_eq!(cfg.schedule.max_decisions, 1_000_000, "{path}: bounded by minutes, not decisions");
    }
}

#[test]
fn paper_recipe_has_the_papers_networks_and_ou_noise() {
    let cfg = load("configs/ddpg-paper.toml");
    assert_eq!(cfg.agent.actor_hidden, vec![512, 256, 128]);
    assert_eq!(cfg.agent.critic_hidden, vec![512, 512, 256]);
    assert!(matches!(cfg.rollout.noise, slither_learn::NoiseKind::Ou { .. }));
    assert_eq!(cfg.schedule.max_minutes, 60.0);
    assert_eq!(cfg.schedule.stop_success, 0.9);
}

#[test]
fn twelve_gait_baseline_keeps_the_session_3_recipe() {
    // The recipe shipped until session 4, now that the defaults moved on.
    let cfg = load("configs/dagger-discrete.toml");
    assert_eq!(cfg.method, Method::Dagger);
    assert!(cfg.discrete_head);
    assert_eq!(cfg.rollout.updates_per_step, 2.0);
    assert_eq!(cfg.rollout.student_noise, 0.0);
    assert_eq!((cfg.schedule.eval_every, cfg.schedule.max_decisions, cfg.schedule.max_minutes), (500, 1_000_000, 15.0));
}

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
    assert_eq!(shipped.method, Method::Dagger);
    assert_eq!(shipped.rollout.updates_per_step, default.rollout.updates_per_step);
    assert_eq!(toml::to_string(&shipped).unwrap(), toml::to_string(&default).unwrap());
}

#[test]
fn rl_recipes_use_one_update_per_decision() {
    for (path, method) in [("configs/td3.toml", Method::Td3), ("configs/ddpg.toml", Method::Ddpg)] {
        let cfg = load(path);
        assert_eq!(cfg.method, method, "{path}");
        assert_eq!(cfg.rollout.updates_per_step, 1.0, "{path}");
        assert_eq!(cfg.rollout.n_step, 1, "{path}");
    }
}

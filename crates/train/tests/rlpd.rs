//! The shipped recipe's method (`rlpd`) end to end on a tiny budget: the
//! prior phase labels, the RL phase does not, and a run killed in the RL
//! phase resumes with its prior data.

use slither_train::{Method, TrainConfig, train};

#[test]
fn rlpd_labels_only_its_prior_decisions_and_resumes_in_the_rl_phase() {
    let dir = std::env::temp_dir().join(format!("slither-rlpd-{}", std::process::id()));
    let text = "method = \"rlpd\"\nseed = 3\n[prior]\ndecisions = 4\nteacher_acts = 2\ncritic_warmup_updates = 4\n\
                [rollout]\nn_envs = 2\n[agent]\nbatch_size = 8\n[schedule]\nmax_decisions = 8\neval_every = 4\neval_episodes = 1\neval_seconds = 2.0\n";
    let mut cfg = TrainConfig::from_toml(text).unwrap();
    assert_eq!(cfg.method, Method::Rlpd);
    let first = train(&cfg, &dir, false, |_| {}).unwrap();
    let labels: Vec<u64> = first.rows.iter().map(|r| r.labels).collect();
    assert_eq!(labels, vec![4, 4], "the teacher labels the 4 prior decisions and nothing after");
    // Resumed from the RL phase's checkpoint with a larger budget.
    cfg.schedule.max_decisions = 16;
    let resumed = train(&cfg, &dir, true, |_| {}).unwrap();
    let steps: Vec<u64> = resumed.rows.iter().map(|r| r.env_steps).collect();
    assert_eq!(steps, vec![4, 8, 12, 16]);
    assert!(resumed.rows.iter().all(|r| r.labels == 4), "no labels after resuming");
    assert!(resumed.rows[3].updates > resumed.rows[1].updates, "RL went on updating");
    // A config that differs in anything but the schedule is refused, by key:
    // the critic's tensors have the same sizes with the action at its second
    // layer, so loading them would go unnoticed.
    for (changed, key) in [
        (
            TrainConfig { agent: slither_learn::AgentConfig { critic_action_layer: 1, ..cfg.agent.clone() }, ..cfg.clone() },
            "agent.critic_action_layer",
        ),
        (TrainConfig { seed: 4, ..cfg.clone() }, "seed"),
    ] {
        let e = train(&changed, &dir, true, |_| {}).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(&format!("another `{key}`")), "{e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

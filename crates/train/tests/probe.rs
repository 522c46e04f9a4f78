//! `slither probe` on tiny runs: a run's state loads back into the learner
//! it trained, the probed numbers are that learner's actor and critic on
//! the shared states, and a run without a critic is refused in one line.

use slither_train::probe::{OMEGA_INDEX, OMEGA_SWEEP, ProbedRun, probe, shared_states};
use slither_train::{TrainConfig, train};

fn tiny(method: &str, seed: u64, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("slither-probe-{name}-{}", std::process::id()));
    let algo = if method == "ddpg" { "ddpg" } else { "td3" };
    let text = format!(
        "method = \"{method}\"\nseed = {seed}\n[rollout]\nn_envs = 2\nwarmup_steps = 4\n[agent]\nalgo = \"{algo}\"\nbatch_size = 8\nactor_hidden = [16]\n\
         critic_hidden = [16]\n[schedule]\nmax_decisions = 12\neval_every = 12\neval_episodes = 1\neval_seconds = 2.0\n"
    );
    let cfg = TrainConfig::from_toml(&text).unwrap();
    train(&cfg, &dir, false, |_| {}).unwrap();
    dir
}

#[test]
fn a_probe_reads_the_actor_and_critic_a_run_left_on_states_every_run_shares() {
    let (ddpg, td3) = (tiny("ddpg", 1, "ddpg"), tiny("td3", 2, "td3"));
    let runs = [ProbedRun::load(&ddpg).unwrap(), ProbedRun::load(&td3).unwrap()];
    assert_eq!((runs[0].decisions, runs[1].decisions), (12, 12));
    // The same states for both: 5 from each run's replay, the first run's first.
    let states = shared_states(&runs, 5);
    assert_eq!(states.len(), 10);
    assert_eq!(states[0], runs[0].replay.get(0).obs);
    assert_eq!(states[5], runs[1].replay.get(0).obs);
    let p = probe(&runs[1], &states);
    assert_eq!((p.run.as_str(), p.states, p.decisions), ("td3 seed 2", 10, 12));
    // Its figures are the learner's own outputs on those states.
    let actions: Vec<Vec<f32>> = states.iter().map(|s| runs[1].agent.act(s)).collect();
    let mean_omega = actions.iter().map(|a| a[OMEGA_INDEX]).sum::<f32>() / 10.0;
    assert!((p.action_mean[OMEGA_INDEX] - mean_omega).abs() < 1e-6);
    let still = OMEGA_SWEEP.iter().position(|&w| w == 0.0).unwrap();
    let q_still: f32 = states
        .iter()
        .zip(&actions)
        .map(|(s, a)| {
            let mut a = a.clone();
            a[OMEGA_INDEX] = 0.0;
            runs[1].agent.q_values(s, &a)[0]
        })
        .sum::<f32>()
        / 10.0;
    assert!((p.q_by_omega[still] - q_still).abs() < 1e-5, "{} vs {q_still}", p.q_by_omega[still]);
    assert_eq!(runs[1].agent.q_values(&states[0], &actions[0]).len(), 2, "TD3's twin critics");
    assert_eq!(runs[0].agent.q_values(&states[0], &actions[0]).len(), 1, "DDPG's one critic");
    for f in p.saturated.iter().chain([&p.prefers_motion]) {
        assert!((0.0..=1.0).contains(f));
    }
    // A method that trains no critic has nothing to probe.
    let dagger = tiny("dagger", 1, "dagger");
    let e = ProbedRun::load(&dagger).err().expect("refused").to_string();
    assert!(e.contains("trains no critic") && e.lines().count() == 1, "{e}");
    for dir in [ddpg, td3, dagger] {
        std::fs::remove_dir_all(dir).ok();
    }
}

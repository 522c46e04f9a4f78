//! `slither probe` on tiny runs: a run's state loads back into the learner
//! it trained, the probed numbers are that learner's actor and critic on
//! the shared states, and runs that cannot be probed are refused in one
//! line.

use slither_learn::checkpoint::Policy;
use slither_train::probe::{OMEGA_INDEX, OMEGA_SWEEP, ProbedRun, probe, shared_states};
use slither_train::{TrainConfig, train};

fn tiny(method: &str, seed: u64, name: &str, extra: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("slither-probe-{name}-{}", std::process::id()));
    let algo = if method == "ddpg" { "ddpg" } else { "td3" };
    let text = format!(
        "method = \"{method}\"\nseed = {seed}\n{extra}[rollout]\nn_envs = 2\nwarmup_steps = 4\n[agent]\nalgo = \"{algo}\"\nbatch_size = 8\n\
         actor_hidden = [16]\ncritic_hidden = [16]\n[schedule]\nmax_decisions = 40\neval_every = 40\neval_episodes = 1\neval_seconds = 2.0\n"
    );
    let cfg = TrainConfig::from_toml(&text).unwrap();
    train(&cfg, &dir, false, |_| {}).unwrap();
    dir
}

#[test]
fn a_probe_reads_the_actor_and_critic_a_run_left_on_states_every_run_shares() {
    let (ddpg, td3) = (tiny("ddpg", 1, "ddpg", ""), tiny("td3", 2, "td3", ""));
    let runs = [ProbedRun::load(&ddpg, 5).unwrap(), ProbedRun::load(&td3, 5).unwrap()];
    assert_eq!((runs[0].decisions, runs[1].decisions), (40, 40));
    // The learner is the one the run saved, not a fresh one from its seed.
    let saved = Policy::load(&td3.join("last.safetensors")).unwrap();
    let fresh = slither_learn::Agent::new(21, 7, runs[1].cfg.agent.clone(), runs[1].cfg.seed).unwrap();
    let s0 = &runs[1].states[0];
    assert_eq!(runs[1].agent.act(s0), saved.act(s0));
    assert_ne!(runs[1].agent.act(s0), fresh.act(s0), "the state was loaded");
    // The same states for both: 5 from each run's replay, the first run's first.
    let states = shared_states(&runs).unwrap();
    assert_eq!(states.len(), 10);
    assert_eq!(states[..5], runs[0].states[..]);
    assert_eq!(states[5..], runs[1].states[..]);
    let p = probe(&runs[1], &states);
    assert_eq!((p.label.as_str(), p.states, p.decisions), ("td3 seed 2", 10, 40));
    // Its figures are the learner's own outputs on those states, recomputed here.
    let agent = &runs[1].agent;
    let q = |s: &[f32], a: &[f32], omega: f32| {
        let mut a = a.to_vec();
        a[OMEGA_INDEX] = omega;
        agent.q_values(s, &a)[0]
    };
    let actions: Vec<Vec<f32>> = states.iter().map(|s| agent.act(s)).collect();
    let mean_omega = actions.iter().map(|a| a[OMEGA_INDEX]).sum::<f32>() / 10.0;
    assert!((p.action_mean[OMEGA_INDEX] - mean_omega).abs() < 1e-6);
    let still = OMEGA_SWEEP.iter().position(|&w| w == 0.0).unwrap();
    let q_still: f32 = states.iter().zip(&actions).map(|(s, a)| q(s, a, 0.0)).sum::<f32>() / 10.0;
    assert!((p.q_by_omega[still] - q_still).abs() < 1e-5, "{} vs {q_still}", p.q_by_omega[still]);
    let moves = states.iter().zip(&actions).filter(|(s, a)| q(s, a, -1.0).max(q(s, a, 1.0)) > q(s, a, 0.0)).count();
    assert_eq!(p.prefers_motion, moves as f32 / 10.0);
    let gap: f32 = states
        .iter()
        .zip(&actions)
        .map(|(s, a)| {
            let best = OMEGA_SWEEP.iter().copied().max_by(|&x, &y| q(s, a, x).total_cmp(&q(s, a, y))).unwrap();
            (best - a[OMEGA_INDEX]).abs()
        })
        .sum::<f32>()
        / 10.0;
    assert!((p.omega_gap - gap).abs() < 1e-5, "{} vs {gap}", p.omega_gap);
    assert_eq!(agent.q_values(s0, &actions[0]).len(), 2, "TD3's twin critics");
    assert_eq!(runs[0].agent.q_values(s0, &actions[0]).len(), 1, "DDPG's one critic");
    // Runs whose observations mean different things share no states.
    let head = tiny("td3", 3, "head", "[env]\nframe = \"head\"\n");
    let mixed = [ProbedRun::load(&td3, 5).unwrap(), ProbedRun::load(&head, 5).unwrap()];
    let e = shared_states(&mixed).unwrap_err().to_string();
    assert!(e.contains("head frame") && e.contains("robot frame") && e.lines().count() == 1, "{e}");
    // A method that trains no critic has nothing to probe.
    let dagger = tiny("dagger", 1, "dagger", "");
    let e = ProbedRun::load(&dagger, 5).err().expect("refused").to_string();
    assert!(e.contains("trains no critic") && e.lines().count() == 1, "{e}");
    for dir in [ddpg, td3, head, dagger] {
        std::fs::remove_dir_all(dir).ok();
    }
}

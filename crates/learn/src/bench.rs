//! Timing for `slither bench learn` (SPEC §7): learner updates per second,
//! batch 256, on this thread.

use std::time::Instant;

use crate::{Agent, AgentConfig, AgentConfigError, Replay, Transition};

/// A replay of 10,000 deterministic filler transitions: the cost of an
/// update does not depend on the data.
pub fn filler_replay(obs_dim: usize, act_dim: usize) -> Replay {
    let mut replay = Replay::new(obs_dim, act_dim, 10_000);
    let mut x = 0.1f32;
    for _ in 0..10_000 {
        let obs: Vec<f32> = (0..obs_dim).map(|k| (x * (k + 1) as f32).sin()).collect();
        let act: Vec<f32> = (0..act_dim).map(|k| (x * (k + 3) as f32).cos()).collect();
        replay.push(&Transition { obs: &obs, action: &act, label: &act, reward: x.sin(), next_obs: &obs, discount: 0.95 });
        x += 0.37;
    }
    replay
}

/// Updates per second of an agent with `cfg` over `seconds`, on
/// [`filler_replay`].
pub fn updates_per_s(obs_dim: usize, act_dim: usize, cfg: AgentConfig, seconds: f64) -> Result<f64, AgentConfigError> {
    let replay = filler_replay(obs_dim, act_dim);
    let mut agent = Agent::new(obs_dim, act_dim, cfg, 1)?;
    for _ in 0..5 {
        agent.update(&replay);
    }
    let start = Instant::now();
    let mut n = 0u64;
    while start.elapsed().as_secs_f64() < seconds {
        agent.update(&replay);
        n += 1;
    }
    Ok(n as f64 / start.elapsed().as_secs_f64())
}

//! `slither probe`: what a training run's networks do, read off its
//! resumable state, on states that every probed run shares.
//!
//! A run that shows no sign of learning can stall in its actor (outputs
//! pinned at the bounds of tanh, or at a gait that does not move) or in its
//! critic (no preference between moving and lying still, so the actor's
//! gradient has nothing to climb). Probing two runs on the same states,
//! one that learns and one that does not, tells which: the actor's outputs
//! per action dimension, and the critic's value of the actor's action with
//! the frequency ω swept across its range, the rest held.

use std::path::Path;

use serde::Serialize;
use slither_learn::{Agent, Replay};

use crate::config::TrainConfig;
use crate::error::TrainError;

/// Index of the CPG frequency ω in the action (SPEC §4.4): at 0 the body
/// lies still whatever the other parameters.
pub const OMEGA_INDEX: usize = 2;

/// The normalised values of ω the critic is asked about, −1 … 1.
pub const OMEGA_SWEEP: [f32; 9] = [-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0];

/// An action value whose magnitude is above this counts as pinned at
/// tanh's bound.
pub const SATURATED_ABOVE: f32 = 0.99;

/// A run's networks, as its last checkpoint left them, and a sample of the
/// states its replay data held.
pub struct ProbedRun {
    /// The run's folder.
    pub dir: String,
    /// Its config (`config.toml`).
    pub cfg: TrainConfig,
    /// Its learner.
    pub agent: Agent,
    /// Up to `states_per_run` observations of its replay data, evenly
    /// spaced through its storage (the replay itself is not kept: a 10^6
    /// buffer is 232 MB).
    pub states: Vec<Vec<f32>>,
    /// Decisions it had collected.
    pub decisions: u64,
}

impl ProbedRun {
    /// Loads `dir/config.toml` and `dir/state.safetensors`, keeping
    /// `states_per_run` states of its replay data.
    pub fn load(dir: &Path, states_per_run: usize) -> Result<ProbedRun, TrainError> {
        let cfg = TrainConfig::load(Some(&dir.join("config.toml")))?;
        if cfg.method.algo().is_none() {
            return Err(TrainError::BadState {
                path: dir.display().to_string(),
                reason: format!("method {} trains no critic; probe an actor-critic run (ddpg, td3, rlpd, dagger-td3bc)", cfg.method.name()),
            });
        }
        let obs_dim = cfg.env.observation.dim();
        let act_dim = slither_gait::ACTION_DIM;
        let mut agent = Agent::new(obs_dim, act_dim, cfg.agent.clone(), cfg.seed)?;
        let state = dir.join("state.safetensors");
        let (counters, tensors) = crate::run::read_state(&state, &mut agent)?;
        let mut replay = Replay::new(obs_dim, act_dim, cfg.rollout.buffer_size);
        replay.load_tensors("replay", &tensors).map_err(|reason| TrainError::BadState { path: state.display().to_string(), reason })?;
        let (n, take) = (replay.len(), states_per_run.min(replay.len()));
        let states = (0..take).map(|k| replay.get(k * n / take).obs.to_vec()).collect();
        Ok(ProbedRun { dir: dir.display().to_string(), cfg, agent, states, decisions: counters.env_steps })
    }
}

/// Every run's states, one set for all: from where each run has been. Runs
/// whose observations mean different things (layout or frame) cannot share
/// states, and are refused naming the first that differs.
pub fn shared_states(runs: &[ProbedRun]) -> Result<Vec<Vec<f32>>, TrainError> {
    let Some(first) = runs.first() else { return Ok(Vec::new()) };
    let meaning = |r: &ProbedRun| (r.cfg.env.observation, r.cfg.env.frame);
    if let Some(other) = runs.iter().find(|r| meaning(r) != meaning(first)) {
        return Err(TrainError::BadState {
            path: other.dir.clone(),
            reason: format!(
                "its observations ({} in the {} frame) are not {}'s ({} in the {} frame); probe runs of one observation layout together",
                other.cfg.env.observation,
                format!("{:?}", other.cfg.env.frame).to_lowercase(),
                first.dir,
                first.cfg.env.observation,
                format!("{:?}", first.cfg.env.frame).to_lowercase()
            ),
        });
    }
    Ok(runs.iter().flat_map(|r| r.states.iter().cloned()).collect())
}

/// What one run's networks do on the shared states.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NetworkProbe {
    /// The run's folder.
    pub dir: String,
    /// Its method and seed, e.g. "ddpg seed 1".
    pub label: String,
    /// Decisions it had collected.
    pub decisions: u64,
    /// States probed.
    pub states: usize,
    /// Mean of each normalised action dimension.
    pub action_mean: Vec<f32>,
    /// Standard deviation of each, across the states.
    pub action_std: Vec<f32>,
    /// Fraction of the states where each is pinned (|a| > 0.99).
    pub pinned_share: Vec<f32>,
    /// Mean |ω| of the actor's actions, normalised (0: lying still).
    pub omega_abs_mean: f32,
    /// Mean over the states of the first critic's value of the actor's
    /// action with ω replaced by each of [`OMEGA_SWEEP`].
    pub q_by_omega: Vec<f32>,
    /// Fraction of the states where the critic values full speed (ω = ±1,
    /// the better of the two) above lying still (ω = 0).
    pub prefers_motion: f32,
    /// Mean over the states of the distance between the actor's ω and the
    /// critic's best ω on the sweep: how far the actor would have to move
    /// (the sweep's steps of 0.25 leave up to 0.125 of it even for an
    /// actor at its critic's optimum).
    pub omega_gap: f32,
}

/// Probes `run`'s actor and first critic on `states`.
pub fn probe(run: &ProbedRun, states: &[Vec<f32>]) -> NetworkProbe {
    let agent = &run.agent;
    let act_dim = agent.act_dim();
    let n = states.len().max(1) as f32;
    let (mut sum, mut sq, mut pinned) = (vec![0.0f32; act_dim], vec![0.0f32; act_dim], vec![0.0f32; act_dim]);
    let (mut omega_abs, mut q_by_omega, mut moves, mut gap) = (0.0, vec![0.0f32; OMEGA_SWEEP.len()], 0.0, 0.0);
    for obs in states {
        let action = agent.act(obs);
        for (d, &a) in action.iter().enumerate() {
            sum[d] += a;
            sq[d] += a * a;
            pinned[d] += f32::from(a.abs() > SATURATED_ABOVE);
        }
        omega_abs += action[OMEGA_INDEX].abs();
        let q: Vec<f32> = OMEGA_SWEEP
            .iter()
            .map(|&omega| {
                let mut a = action.clone();
                a[OMEGA_INDEX] = omega;
                agent.q_values(obs, &a)[0]
            })
            .collect();
        for (total, v) in q_by_omega.iter_mut().zip(&q) {
            *total += v;
        }
        let at = |omega: f32| q[OMEGA_SWEEP.iter().position(|&w| w == omega).expect("on the sweep")];
        moves += f32::from(at(-1.0).max(at(1.0)) > at(0.0));
        let best = (0..q.len()).max_by(|&a, &b| q[a].total_cmp(&q[b])).unwrap_or(0);
        gap += (OMEGA_SWEEP[best] - action[OMEGA_INDEX]).abs();
    }
    let mean: Vec<f32> = sum.iter().map(|s| s / n).collect();
    NetworkProbe {
        dir: run.dir.clone(),
        label: format!("{} seed {}", run.cfg.method.name(), run.cfg.seed),
        decisions: run.decisions,
        states: states.len(),
        action_std: sq.iter().zip(&mean).map(|(s, m)| (s / n - m * m).max(0.0).sqrt()).collect(),
        action_mean: mean,
        pinned_share: pinned.iter().map(|p| p / n).collect(),
        omega_abs_mean: omega_abs / n,
        q_by_omega: q_by_omega.iter().map(|q| q / n).collect(),
        prefers_motion: moves / n,
        omega_gap: gap / n,
    }
}

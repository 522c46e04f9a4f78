//! Several envs stepped together (in parallel on rayon's pool), with
//! automatic reset and per-episode bookkeeping.

use rayon::prelude::*;

use crate::env::{Env, Step};

/// Statistics of one finished episode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeEnd {
    /// Sum of rewards.
    pub ret: f32,
    /// Task successes (e.g. goals reached).
    pub successes: u32,
    /// Decisions.
    pub steps: u32,
}

/// One env's step as seen by a trainer.
#[derive(Clone, Debug)]
pub struct StepOut {
    /// Observation the action was chosen from.
    pub obs: Vec<f32>,
    /// What the env returned (its `obs` is the next observation, before any reset).
    pub step: Step,
}

/// The seed of episode `episode` (counted over all envs of a batch, in the
/// order they start: env order at the first reset, then env order within
/// each step) of a run seeded `run_seed`: the one seeding rule of the Rust
/// rollout and of the Python vector envs.
pub fn episode_seed(run_seed: u64, episode: u64) -> u64 {
    run_seed.wrapping_mul(1_000_003).wrapping_add(episode)
}

/// A batch of envs. Episode `k` (counted over all envs, in env order) is
/// reset with [`episode_seed`]`(seed, k)`, so a run is reproducible for a
/// given seed whatever the thread count.
pub struct VecEnv<E> {
    /// The envs.
    pub envs: Vec<E>,
    obs: Vec<Vec<f32>>,
    ret: Vec<f32>,
    successes: Vec<u32>,
    steps: Vec<u32>,
    episodes_started: u64,
    seed: u64,
}

impl<E: Env + Send> VecEnv<E> {
    /// Resets every env.
    pub fn new(mut envs: Vec<E>, seed: u64) -> VecEnv<E> {
        assert!(!envs.is_empty(), "need at least one env");
        let mut started = 0;
        let obs = envs
            .iter_mut()
            .map(|e| {
                started += 1;
                e.reset(episode_seed(seed, started - 1))
            })
            .collect();
        let n = envs.len();
        VecEnv { envs, obs, ret: vec![0.0; n], successes: vec![0; n], steps: vec![0; n], episodes_started: started, seed }
    }

    /// Current observation of every env.
    pub fn obs(&self) -> &[Vec<f32>] {
        &self.obs
    }

    /// Episodes started so far (the next reset seed's counter).
    pub fn episodes_started(&self) -> u64 {
        self.episodes_started
    }

    /// Steps env `k` with `actions[k]`, all in parallel; envs whose episode
    /// ended are reset. Returns every step and the episodes that ended.
    pub fn step(&mut self, actions: &[Vec<f32>]) -> (Vec<StepOut>, Vec<EpisodeEnd>) {
        assert_eq!(actions.len(), self.envs.len(), "one action per env");
        let steps: Vec<Step> = self.envs.par_iter_mut().zip(actions.par_iter()).map(|(e, a)| e.step(a)).collect();
        let mut out = Vec::with_capacity(steps.len());
        let mut ended = Vec::new();
        for (k, step) in steps.into_iter().enumerate() {
            self.ret[k] += step.reward;
            self.successes[k] += step.successes;
            self.steps[k] += 1;
            let done = step.terminated || step.truncated;
            let next = step.obs.clone();
            out.push(StepOut { obs: std::mem::replace(&mut self.obs[k], next), step });
            if done {
                ended.push(EpisodeEnd { ret: self.ret[k], successes: self.successes[k], steps: self.steps[k] });
                (self.ret[k], self.successes[k], self.steps[k]) = (0.0, 0, 0);
                let seed = episode_seed(self.seed, self.episodes_started);
                self.episodes_started += 1;
                self.obs[k] = self.envs[k].reset(seed);
            }
        }
        (out, ended)
    }
}

//! Training loops over a [`VecEnv`]: off-policy RL (DDPG / TD3 / TD3+BC) and
//! DAgger. Each `iterate` does one decision in every env and the learner's
//! share of updates; the caller owns the outer loop (evaluation,
//! checkpoints, stopping).
//!
//! In the off-policy loop the learner's updates and the envs' steps run at
//! the same time (`rayon::join`): the envs act with the actor as it was at
//! the start of the iteration, so the result does not depend on which
//! finishes first.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::agent::Agent;
use crate::env::{Env, Teacher};
use crate::noise::{Noise, NoiseKind};
use crate::replay::{NStep, Replay};
use crate::rollout::{EpisodeEnd, StepOut, VecEnv};

/// Hyper-parameters of the data-collection loops, with defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LoopConfig {
    /// Envs stepped together.
    pub n_envs: usize,
    /// Off-policy: decisions with uniformly random actions before the actor acts.
    pub warmup_steps: u64,
    /// Learner updates per env decision (fractions accumulate).
    pub updates_per_step: f32,
    /// Replay capacity, transitions.
    pub buffer_size: usize,
    /// Steps summed into one return before bootstrapping (1 = plain TD).
    pub n_step: usize,
    /// Exploration noise on the actor's actions.
    pub noise: NoiseKind,
    /// DAgger: labelled decisions in which the teacher, not the student, acts
    /// (plain behaviour cloning data) before the student takes over.
    pub teacher_steps: u64,
    /// DAgger: exploration noise on the student's actions (std, action units).
    pub student_noise: f32,
}

impl Default for LoopConfig {
    fn default() -> Self {
        LoopConfig {
            n_envs: 4,
            warmup_steps: 2000,
            updates_per_step: 1.0,
            buffer_size: 200_000,
            n_step: 1,
            noise: NoiseKind::Gaussian { sigma: 0.2 },
            teacher_steps: 1000,
            student_noise: 0.0,
        }
    }
}

impl LoopConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), String> {
        if self.n_envs == 0 || self.n_envs > 1024 {
            return Err(format!("n_envs must be in 1..=1024, got {}", self.n_envs));
        }
        if !(self.updates_per_step.is_finite() && self.updates_per_step >= 0.0) {
            return Err(format!("updates_per_step must be a finite number ≥ 0, got {}", self.updates_per_step));
        }
        if self.buffer_size == 0 || self.n_step == 0 {
            return Err("buffer_size and n_step must be ≥ 1".into());
        }
        let sigma = match self.noise {
            NoiseKind::Gaussian { sigma } => sigma,
            NoiseKind::Ou { sigma, theta } if (0.0..=1.0).contains(&theta) => sigma,
            NoiseKind::Ou { theta, .. } => return Err(format!("noise.theta must be in [0, 1], got {theta}")),
        };
        for (name, v) in [("noise.sigma", sigma), ("student_noise", self.student_noise)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} must be a finite number ≥ 0, got {v}"));
            }
        }
        Ok(())
    }
}

/// What one iteration did.
#[derive(Clone, Debug, Default)]
pub struct Progress {
    /// Decisions taken in this iteration (one per env).
    pub env_steps: u64,
    /// Learner updates done in this iteration.
    pub updates: u64,
    /// Teacher labels requested in this iteration.
    pub labels: u64,
    /// Episodes that ended in this iteration.
    pub episodes: Vec<EpisodeEnd>,
    /// Mean learner loss over the iteration's updates (critic TD error for
    /// RL, behaviour-cloning error for DAgger), NaN when there were none.
    pub loss: f32,
}

/// Per-env n-step accumulators feeding one replay buffer.
fn store(replay: &mut Replay, nsteps: &mut [NStep], outs: &[StepOut], actions: &[Vec<f32>], labels: &[Vec<f32>]) {
    for (k, out) in outs.iter().enumerate() {
        let s = &out.step;
        nsteps[k].push(replay, &out.obs, &actions[k], &labels[k], s.reward, &s.obs, s.terminated, s.truncated);
    }
}

/// Off-policy actor-critic training (DDPG, TD3, TD3+BC).
pub struct OffPolicy<E> {
    /// The envs.
    pub envs: VecEnv<E>,
    /// Replay memory.
    pub replay: Replay,
    /// Loop settings.
    pub cfg: LoopConfig,
    /// Decisions taken so far, all envs.
    pub env_steps: u64,
    /// Prior data (e.g. a teacher's decisions) mixed into every minibatch,
    /// with the fraction of each batch it fills (RLPD's symmetric sampling: 0.5).
    pub prior: Option<(Replay, f32)>,
    nsteps: Vec<NStep>,
    noise: Vec<Noise>,
    rng: StdRng,
    update_credit: f32,
}

impl<E: Env + Send> OffPolicy<E> {
    /// A loop over `envs` with a fresh replay buffer (or `replay`, e.g. the
    /// data a DAgger phase collected).
    pub fn new(envs: Vec<E>, cfg: LoopConfig, gamma: f32, seed: u64, replay: Option<Replay>) -> OffPolicy<E> {
        let (obs_dim, act_dim) = (envs[0].obs_dim(), envs[0].act_dim());
        let n = envs.len();
        OffPolicy {
            envs: VecEnv::new(envs, seed),
            replay: replay.unwrap_or_else(|| Replay::new(obs_dim, act_dim, cfg.buffer_size)),
            nsteps: (0..n).map(|_| NStep::new(cfg.n_step, gamma)).collect(),
            noise: (0..n).map(|_| Noise::new(cfg.noise, act_dim)).collect(),
            rng: StdRng::seed_from_u64(seed ^ 0x5EED_0FF0),
            cfg,
            env_steps: 0,
            prior: None,
            update_credit: 0.0,
        }
    }

    /// The loop with `prior` data filling `fraction` of every minibatch.
    pub fn with_prior(mut self, prior: Replay, fraction: f32) -> OffPolicy<E> {
        self.prior = Some((prior, fraction));
        self
    }

    /// One decision in every env, with updates running alongside.
    pub fn iterate(&mut self, agent: &mut Agent) -> Progress {
        let act_dim = agent.act_dim();
        let warm = self.env_steps < self.cfg.warmup_steps;
        let actions: Vec<Vec<f32>> = self
            .envs
            .obs()
            .iter()
            .zip(self.noise.iter_mut())
            .map(|(obs, noise)| {
                if warm {
                    (0..act_dim).map(|_| self.rng.random_range(-1.0f32..=1.0)).collect()
                } else {
                    let mut a = agent.act(obs);
                    a.iter_mut().zip(noise.sample(&mut self.rng)).for_each(|(a, n)| *a = (*a + n).clamp(-1.0, 1.0));
                    a
                }
            })
            .collect();
        let n_envs = actions.len() as u64;
        // Updates start with the actor: no backlog of credit from the warm-up.
        let prior = self.prior.as_ref().map(|(r, f)| (r, *f));
        let stored = self.replay.len() + prior.map(|(r, _)| r.len()).unwrap_or(0);
        let ready = stored >= agent.cfg.batch_size && !warm;
        if ready {
            self.update_credit += self.cfg.updates_per_step * n_envs as f32;
        }
        let n_updates = self.update_credit.floor() as u64;
        self.update_credit -= n_updates as f32;
        let replay = &self.replay;
        let envs = &mut self.envs;
        let ((outs, episodes), loss) = rayon::join(
            || envs.step(&actions),
            || {
                let total: f32 = (0..n_updates).map(|_| agent.update_from(replay, prior, true).critic_loss).sum();
                total / n_updates as f32
            },
        );
        for out in &outs {
            agent.normalizer.observe(&out.obs);
        }
        store(&mut self.replay, &mut self.nsteps, &outs, &actions, &actions);
        for (noise, out) in self.noise.iter_mut().zip(&outs) {
            if out.step.terminated || out.step.truncated {
                noise.reset();
            }
        }
        self.env_steps += n_envs;
        Progress { env_steps: n_envs, updates: n_updates, labels: 0, episodes, loss }
    }
}

/// DAgger (Ross et al. 2011): the teacher labels every state the envs visit;
/// for the first `teacher_steps` decisions the teacher's action is executed
/// (behaviour cloning), afterwards the student's own, so the data covers the
/// states the student actually reaches. The actor regresses on all labels.
pub struct Dagger<E> {
    /// The envs.
    pub envs: VecEnv<E>,
    /// Labelled transitions (action executed, teacher label, reward): usable
    /// later by TD3+BC.
    pub replay: Replay,
    /// Loop settings.
    pub cfg: LoopConfig,
    /// Labels collected so far.
    pub labels: u64,
    nsteps: Vec<NStep>,
    rng: StdRng,
    update_credit: f32,
}

impl<E: Env + Send + Sync> Dagger<E> {
    /// A loop over `envs`.
    pub fn new(envs: Vec<E>, cfg: LoopConfig, gamma: f32, seed: u64) -> Dagger<E> {
        let (obs_dim, act_dim) = (envs[0].obs_dim(), envs[0].act_dim());
        let n = envs.len();
        Dagger {
            envs: VecEnv::new(envs, seed),
            replay: Replay::new(obs_dim, act_dim, cfg.buffer_size),
            nsteps: (0..n).map(|_| NStep::new(cfg.n_step, gamma)).collect(),
            rng: StdRng::seed_from_u64(seed ^ 0xDA66_E500),
            cfg,
            labels: 0,
            update_credit: 0.0,
        }
    }

    /// Labels every env's state (in parallel), steps every env, then fits.
    pub fn iterate<T: Teacher<E> + Sync>(&mut self, agent: &mut Agent, teacher: &T) -> Progress {
        let sigma = self.cfg.student_noise;
        let student: Vec<Vec<f32>> = self
            .envs
            .obs()
            .iter()
            .map(|obs| {
                let mut a = agent.act(obs);
                if sigma > 0.0 {
                    for v in a.iter_mut() {
                        let z: f32 = rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut self.rng);
                        *v = (*v + sigma * z).clamp(-1.0, 1.0);
                    }
                }
                a
            })
            .collect();
        let labels: Vec<Vec<f32>> = self.envs.envs.par_iter().zip(student.par_iter()).map(|(e, s)| teacher.label(e, s)).collect();
        let actions = if self.labels < self.cfg.teacher_steps { labels.clone() } else { student };
        let (outs, episodes) = self.envs.step(&actions);
        for out in &outs {
            agent.normalizer.observe(&out.obs);
        }
        store(&mut self.replay, &mut self.nsteps, &outs, &actions, &labels);
        let n = outs.len() as u64;
        self.labels += n;
        self.update_credit += self.cfg.updates_per_step * n as f32;
        let mut n_updates = 0;
        let mut loss = 0.0;
        while self.update_credit >= 1.0 && self.replay.len() >= 2 {
            loss += agent.bc_update(&self.replay);
            self.update_credit -= 1.0;
            n_updates += 1;
        }
        Progress { env_steps: n, updates: n_updates, labels: n, episodes, loss: loss / n_updates as f32 }
    }
}

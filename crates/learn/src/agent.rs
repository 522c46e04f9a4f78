//! DDPG (Lillicrap et al. 2016, the paper's algorithm) and TD3 (Fujimoto et
//! al. 2018), with an optional behaviour-cloning term in the actor loss
//! (TD3+BC, Fujimoto & Gu 2021) and a pure behaviour-cloning step for
//! imitation. One file, read top to bottom: config, networks, update.
//!
//! TD3 differs from DDPG in three switches, all in [`AgentConfig`]: twin
//! critics with the minimum as target (clipped double Q), noise on the
//! target action (target smoothing), and an actor updated every
//! `policy_delay` critic updates.

use rand::SeedableRng;
use rand::rngs::StdRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::adam::Adam;
use crate::mlp::{Cache, LateInput, Mlp, Output};
use crate::normalizer::Normalizer;
use crate::replay::{Batch, Replay};

/// Which actor-critic algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Algo {
    /// One critic, no target smoothing, actor updated every step.
    Ddpg,
    /// Twin critics, target smoothing, delayed actor.
    Td3,
}

/// Every hyper-parameter of the agent, with its default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AgentConfig {
    /// DDPG or TD3.
    pub algo: Algo,
    /// Hidden layer widths of the actor (ReLU, tanh output).
    pub actor_hidden: Vec<usize>,
    /// Hidden layer widths of each critic (ReLU, linear output).
    pub critic_hidden: Vec<usize>,
    /// Layer norm in the critics' hidden layers (RLPD): keeps Q from
    /// extrapolating to actions the data does not cover, which lets a
    /// learner take more updates per decision.
    pub critic_layer_norm: bool,
    /// The critic layer whose input the action joins: 0 = the first, with
    /// the observation; 1 = the DDPG paper's, after the first hidden layer.
    /// Left out of written configs at 0, so headers read as they did.
    #[serde(skip_serializing_if = "is_zero")]
    pub critic_action_layer: usize,
    /// L2 weight decay on the critics' weights, added to the loss as
    /// this·½‖W‖² (the DDPG paper's 1e-2). 0 = none, and then left out of
    /// written configs.
    #[serde(skip_serializing_if = "is_zero_f32")]
    pub critic_weight_decay: f32,
    /// Adam step size of the actor.
    pub actor_lr: f32,
    /// Adam step size of the critics.
    pub critic_lr: f32,
    /// Discount per decision.
    pub gamma: f32,
    /// Polyak factor of the target networks per update.
    pub tau: f32,
    /// Minibatch size.
    pub batch_size: usize,
    /// TD3: std of the noise on target actions.
    pub target_noise: f32,
    /// TD3: clip of that noise.
    pub target_noise_clip: f32,
    /// TD3: critic updates per actor update (DDPG uses 1).
    pub policy_delay: usize,
    /// TD3+BC's α: weight of Q against the squared distance to the labelled
    /// action in the actor loss, λ = α / mean|Q|. 0 = plain RL. With prior
    /// data in the batch, only its rows (the teacher's) carry the BC term.
    pub bc_alpha: f32,
    /// The Q-filter of Nair et al. 2018: the BC term acts on a row only where
    /// the critic values the labelled action above the actor's, so the actor
    /// is pulled toward the teacher only where the teacher is still better.
    pub bc_q_filter: bool,
    /// Initial weights of the last layers are drawn in ±this (DDPG paper).
    pub last_layer_scale: f32,
    /// Normalise observations by running mean and std.
    pub normalize_obs: bool,
}

fn is_zero(v: &usize) -> bool {
    *v == 0
}

fn is_zero_f32(v: &f32) -> bool {
    *v == 0.0
}

impl Default for AgentConfig {
    fn default() -> Self {
        AgentConfig {
            algo: Algo::Td3,
            actor_hidden: vec![128, 128],
            critic_hidden: vec![128, 128],
            critic_layer_norm: false,
            critic_action_layer: 0,
            critic_weight_decay: 0.0,
            actor_lr: 1e-3,
            critic_lr: 1e-3,
            gamma: 0.95,
            tau: 0.005,
            batch_size: 256,
            target_noise: 0.2,
            target_noise_clip: 0.5,
            policy_delay: 2,
            bc_alpha: 0.0,
            bc_q_filter: false,
            last_layer_scale: 3e-3,
            normalize_obs: false,
        }
    }
}

impl AgentConfig {
    /// The paper's networks: actor 512-256-128, critic 512-512-256.
    pub fn paper() -> AgentConfig {
        AgentConfig { algo: Algo::Ddpg, actor_hidden: vec![512, 256, 128], critic_hidden: vec![512, 512, 256], ..AgentConfig::default() }
    }

    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        let positive =
            [("actor_lr", self.actor_lr), ("critic_lr", self.critic_lr), ("tau", self.tau), ("last_layer_scale", self.last_layer_scale)];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be a finite number > 0, got {v}"));
            }
        }
        for (name, v) in [
            ("target_noise", self.target_noise),
            ("target_noise_clip", self.target_noise_clip),
            ("bc_alpha", self.bc_alpha),
            ("critic_weight_decay", self.critic_weight_decay),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} must be a finite number ≥ 0, got {v}"));
            }
        }
        if !(self.gamma.is_finite() && (0.0..1.0).contains(&self.gamma)) {
            return Err(format!("gamma must be in [0, 1), got {}", self.gamma));
        }
        if self.tau > 1.0 {
            return Err(format!("tau must be ≤ 1, got {}", self.tau));
        }
        if self.batch_size == 0 || self.policy_delay == 0 {
            return Err("batch_size and policy_delay must be ≥ 1".into());
        }
        for (name, h) in [("actor_hidden", &self.actor_hidden), ("critic_hidden", &self.critic_hidden)] {
            if h.is_empty() || h.iter().any(|&w| w == 0 || w > 4096) {
                return Err(format!("{name} must list 1 or more widths in 1..=4096, got {h:?}"));
            }
        }
        if self.critic_action_layer > self.critic_hidden.len() {
            return Err(format!(
                "critic_action_layer must be 0..={} for {} hidden critic layers, got {}",
                self.critic_hidden.len(),
                self.critic_hidden.len(),
                self.critic_action_layer
            ));
        }
        Ok(())
    }
}

/// Losses of one update, for metrics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UpdateStats {
    /// Mean squared TD error of the first critic.
    pub critic_loss: f32,
    /// Mean Q of the actor's actions (when the actor was updated).
    pub mean_q: f32,
    /// Mean squared distance of the actor's actions to the labels.
    pub bc_loss: f32,
}

/// An agent config with a bad field (the message names it).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid agent config: {0}")]
pub struct AgentConfigError(pub String);

/// An actor, its critics, their targets and optimisers.
#[derive(Debug)]
pub struct Agent {
    /// Hyper-parameters.
    pub cfg: AgentConfig,
    /// The policy: observation → action in (-1, 1).
    pub actor: Mlp,
    actor_target: Mlp,
    critics: Vec<Mlp>,
    critic_targets: Vec<Mlp>,
    actor_opt: Adam,
    critic_opts: Vec<Adam>,
    /// Observation statistics (applied when `cfg.normalize_obs`).
    pub normalizer: Normalizer,
    /// Updates done.
    pub updates: u64,
    rng: StdRng,
    scratch: Scratch,
}

/// Buffers reused by every update.
#[derive(Clone, Debug, Default)]
struct Scratch {
    batch: Batch,
    actor_cache: Cache,
    critic_cache: Cache,
    critic_input: Vec<f32>,
    target: Vec<f32>,
    grad: Vec<f32>,
    out_grad: Vec<f32>,
}

/// Row-wise concatenation [obs | action] for the critics.
fn concat_rows(obs: &[f32], obs_dim: usize, action: &[f32], act_dim: usize, out: &mut Vec<f32>) {
    out.clear();
    for (o, a) in obs.chunks_exact(obs_dim).zip(action.chunks_exact(act_dim)) {
        out.extend_from_slice(o);
        out.extend_from_slice(a);
    }
}

impl Agent {
    /// A freshly initialised agent for `obs_dim` observations and `act_dim`
    /// actions. Panics on a config that fails [`AgentConfig::validate`].
    pub fn new(obs_dim: usize, act_dim: usize, cfg: AgentConfig, seed: u64) -> Result<Agent, AgentConfigError> {
        cfg.validate().map_err(AgentConfigError)?;
        let mut rng = StdRng::seed_from_u64(seed);
        let sizes = |input: usize, hidden: &[usize], out: usize| [vec![input], hidden.to_vec(), vec![out]].concat();
        let actor = Mlp::new(&sizes(obs_dim, &cfg.actor_hidden, act_dim), Output::Tanh, cfg.last_layer_scale, &mut rng);
        let n_critics = if cfg.algo == Algo::Td3 { 2 } else { 1 };
        let critics: Vec<Mlp> = (0..n_critics)
            .map(|_| {
                // Rows are [observation | action] either way; a late action skips the first layers.
                let late = (cfg.critic_action_layer > 0).then_some(LateInput { layer: cfg.critic_action_layer, width: act_dim });
                let shape = sizes(obs_dim + act_dim, &cfg.critic_hidden, 1);
                let critic = Mlp::with_late_input(&shape, late, Output::Linear, cfg.last_layer_scale, &mut rng);
                if cfg.critic_layer_norm { critic.with_layer_norm() } else { critic }
            })
            .collect();
        Ok(Agent {
            actor_target: actor.clone(),
            actor_opt: Adam::new(actor.params.len(), cfg.actor_lr),
            critic_opts: critics.iter().map(|c| Adam::new(c.params.len(), cfg.critic_lr)).collect(),
            critic_targets: critics.clone(),
            critics,
            actor,
            normalizer: Normalizer::new(obs_dim, cfg.normalize_obs),
            cfg,
            updates: 0,
            rng,
            scratch: Scratch::default(),
        })
    }

    /// Restarts the minibatch / target-noise random stream (trainers reseed
    /// per iteration so a resumed run draws what an uninterrupted one would).
    pub fn reseed(&mut self, seed: u64) {
        self.rng = StdRng::seed_from_u64(seed);
    }

    /// Every learned quantity as named tensors (networks, targets, optimiser
    /// moments, observation statistics), for a resumable checkpoint.
    pub fn state_tensors(&self) -> crate::checkpoint::Tensors {
        let mut t: crate::checkpoint::Tensors = Vec::new();
        let mut net = |name: String, n: &Mlp, opt: Option<&Adam>| {
            t.push((format!("{name}.params"), vec![n.params.len()], n.params.clone()));
            if let Some(opt) = opt {
                let (m, v, step) = opt.state();
                t.push((format!("{name}.adam_m"), vec![m.len()], m.to_vec()));
                t.push((format!("{name}.adam_v"), vec![v.len()], v.to_vec()));
                t.push((format!("{name}.adam_t"), vec![1], vec![step as f32]));
            }
        };
        net("actor".into(), &self.actor, Some(&self.actor_opt));
        net("actor_target".into(), &self.actor_target, None);
        for (i, (c, o)) in self.critics.iter().zip(&self.critic_opts).enumerate() {
            net(format!("critic{i}"), c, Some(o));
        }
        for (i, c) in self.critic_targets.iter().enumerate() {
            net(format!("critic{i}_target"), c, None);
        }
        let n = &self.normalizer;
        t.push(("obs_mean".into(), vec![n.mean.len()], n.mean.iter().map(|&x| x as f32).collect()));
        t.push(("obs_m2".into(), vec![n.m2.len()], n.m2.iter().map(|&x| x as f32).collect()));
        t.push(("obs_count".into(), vec![1], vec![n.count as f32]));
        t.push(("updates".into(), vec![2], vec![(self.updates >> 24) as f32, (self.updates & 0xFF_FFFF) as f32]));
        t
    }

    /// Restores [`Agent::state_tensors`] into an agent built with the same
    /// config and sizes.
    pub fn load_state_tensors(&mut self, t: &std::collections::HashMap<String, (Vec<usize>, Vec<f32>)>) -> Result<(), String> {
        type Map = std::collections::HashMap<String, (Vec<usize>, Vec<f32>)>;
        fn get<'a>(t: &'a Map, name: &str, len: usize) -> Result<&'a [f32], String> {
            let (_, v) = t.get(name).ok_or_else(|| format!("checkpoint lacks {name}"))?;
            if v.len() != len {
                return Err(format!("{name} has {} values, this config needs {len}", v.len()));
            }
            Ok(v)
        }
        fn restore(t: &Map, name: &str, n: &mut Mlp, opt: Option<&mut Adam>) -> Result<(), String> {
            let len = n.params.len();
            n.params.copy_from_slice(get(t, &format!("{name}.params"), len)?);
            if let Some(opt) = opt {
                let step = get(t, &format!("{name}.adam_t"), 1)?[0] as i32;
                opt.set_state(get(t, &format!("{name}.adam_m"), len)?, get(t, &format!("{name}.adam_v"), len)?, step)?;
            }
            Ok(())
        }
        restore(t, "actor", &mut self.actor, Some(&mut self.actor_opt))?;
        restore(t, "actor_target", &mut self.actor_target, None)?;
        for (i, (c, o)) in self.critics.iter_mut().zip(self.critic_opts.iter_mut()).enumerate() {
            restore(t, &format!("critic{i}"), c, Some(o))?;
        }
        for (i, c) in self.critic_targets.iter_mut().enumerate() {
            restore(t, &format!("critic{i}_target"), c, None)?;
        }
        let dim = self.normalizer.mean.len();
        self.normalizer.mean = get(t, "obs_mean", dim)?.iter().map(|&x| x as f64).collect();
        self.normalizer.m2 = get(t, "obs_m2", dim)?.iter().map(|&x| x as f64).collect();
        self.normalizer.count = get(t, "obs_count", 1)?[0] as f64;
        let u = get(t, "updates", 2)?;
        self.updates = ((u[0] as u64) << 24) | u[1] as u64;
        Ok(())
    }

    /// Observation length.
    pub fn obs_dim(&self) -> usize {
        self.actor.input_dim()
    }

    /// Action length.
    pub fn act_dim(&self) -> usize {
        self.actor.output_dim()
    }

    /// The deterministic policy's action for one raw observation.
    pub fn act(&self, obs: &[f32]) -> Vec<f32> {
        let mut x = obs.to_vec();
        self.normalizer.normalize(&mut x);
        self.actor.predict(&x)
    }

    /// Each critic's value of `action` in one raw observation (what a run
    /// believes, for probing it: `slither probe`).
    pub fn q_values(&self, obs: &[f32], action: &[f32]) -> Vec<f32> {
        let mut row = obs.to_vec();
        self.normalizer.normalize(&mut row);
        row.extend_from_slice(action);
        self.critics.iter().map(|c| c.predict(&row)[0]).collect()
    }

    /// Samples a minibatch and normalises its observations. With `prior`,
    /// RLPD's symmetric sampling (Ball et al. 2023): `prior_fraction` of the
    /// rows come from the prior data, the rest from `replay` (all from the
    /// prior while `replay` holds less than one batch).
    fn sample(&mut self, replay: &Replay, prior: Option<(&Replay, f32)>) {
        let s = &mut self.scratch;
        let n = self.cfg.batch_size;
        match prior {
            Some((prior, fraction)) if !prior.is_empty() => {
                let from_prior = if replay.len() < n { n } else { ((n as f32 * fraction).round() as usize).min(n) };
                prior.sample(from_prior, &mut self.rng, &mut s.batch);
                s.batch.prior_rows = from_prior;
                if from_prior < n {
                    replay.sample_more(n - from_prior, &mut self.rng, &mut s.batch);
                }
            }
            _ => replay.sample(n, &mut self.rng, &mut s.batch),
        }
        let dim = self.actor.input_dim();
        for row in s.batch.obs.chunks_exact_mut(dim).chain(s.batch.next_obs.chunks_exact_mut(dim)) {
            self.normalizer.normalize(row);
        }
    }

    /// One actor-critic update from a uniform minibatch of `replay`.
    pub fn update(&mut self, replay: &Replay) -> UpdateStats {
        self.update_from(replay, None, true)
    }

    /// One update from a minibatch of `replay` mixed with `prior` data
    /// (`(buffer, fraction of each batch)`, RLPD-style). With `train_actor`
    /// false only the critics (and their targets) learn: the value of the
    /// current actor, e.g. a behaviour-cloned one, before it starts to move.
    pub fn update_from(&mut self, replay: &Replay, prior: Option<(&Replay, f32)>, train_actor: bool) -> UpdateStats {
        self.sample(replay, prior);
        let mut stats = UpdateStats::default();
        self.td_targets();
        self.critic_step(&mut stats);
        self.updates += 1;
        let delay = if self.cfg.algo == Algo::Td3 { self.cfg.policy_delay as u64 } else { 1 };
        if !train_actor {
            for (t, c) in self.critic_targets.iter_mut().zip(&self.critics) {
                t.soft_update(c, self.cfg.tau);
            }
        } else if self.updates.is_multiple_of(delay) {
            self.actor_step(&mut stats);
            // 4. Targets trail the learners.
            self.actor_target.soft_update(&self.actor, self.cfg.tau);
            for (t, c) in self.critic_targets.iter_mut().zip(&self.critics) {
                t.soft_update(c, self.cfg.tau);
            }
        }
        stats
    }

    /// Step 1, the TD target: y = r + discount · min_i Q'_i(s', π'(s') + clipped noise)
    /// for the sampled batch (into `scratch.target`).
    fn td_targets(&mut self) {
        let (obs_dim, act_dim, n) = (self.obs_dim(), self.act_dim(), self.cfg.batch_size);
        let s = &mut self.scratch;
        let mut next_action = self.actor_target.forward(&s.batch.next_obs, n, &mut s.actor_cache).to_vec();
        if self.cfg.algo == Algo::Td3 {
            let clip = self.cfg.target_noise_clip;
            for a in next_action.iter_mut() {
                let z: f32 = StandardNormal.sample(&mut self.rng);
                *a = (*a + (self.cfg.target_noise * z).clamp(-clip, clip)).clamp(-1.0, 1.0);
            }
        }
        concat_rows(&s.batch.next_obs, obs_dim, &next_action, act_dim, &mut s.critic_input);
        s.target.clear();
        s.target.resize(n, f32::INFINITY);
        for critic in &self.critic_targets {
            let q = critic.forward(&s.critic_input, n, &mut s.critic_cache);
            s.target.iter_mut().zip(q).for_each(|(t, &q)| *t = t.min(q));
        }
        for ((t, &r), &d) in s.target.iter_mut().zip(&s.batch.reward).zip(&s.batch.discount) {
            *t = r + d * *t;
        }
    }

    /// Step 2: the critics regress on y: loss = mean (Q(s, a) − y)².
    fn critic_step(&mut self, stats: &mut UpdateStats) {
        let (obs_dim, act_dim, n) = (self.obs_dim(), self.act_dim(), self.cfg.batch_size);
        let s = &mut self.scratch;
        concat_rows(&s.batch.obs, obs_dim, &s.batch.action, act_dim, &mut s.critic_input);
        for (i, (critic, opt)) in self.critics.iter_mut().zip(self.critic_opts.iter_mut()).enumerate() {
            let q = critic.forward(&s.critic_input, n, &mut s.critic_cache);
            s.out_grad.clear();
            s.out_grad.extend(q.iter().zip(&s.target).map(|(&q, &y)| 2.0 * (q - y) / n as f32));
            if i == 0 {
                stats.critic_loss = q.iter().zip(&s.target).map(|(&q, &y)| (q - y) * (q - y)).sum::<f32>() / n as f32;
            }
            s.grad.clear();
            s.grad.resize(critic.params.len(), 0.0);
            critic.backward_with(&mut s.critic_cache, &s.out_grad, Some(&mut s.grad), false);
            if self.cfg.critic_weight_decay > 0.0 {
                critic.add_weight_decay(&mut s.grad, self.cfg.critic_weight_decay);
            }
            opt.step(&mut critic.params, &s.grad);
        }
    }

    /// Step 3, the actor: maximise λ·Q(s, π(s)) − ‖π(s) − label‖² when bc_alpha > 0
    /// (on the labelled rows, optionally only where the label's Q is higher:
    /// the Q-filter), else Q alone.
    fn actor_step(&mut self, stats: &mut UpdateStats) {
        let (obs_dim, act_dim, n) = (self.obs_dim(), self.act_dim(), self.cfg.batch_size);
        let s = &mut self.scratch;
        let action = self.actor.forward(&s.batch.obs, n, &mut s.actor_cache).to_vec();
        // Rows that carry a teacher's label: the prior rows when the batch
        // mixes in prior data, else every row.
        let labelled = if s.batch.prior_rows > 0 { s.batch.prior_rows } else { n };
        let mut bc_on: Vec<bool> = (0..n).map(|k| self.cfg.bc_alpha > 0.0 && k < labelled).collect();
        if self.cfg.bc_alpha > 0.0 && self.cfg.bc_q_filter {
            concat_rows(&s.batch.obs, obs_dim, &s.batch.label, act_dim, &mut s.critic_input);
            let q_label = self.critics[0].forward(&s.critic_input, n, &mut s.critic_cache).to_vec();
            concat_rows(&s.batch.obs, obs_dim, &action, act_dim, &mut s.critic_input);
            let q_actor = self.critics[0].forward(&s.critic_input, n, &mut s.critic_cache);
            bc_on.iter_mut().zip(q_label.iter().zip(q_actor)).for_each(|(on, (ql, qa))| *on &= ql > qa);
        }
        concat_rows(&s.batch.obs, obs_dim, &action, act_dim, &mut s.critic_input);
        let q = self.critics[0].forward(&s.critic_input, n, &mut s.critic_cache);
        let mean_abs_q = q.iter().map(|q| q.abs()).sum::<f32>() / n as f32;
        stats.mean_q = q.iter().sum::<f32>() / n as f32;
        let lambda = if self.cfg.bc_alpha > 0.0 { self.cfg.bc_alpha / mean_abs_q.max(1e-6) } else { 1.0 };
        s.out_grad.clear();
        s.out_grad.resize(n, -lambda / n as f32);
        self.critics[0].backward(&mut s.critic_cache, &s.out_grad, None);
        let input_grad = s.critic_cache.input_grad();
        s.out_grad.clear();
        for ((row, (a, l)), &bc_on) in input_grad
            .chunks_exact(obs_dim + act_dim)
            .zip(action.chunks_exact(act_dim).zip(s.batch.label.chunks_exact(act_dim)))
            .zip(&bc_on)
        {
            for k in 0..act_dim {
                let bc = if bc_on { 2.0 * (a[k] - l[k]) / n as f32 } else { 0.0 };
                s.out_grad.push(row[obs_dim + k] + bc);
            }
        }
        stats.bc_loss = action.iter().zip(&s.batch.label).map(|(a, l)| (a - l) * (a - l)).sum::<f32>() / n as f32;
        s.grad.clear();
        s.grad.resize(self.actor.params.len(), 0.0);
        self.actor.backward_with(&mut s.actor_cache, &s.out_grad, Some(&mut s.grad), false);
        self.actor_opt.step(&mut self.actor.params, &s.grad);
    }

    /// One supervised step of the actor toward the labels of a minibatch
    /// (behaviour cloning: loss = mean ‖π(s) − label‖²). Returns the loss.
    pub fn bc_update(&mut self, replay: &Replay) -> f32 {
        self.sample(replay, None);
        let n = self.cfg.batch_size;
        let s = &mut self.scratch;
        let action = self.actor.forward(&s.batch.obs, n, &mut s.actor_cache);
        s.out_grad.clear();
        s.out_grad.extend(action.iter().zip(&s.batch.label).map(|(a, l)| 2.0 * (a - l) / n as f32));
        let loss = action.iter().zip(&s.batch.label).map(|(a, l)| (a - l) * (a - l)).sum::<f32>() / n as f32;
        s.grad.clear();
        s.grad.resize(self.actor.params.len(), 0.0);
        self.actor.backward_with(&mut s.actor_cache, &s.out_grad, Some(&mut s.grad), false);
        self.actor_opt.step(&mut self.actor.params, &s.grad);
        self.actor_target.params.copy_from_slice(&self.actor.params);
        loss
    }
}

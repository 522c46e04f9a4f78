//! A preallocated ring buffer of transitions, sampled uniformly.

use rand::RngExt;
use rand::rngs::StdRng;

/// One transition as the learner sees it. `discount` is γⁿ for an n-step
/// transition that did not end in a terminal state and 0 if it did, so a
/// time-limit truncation keeps bootstrapping.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition<'a> {
    /// Observation before the action.
    pub obs: &'a [f32],
    /// Action taken (in [-1, 1]).
    pub action: &'a [f32],
    /// A teacher's action for `obs`, when one labelled it (else the action taken).
    pub label: &'a [f32],
    /// (n-step) return collected.
    pub reward: f32,
    /// Observation n steps later.
    pub next_obs: &'a [f32],
    /// Factor on the bootstrapped value of `next_obs`.
    pub discount: f32,
}

/// Fixed-capacity replay memory; the oldest transitions are overwritten.
#[derive(Clone, Debug)]
pub struct Replay {
    obs_dim: usize,
    act_dim: usize,
    capacity: usize,
    len: usize,
    next: usize,
    obs: Vec<f32>,
    action: Vec<f32>,
    label: Vec<f32>,
    reward: Vec<f32>,
    next_obs: Vec<f32>,
    discount: Vec<f32>,
}

/// A sampled minibatch laid out row-major, ready for the networks.
#[derive(Clone, Debug, Default)]
pub struct Batch {
    /// batch × obs_dim.
    pub obs: Vec<f32>,
    /// batch × act_dim.
    pub action: Vec<f32>,
    /// batch × act_dim.
    pub label: Vec<f32>,
    /// batch.
    pub reward: Vec<f32>,
    /// batch × obs_dim.
    pub next_obs: Vec<f32>,
    /// batch.
    pub discount: Vec<f32>,
    /// Rows.
    pub size: usize,
    /// The first this many rows come from prior data (see `Agent::update_from`).
    pub prior_rows: usize,
}

impl Replay {
    /// An empty buffer holding up to `capacity` transitions.
    pub fn new(obs_dim: usize, act_dim: usize, capacity: usize) -> Replay {
        assert!(capacity > 0, "replay capacity must be > 0");
        Replay {
            obs_dim,
            act_dim,
            capacity,
            len: 0,
            next: 0,
            obs: vec![0.0; capacity * obs_dim],
            action: vec![0.0; capacity * act_dim],
            label: vec![0.0; capacity * act_dim],
            reward: vec![0.0; capacity],
            next_obs: vec![0.0; capacity * obs_dim],
            discount: vec![0.0; capacity],
        }
    }

    /// Transitions stored.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Stores a transition, overwriting the oldest when full.
    pub fn push(&mut self, t: &Transition) {
        let (o, a, k) = (self.obs_dim, self.act_dim, self.next);
        assert!(t.obs.len() == o && t.next_obs.len() == o, "observation must have {o} values");
        assert!(t.action.len() == a && t.label.len() == a, "action must have {a} values");
        self.obs[k * o..(k + 1) * o].copy_from_slice(t.obs);
        self.next_obs[k * o..(k + 1) * o].copy_from_slice(t.next_obs);
        self.action[k * a..(k + 1) * a].copy_from_slice(t.action);
        self.label[k * a..(k + 1) * a].copy_from_slice(t.label);
        self.reward[k] = t.reward;
        self.discount[k] = t.discount;
        self.next = (k + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// The stored rows as named tensors (for a resumable checkpoint).
    pub fn to_tensors(&self, prefix: &str) -> crate::checkpoint::Tensors {
        let (n, o, a) = (self.len, self.obs_dim, self.act_dim);
        vec![
            (format!("{prefix}.obs"), vec![n, o], self.obs[..n * o].to_vec()),
            (format!("{prefix}.action"), vec![n, a], self.action[..n * a].to_vec()),
            (format!("{prefix}.label"), vec![n, a], self.label[..n * a].to_vec()),
            (format!("{prefix}.reward"), vec![n], self.reward[..n].to_vec()),
            (format!("{prefix}.next_obs"), vec![n, o], self.next_obs[..n * o].to_vec()),
            (format!("{prefix}.discount"), vec![n], self.discount[..n].to_vec()),
            (format!("{prefix}.next"), vec![1], vec![self.next as f32]),
        ]
    }

    /// Refills an empty buffer from [`Replay::to_tensors`].
    pub fn load_tensors(&mut self, prefix: &str, t: &std::collections::HashMap<String, (Vec<usize>, Vec<f32>)>) -> Result<(), String> {
        let get = |name: &str| {
            t.get(&format!("{prefix}.{name}")).map(|(_, v)| v.as_slice()).ok_or_else(|| format!("checkpoint lacks {prefix}.{name}"))
        };
        let reward = get("reward")?;
        let n = reward.len();
        if n > self.capacity {
            return Err(format!("checkpoint holds {n} transitions, more than the buffer's {}", self.capacity));
        }
        let (o, a) = (self.obs_dim, self.act_dim);
        for (name, width) in [("obs", o), ("action", a), ("label", a), ("next_obs", o), ("discount", 1)] {
            if get(name)?.len() != n * width {
                return Err(format!("{prefix}.{name} does not match {n} transitions"));
            }
        }
        self.obs[..n * o].copy_from_slice(get("obs")?);
        self.action[..n * a].copy_from_slice(get("action")?);
        self.label[..n * a].copy_from_slice(get("label")?);
        self.reward[..n].copy_from_slice(reward);
        self.next_obs[..n * o].copy_from_slice(get("next_obs")?);
        self.discount[..n].copy_from_slice(get("discount")?);
        self.len = n;
        self.next = (get("next")?.first().copied().unwrap_or(0.0) as usize) % self.capacity;
        Ok(())
    }

    /// Row `k` (0 = oldest still stored is not guaranteed; storage order).
    pub fn get(&self, k: usize) -> Transition<'_> {
        assert!(k < self.len, "index {k} out of {} stored", self.len);
        let (o, a) = (self.obs_dim, self.act_dim);
        Transition {
            obs: &self.obs[k * o..(k + 1) * o],
            action: &self.action[k * a..(k + 1) * a],
            label: &self.label[k * a..(k + 1) * a],
            reward: self.reward[k],
            next_obs: &self.next_obs[k * o..(k + 1) * o],
            discount: self.discount[k],
        }
    }

    /// Draws `size` rows uniformly with replacement into `batch`.
    pub fn sample(&self, size: usize, rng: &mut StdRng, batch: &mut Batch) {
        batch.size = 0;
        batch.prior_rows = 0;
        for v in [&mut batch.obs, &mut batch.action, &mut batch.label, &mut batch.reward, &mut batch.next_obs, &mut batch.discount] {
            v.clear();
        }
        self.sample_more(size, rng, batch);
    }

    /// Appends `size` rows drawn uniformly with replacement to `batch` (how a
    /// minibatch mixes two buffers, e.g. online and prior data).
    pub fn sample_more(&self, size: usize, rng: &mut StdRng, batch: &mut Batch) {
        assert!(!self.is_empty(), "cannot sample an empty replay buffer");
        let (o, a) = (self.obs_dim, self.act_dim);
        batch.size += size;
        for _ in 0..size {
            let k = rng.random_range(0..self.len);
            batch.obs.extend_from_slice(&self.obs[k * o..(k + 1) * o]);
            batch.next_obs.extend_from_slice(&self.next_obs[k * o..(k + 1) * o]);
            batch.action.extend_from_slice(&self.action[k * a..(k + 1) * a]);
            batch.label.extend_from_slice(&self.label[k * a..(k + 1) * a]);
            batch.reward.push(self.reward[k]);
            batch.discount.push(self.discount[k]);
        }
    }
}

/// Turns a stream of one-step transitions from one env into n-step ones:
/// Σ γᵏ r_k over up to `n` steps, cut at the end of an episode.
#[derive(Clone, Debug)]
pub struct NStep {
    n: usize,
    gamma: f32,
    pending: std::collections::VecDeque<Pending>,
}

/// A step waiting for its n-step return: (obs, action, label, reward).
type Pending = (Vec<f32>, Vec<f32>, Vec<f32>, f32);

impl NStep {
    /// An accumulator for `n` ≥ 1 steps with discount `gamma`.
    pub fn new(n: usize, gamma: f32) -> NStep {
        NStep { n: n.max(1), gamma, pending: Default::default() }
    }

    /// Adds one step (`obs`, `action`, `label`, `reward` → `next_obs`) and
    /// pushes every transition that is now complete into `replay`.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        replay: &mut Replay,
        obs: &[f32],
        action: &[f32],
        label: &[f32],
        reward: f32,
        next_obs: &[f32],
        terminated: bool,
        truncated: bool,
    ) {
        self.pending.push_back((obs.to_vec(), action.to_vec(), label.to_vec(), reward));
        let ended = terminated || truncated;
        while self.pending.len() >= self.n || (ended && !self.pending.is_empty()) {
            let steps = self.pending.len();
            let ret: f32 = self.pending.iter().enumerate().map(|(k, p)| self.gamma.powi(k as i32) * p.3).sum();
            let discount = if terminated { 0.0 } else { self.gamma.powi(steps as i32) };
            let (o, a, l, _) = self.pending.pop_front().expect("non-empty");
            replay.push(&Transition { obs: &o, action: &a, label: &l, reward: ret, next_obs, discount });
            if !ended {
                break;
            }
        }
    }
}

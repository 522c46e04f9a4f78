//! The phases of a training run and everything method-specific: which
//! loop collects data (imitation or RL), which learner updates, and when
//! one phase hands over to the next.

use slither_learn::checkpoint::Policy;
use slither_learn::{Agent, Dagger, LoopConfig, OffPolicy, Replay};
use slither_task::{LocalNavEnv, LookaheadTeacher, TaskError};

use crate::config::TrainConfig;
use crate::error::TrainError;
use crate::method::Method;
use crate::state::{Counters, Saved};

/// Either data-collection loop.
// One value per training run: the size difference does not matter.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Phase {
    Imitation(Dagger<LocalNavEnv>),
    Rl(OffPolicy<LocalNavEnv>),
}

impl Phase {
    pub(crate) fn replay(&mut self) -> &mut Replay {
        match self {
            Phase::Imitation(d) => &mut d.replay,
            Phase::Rl(o) => &mut o.replay,
        }
    }

    pub(crate) fn divergences(&self) -> u64 {
        match self {
            Phase::Imitation(d) => d.envs.envs.iter().map(|e| e.divergences).sum(),
            Phase::Rl(o) => o.envs.envs.iter().map(|e| e.divergences).sum(),
        }
    }
}

/// Everything method-specific, in one place: adding a method means a
/// variant of [`Method`] and its arms here.
impl Method {
    /// Decisions of imitation before RL trains the actor: RLPD's prior
    /// phase, DAgger+TD3BC's DAgger phase; 0 for the RL methods and for
    /// those that only imitate (every policy of theirs is eligible as best).
    pub(crate) fn imitation_decisions(self, cfg: &TrainConfig) -> u64 {
        match self {
            Method::Rlpd => cfg.prior.decisions,
            Method::DaggerTd3bc => cfg.schedule.dagger_decisions,
            _ => 0,
        }
    }

    /// Whether the policy scores the teacher's gaits instead of setting the
    /// 7 values (imitation with `discrete_head`).
    pub(crate) fn uses_head(self, cfg: &TrainConfig) -> bool {
        cfg.discrete_head && matches!(self, Method::Bc | Method::Dagger)
    }

    /// The phase a run starts in, or resumes into (`saved`: what the
    /// checkpoint held).
    pub(crate) fn first_phase(self, setup: &Setup, c: &Counters, saved: &mut Saved, seed: u64) -> Result<Phase, TrainError> {
        let cfg = setup.cfg;
        let fresh = || Replay::new(setup.obs_dim, setup.act_dim, cfg.rollout.buffer_size);
        Ok(match self {
            Method::Ddpg | Method::Td3 => {
                let mut o = OffPolicy::new(setup.envs()?, cfg.rollout.clone(), cfg.agent.gamma, seed, saved.replay.take());
                o.env_steps = c.env_steps;
                Phase::Rl(o)
            }
            Method::DaggerTd3bc if c.fine_tuning => setup.fine_tune(setup.envs()?, saved.replay.take().unwrap_or_else(fresh), seed),
            Method::Rlpd if c.fine_tuning => {
                let prior = saved.prior.take().ok_or_else(|| TrainError::Resume("the training state lacks the prior data".into()))?;
                let mut o = setup.with_prior(setup.envs()?, Some(saved.replay.take().unwrap_or_else(fresh)), prior, seed);
                o.env_steps = c.env_steps;
                Phase::Rl(o)
            }
            Method::Bc | Method::Dagger | Method::DaggerTd3bc | Method::Rlpd => {
                let mut rollout = cfg.rollout.clone();
                if self == Method::Bc {
                    rollout.teacher_steps = u64::MAX;
                }
                if self == Method::Rlpd {
                    rollout.teacher_steps = cfg.prior.teacher_acts;
                    rollout.updates_per_step = cfg.prior.bc_updates_per_decision;
                }
                let mut d = Dagger::new(setup.envs()?, rollout, cfg.agent.gamma, seed);
                d.labels = c.labels;
                if let Some(r) = saved.replay.take() {
                    d.replay = r;
                }
                Phase::Imitation(d)
            }
        })
    }

    /// The phase that follows `phase` once its budget is spent, if any:
    /// DAgger → TD3+BC fine-tuning on the labels, and RLPD's prior phase →
    /// critic warm-up on the prior data, then TD3 with it in every batch.
    pub(crate) fn next_phase(self, setup: &Setup, c: &mut Counters, phase: &mut Phase, agent: &mut Agent) -> Option<Phase> {
        let cfg = setup.cfg;
        let Phase::Imitation(d) = phase else { return None };
        let data = |d: &mut Dagger<LocalNavEnv>| (std::mem::replace(&mut d.replay, Replay::new(1, 1, 1)), std::mem::take(&mut d.envs.envs));
        match self {
            Method::DaggerTd3bc if c.env_steps >= cfg.schedule.dagger_decisions => {
                let (replay, envs) = data(d);
                c.fine_tuning = true;
                Some(setup.fine_tune(envs, replay, cfg.seed))
            }
            Method::Rlpd if c.env_steps >= cfg.prior.decisions => {
                // The teacher's decisions become prior data; the critics first
                // learn the cloned actor's value on them, then RL takes over.
                let (prior, envs) = data(d);
                for _ in 0..cfg.prior.critic_warmup_updates {
                    agent.update_from(&prior, None, false);
                }
                c.updates += cfg.prior.critic_warmup_updates;
                c.fine_tuning = true;
                Some(Phase::Rl(setup.with_prior(envs, None, prior, cfg.seed)))
            }
            _ => None,
        }
    }
}

/// A run's fixed setup: the config, the discrete head (if any) and the
/// builders every method shares.
pub(crate) struct Setup<'a> {
    pub(crate) cfg: &'a TrainConfig,
    pub(crate) head: Option<Vec<[f32; slither_gait::ACTION_DIM]>>,
    pub(crate) act_dim: usize,
    /// Observations per decision (the task's layout).
    pub(crate) obs_dim: usize,
}

impl Setup<'_> {
    pub(crate) fn new(cfg: &TrainConfig) -> Setup<'_> {
        let head = cfg.method.uses_head(cfg).then(|| LookaheadTeacher::default().candidates);
        let act_dim = head.as_ref().map(|h| h.len()).unwrap_or(slither_gait::ACTION_DIM);
        Setup { cfg, head, act_dim, obs_dim: cfg.env.observation.dim() }
    }

    /// `rollout.n_envs` fresh envs of the task.
    pub(crate) fn envs(&self) -> Result<Vec<LocalNavEnv>, TaskError> {
        (0..self.cfg.rollout.n_envs)
            .map(|_| {
                let env = LocalNavEnv::new(self.cfg.env.clone())?;
                Ok(match &self.head {
                    Some(h) => env.with_head(h.clone()),
                    None => env,
                })
            })
            .collect()
    }

    /// The agent's actor as a policy file with header `extra`.
    pub(crate) fn policy(&self, agent: &Agent, extra: serde_json::Value) -> Policy {
        let p = Policy::new(&agent.actor, &agent.normalizer, extra);
        match &self.head {
            Some(h) => p.with_action_table(h.iter().map(|r| r.to_vec()).collect()),
            None => p,
        }
    }

    pub(crate) fn teacher(&self) -> LookaheadTeacher {
        self.cfg.teacher.teacher(self.head.is_some())
    }

    /// TD3+BC fine-tuning from `replay` (the labelled data).
    pub(crate) fn fine_tune(&self, envs: Vec<LocalNavEnv>, replay: Replay, seed: u64) -> Phase {
        let rollout = LoopConfig { warmup_steps: 0, ..self.cfg.rollout.clone() };
        Phase::Rl(OffPolicy::new(envs, rollout, self.cfg.agent.gamma, seed ^ 0xF1E7, Some(replay)))
    }

    /// RLPD's second phase: TD3 from the warm start, prior data in every batch.
    pub(crate) fn with_prior(&self, envs: Vec<LocalNavEnv>, replay: Option<Replay>, prior: Replay, seed: u64) -> OffPolicy<LocalNavEnv> {
        let rollout = LoopConfig { warmup_steps: 0, ..self.cfg.rollout.clone() };
        OffPolicy::new(envs, rollout, self.cfg.agent.gamma, seed ^ 0x9_71D, replay).with_prior(prior, self.cfg.prior.fraction)
    }
}

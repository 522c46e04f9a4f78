//! # slither-learn — learning (layer 4 of 7: above io, no robot knowledge)
//!
//! Deep off-policy RL and imitation, generic over an environment trait and
//! built on `slither-io` alone (which writes its checkpoints whole):
//! - [`mod@env`]: the environment and teacher traits (Gymnasium semantics).
//! - [`mlp`], [`adam`]: an f32 MLP with hand-written backprop, and Adam.
//! - [`replay`], [`noise`], [`normalizer`]: replay memory (n-step), exploration
//!   noise, observation statistics.
//! - [`agent`]: DDPG, TD3, TD3+BC and behaviour cloning.
//! - [`checkpoint`]: policies and training state as safetensors + JSON.
//!
//! ```
//! use slither_learn::{Agent, AgentConfig};
//!
//! // A fresh TD3 agent (the default config) for 21 observations and 7
//! // actions, seed 3: its deterministic policy acts through a tanh output.
//! let agent = Agent::new(21, 7, AgentConfig::default(), 3).unwrap();
//! let obs: Vec<f32> = (0..21).map(|i| (i as f32 - 10.0) / 10.0).collect();
//! let action = agent.act(&obs);
//! assert_eq!(action.len(), agent.act_dim());
//! assert!(action.iter().all(|a| (-1.0..=1.0).contains(a)));
//! ```

pub mod adam;
pub mod agent;
pub mod bench;
pub mod checkpoint;
pub mod env;
pub mod mlp;
pub mod noise;
pub mod normalizer;
pub mod replay;
pub mod rollout;
pub mod trainer;

pub use agent::{Agent, AgentConfig, AgentConfigError, Algo, UpdateStats};
pub use env::{Env, Step, Teacher};
pub use mlp::{LateInput, Mlp, Output};
pub use noise::{Noise, NoiseKind};
pub use normalizer::Normalizer;
pub use replay::{Batch, NStep, Replay, Transition};
pub use rollout::{EpisodeEnd, VecEnv, episode_seed};
pub use trainer::{Dagger, LoopConfig, OffPolicy, Progress};

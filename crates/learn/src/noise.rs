//! Exploration noise added to the actor's actions.

use rand::rngs::StdRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Which exploration noise to add.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", tag = "kind")]
pub enum NoiseKind {
    /// Independent N(0, σ²) per action entry (TD3's choice).
    Gaussian {
        /// Standard deviation, in action units.
        sigma: f32,
    },
    /// Ornstein–Uhlenbeck: temporally correlated, as in the DDPG paper.
    Ou {
        /// Standard deviation of the increments.
        sigma: f32,
        /// Mean reversion rate per step.
        theta: f32,
    },
}

/// A noise process for one env.
#[derive(Clone, Debug)]
pub struct Noise {
    kind: NoiseKind,
    state: Vec<f32>,
}

impl Noise {
    /// A process for `dim` action entries, starting at zero.
    pub fn new(kind: NoiseKind, dim: usize) -> Noise {
        Noise { kind, state: vec![0.0; dim] }
    }

    /// Back to zero (at the start of an episode).
    pub fn reset(&mut self) {
        self.state.iter_mut().for_each(|s| *s = 0.0);
    }

    /// The next noise sample.
    pub fn sample(&mut self, rng: &mut StdRng) -> &[f32] {
        for s in self.state.iter_mut() {
            let z: f32 = StandardNormal.sample(rng);
            *s = match self.kind {
                NoiseKind::Gaussian { sigma } => sigma * z,
                NoiseKind::Ou { sigma, theta } => *s - theta * *s + sigma * z,
            };
        }
        &self.state
    }
}

//! SPEC §4's local evaluation: fresh goals 1–4 m away, one per episode.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

use crate::config::LocalNavConfig;
use crate::env::{LocalNavEnv, LocalTask, evaluate};
use crate::randomize::DomainRandomization;

/// Result of the local evaluation.
#[derive(Clone, Debug, Serialize)]
pub struct LocalEval {
    /// Goals.
    pub episodes: usize,
    /// Fraction reached.
    pub success_rate: f64,
    /// Median time to reach, s, over the reached goals.
    pub median_time_s: Option<f64>,
}

/// SPEC §4's local evaluation: `episodes` goals 1–4 m away in a random
/// direction, `seconds` each (60 in the SPEC), success within `reach_m`.
/// Goal k uses seed `seed + k`, so results do not depend on thread count.
pub fn local_eval(
    cfg: &LocalNavConfig,
    policy: &(dyn Fn(&[f32]) -> Vec<f32> + Sync),
    episodes: usize,
    seed: u64,
    seconds: f64,
) -> Result<LocalEval, crate::TaskError> {
    // The nominal task on open ground (or its arena): training's
    // randomisation and maze worlds are not part of the test.
    let nominal = LocalNavConfig { randomize: DomainRandomization::default(), maze: None, ..cfg.clone() };
    Ok(local_eval_in(&LocalNavEnv::new(nominal)?, policy, episodes, seed, seconds))
}

/// [`local_eval`] in copies of `template` (any env with the local task).
pub fn local_eval_in<E: LocalTask>(
    template: &E,
    policy: &(dyn Fn(&[f32]) -> Vec<f32> + Sync),
    episodes: usize,
    seed: u64,
    seconds: f64,
) -> LocalEval {
    let times: Vec<Option<f64>> = (0..episodes)
        .into_par_iter()
        .map(|k| {
            let mut rng = StdRng::seed_from_u64(seed.wrapping_add(k as u64));
            let (r, phi) = (rng.random_range(1.0..=4.0), rng.random_range(-std::f64::consts::PI..std::f64::consts::PI));
            let mut env = template.clone();
            evaluate(&mut env, seed.wrapping_add(k as u64), r * phi.cos(), r * phi.sin(), seconds, policy)
        })
        .collect();
    let mut reached: Vec<f64> = times.iter().flatten().copied().collect();
    reached.sort_by(f64::total_cmp);
    LocalEval {
        episodes,
        success_rate: reached.len() as f64 / episodes.max(1) as f64,
        median_time_s: (!reached.is_empty()).then(|| reached[reached.len() / 2]),
    }
}

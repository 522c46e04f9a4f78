//! Timing for `slither bench learn`'s env half: local-navigation decisions
//! per second on one core.

use std::time::Instant;

use slither_learn::Env;

use crate::local::{LocalNavConfig, LocalNavEnv};

/// Decisions (2 s simulated each) per wall second of the default local
/// task under a fixed sidewinding action, over `seconds`, on one thread.
pub fn decisions_per_s(seconds: f64) -> anyhow::Result<f64> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    pool.install(|| {
        let mut env = LocalNavEnv::new(LocalNavConfig::default())?;
        env.reset(1);
        let action = [0.33f32, -0.33, 1.0, 0.32, 0.32, 0.0, 0.0];
        let start = Instant::now();
        let mut n = 0;
        while start.elapsed().as_secs_f64() < seconds {
            if env.step(&action).truncated {
                env.reset(n);
            }
            n += 1;
        }
        Ok(n as f64 / start.elapsed().as_secs_f64())
    })
}

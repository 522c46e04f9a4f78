//! The shipped local-navigation policy, compiled in so a fresh clone needs
//! no other file (made by `slither train --config policies/local-nav.toml`).

use std::path::Path;

use slither_learn::checkpoint::Policy;

use crate::local::OBS_DIM;

/// `policies/local-nav.safetensors`, as built into every binary.
pub const SHIPPED_POLICY: &[u8] = include_bytes!("../../../policies/local-nav.safetensors");

/// The policy in `path`, or the shipped one; checked against the task's sizes.
pub fn load_policy(path: Option<&Path>) -> anyhow::Result<Policy> {
    let policy = match path {
        Some(p) => Policy::load(p)?,
        None => Policy::from_bytes(SHIPPED_POLICY, "the shipped policy")?,
    };
    policy
        .check_shape(OBS_DIM, slither_gait::ACTION_DIM)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.map(|p| p.display().to_string()).unwrap_or_else(|| "the shipped policy".into())))?;
    Ok(policy)
}

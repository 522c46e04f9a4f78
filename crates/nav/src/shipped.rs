//! The shipped local-navigation policy, compiled in so a fresh clone needs
//! no other file (made by `slither train --config policies/local-nav.toml`).

use std::path::Path;

use slither_learn::checkpoint::Policy;

/// `policies/local-nav.safetensors`, as built into every binary.
pub const SHIPPED_POLICY: &[u8] = include_bytes!("../../../policies/local-nav.safetensors");

/// The policy in `path`, or the shipped one; checked against the task's sizes.
pub fn load_policy(path: Option<&Path>) -> crate::Result<Policy> {
    Ok(load_policy_with_source(path)?.0)
}

/// [`load_policy`], with what identifies it (path, SHA-256, kind, method).
pub fn load_policy_with_source(path: Option<&Path>) -> crate::Result<(Policy, crate::provenance::PolicySource)> {
    let owned;
    let bytes: &[u8] = match path {
        Some(p) => {
            owned = std::fs::read(p).map_err(|cause| crate::NavError::Io { path: p.display().to_string(), cause })?;
            &owned
        }
        None => SHIPPED_POLICY,
    };
    let name = path.map(|p| p.display().to_string()).unwrap_or_else(|| "the shipped policy".into());
    let policy = Policy::from_bytes(bytes, &name)?;
    // The header's layout, if it names one this build has, says how many
    // observations the policy takes; one it does not have is refused here.
    let layout =
        recorded_task(&policy).map_err(|e| crate::error::input!("{name}: {e}"))?.env().map(|env| env.observation).unwrap_or_default();
    policy.check_shape(layout.dim(), slither_gait::ACTION_DIM).map_err(|e| crate::error::input!("{name} ({layout} observations): {e}"))?;
    let source = crate::provenance::PolicySource::new(path, bytes, &policy);
    Ok((policy, source))
}

/// The navigator settings for `policy`: the defaults, with the local task
/// (robot, gait, frame, decision period, observation scaling) the policy was
/// trained on when its header records one, so a policy trained on a changed
/// robot or decision period does not silently run on the defaults.
pub fn nav_config_for(policy: &Policy) -> crate::Result<crate::NavConfig> {
    let mut cfg = crate::NavConfig::default();
    let record = recorded_task(policy).map_err(crate::NavError::Input)?;
    if let Some(local) = record.env() {
        cfg.local =
            local.clone().validated().map_err(|e| crate::error::input!("the policy's stored environment config is invalid: {e}"))?;
        // Training's domain randomisation and maze worlds are not part of
        // the task: every run and evaluation is on the nominal robot and
        // ground, in the world it is given.
        cfg.local.randomize = slither_task::DomainRandomization::default();
        cfg.local.maze = None;
    }
    Ok(cfg)
}

/// The training record in `policy`'s header, or why this build cannot read it.
fn recorded_task(policy: &Policy) -> Result<slither_task::RecordedTask, String> {
    slither_task::RecordedTask::of(&policy.header.extra).map_err(|e| {
        format!("the policy's header has an environment config this build cannot read ({e}); retrain or use a matching slither")
    })
}

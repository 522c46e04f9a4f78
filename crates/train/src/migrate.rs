//! Training configs of older versions, read through one migration, and the
//! settings a file may not give because another one would overwrite them.
//!
//! Version 1 (every file before 0.2.0; such a file says `version = 1`) had
//! serde's meaning: a section a file gave took its type's defaults for the
//! keys it left out, and a file without `[env]` meant the plain task. The
//! teacher's settings were flat `teacher_*` keys, `[rollout]` was once
//! `[loop]`, the method overwrote `agent.algo`, `rlpd` took TD3+BC's α from
//! `prior.bc_alpha`, `dagger-td3bc` fine-tuned with α 2.5 where `agent`
//! said 0, and `discrete_head` was on by default though only `bc` and
//! `dagger` used it. The migration writes all of that out explicitly in
//! version 2.
//!
//! In version 2 (0.2.0 to 2026-12-24) a key left out meant the recipe of
//! that time, which decided at 0.5 Hz
//! ([`TrainConfig::recipe_at_paper_rate`](crate::TrainConfig::recipe_at_paper_rate)).
//! The migration writes every key of it out, so such a file keeps its
//! meaning in version 3, where a key left out means the 5 Hz recipe shipped
//! since.

use serde::Serialize;
use slither_learn::{AgentConfig, LoopConfig};
use slither_task::{DomainRandomization, LocalNavConfig};
use toml::{Table, Value};

use crate::TrainConfig;
use crate::error::ConfigError;
use crate::method::Method;
use crate::sections::{PriorConfig, ScheduleConfig, TeacherConfig};

/// The config format this build writes; older ones read through
/// this module.
pub const CONFIG_VERSION: u32 = 3;

/// A file's table in the current version.
pub(crate) fn to_current(mut file: Table) -> Result<Table, ConfigError> {
    match file.remove("version") {
        None => Ok(file),
        Some(Value::Integer(v)) if v == CONFIG_VERSION as i64 => Ok(file),
        Some(Value::Integer(2)) => Ok(from_v2(file)),
        Some(Value::Integer(1)) => Ok(from_v2(from_v1(file)?)),
        Some(other) => Err(ConfigError(format!("version: this build reads versions 1 to {CONFIG_VERSION}, got {other}"))),
    }
}

/// Refuses a key whose value the method would not use.
pub(crate) fn refuse_overwritten(file: &Table) -> Result<(), ConfigError> {
    let method = file.get("method").and_then(Value::as_str).unwrap_or("rlpd");
    let teacher_steps = file.get("rollout").and_then(|r| r.get("teacher_steps")).and_then(Value::as_integer);
    let default = LoopConfig::default().teacher_steps as i64;
    match (method, teacher_steps) {
        ("bc", Some(n)) if n != default => {
            Err(ConfigError(format!("rollout.teacher_steps = {n} has no effect for method bc (its teacher acts throughout); drop it")))
        }
        ("rlpd", Some(n)) if n != default => Err(ConfigError(format!(
            "rollout.teacher_steps = {n} has no effect for method rlpd (its teacher acts for prior.teacher_acts decisions); set that instead"
        ))),
        _ => Ok(()),
    }
}

/// The recipe a version 2 file is laid over: the shipped recipe until
/// 2026-12-24, deciding at 0.5 Hz (`configs/decision-rate-0.5hz.toml`).
pub(crate) fn v2_recipe() -> TrainConfig {
    TrainConfig {
        version: CONFIG_VERSION,
        method: Method::Rlpd,
        seed: 1,
        // Each training episode draws its robot and ground (SPEC §8:
        // on in the shipped recipe; evaluations stay nominal).
        env: LocalNavConfig { randomize: DomainRandomization::shipped(), ..LocalNavConfig::default() },
        // Layer norm in the critics: without it the critic, fitted on
        // the teacher's few gaits, extrapolated to the actor's actions
        // and fine-tuning fell to 0.8–0.9 (with the Q-filter, to 0).
        // TD3+BC's α 2.5 (Fujimoto & Gu's) on the prior half of each batch.
        agent: AgentConfig { critic_layer_norm: true, bc_alpha: 2.5, ..AgentConfig::default() },
        // 2 learner updates per decision (4 was no better per decision);
        // the student explores with N(0, 0.1) while DAgger labels it.
        rollout: LoopConfig { updates_per_step: 2.0, student_noise: 0.1, ..LoopConfig::default() },
        // Bounded by decisions (reproducible): 6.8–7.4 min on this 2-core
        // VM; the wall budget only stops a machine more than about 4× slower.
        schedule: ScheduleConfig { max_minutes: 30.0, max_decisions: 40_000, eval_every: 2000, ..ScheduleConfig::default() },
        prior: PriorConfig::default(),
        teacher: TeacherConfig::default(),
        discrete_head: false,
    }
}

/// A version-2 file with every key written, so it keeps its meaning.
fn from_v2(file: Table) -> Table {
    let mut table = table_of(v2_recipe());
    slither_io::merge_toml(&mut table, &file);
    table
}

fn table_of(value: impl Serialize) -> Table {
    Table::try_from(value).expect("defaults serialise")
}

/// A version-1 file as version 2.
fn from_v1(mut file: Table) -> Result<Table, ConfigError> {
    let method = file.get("method").and_then(Value::as_str).unwrap_or("rlpd").to_string();
    if let Some(old) = file.remove("loop") {
        if file.contains_key("rollout") {
            return Err(ConfigError("give [rollout] or the older [loop], not both".into()));
        }
        file.insert("rollout".into(), old);
    }
    let prior_alpha = file.get_mut("prior").and_then(Value::as_table_mut).and_then(|p| p.remove("bc_alpha"));
    // A section given took its type's defaults; no [env] was the plain
    // task; no [agent] was the recipe's (layer-normed critics).
    let v1_agent = AgentConfig { critic_layer_norm: true, ..AgentConfig::default() };
    let sections: [(&str, Table, bool); 5] = [
        ("env", table_of(LocalNavConfig::default()), true),
        ("agent", table_of(if file.contains_key("agent") { AgentConfig::default() } else { v1_agent }), true),
        ("rollout", table_of(LoopConfig::default()), false),
        ("schedule", table_of(ScheduleConfig::default()), false),
        ("prior", table_of(PriorConfig::default()), false),
    ];
    for (key, mut section, always) in sections {
        match file.remove(key) {
            Some(Value::Table(given)) => slither_io::merge_toml(&mut section, &given),
            Some(other) => return Err(ConfigError(format!("{key} must be a table, got {other}"))),
            None if !always => continue,
            None => {}
        }
        file.insert(key.into(), Value::Table(section));
    }
    let agent = file.get_mut("agent").and_then(Value::as_table_mut).expect("agent was just written");
    if let Some(algo) = method.parse::<crate::method::Method>().ok().and_then(|m| m.algo()) {
        agent.insert("algo".into(), Value::try_from(algo).expect("algos serialise"));
    }
    let alpha = agent.get("bc_alpha").and_then(Value::as_float).unwrap_or(0.0);
    match method.as_str() {
        "rlpd" => {
            agent.insert("bc_alpha".into(), prior_alpha.unwrap_or(Value::Float(2.5)));
        }
        "dagger-td3bc" if alpha == 0.0 => {
            agent.insert("bc_alpha".into(), Value::Float(2.5));
        }
        _ => {}
    }
    if matches!(method.as_str(), "bc" | "rlpd")
        && let Some(Value::Table(rollout)) = file.get_mut("rollout")
    {
        rollout.remove("teacher_steps");
    }
    let teacher = teacher_v1(&mut file)?;
    file.insert("teacher".into(), Value::Table(teacher));
    let head = file.remove("discrete_head").unwrap_or(Value::Boolean(true));
    if matches!(method.as_str(), "bc" | "dagger") {
        file.insert("discrete_head".into(), head);
    }
    Ok(file)
}

/// The flat `teacher_*` keys as a `[teacher]` table, with version 1's
/// meaning of a key left out: both lag signs, SPEC §4's gait shape.
fn teacher_v1(file: &mut Table) -> Result<Table, ConfigError> {
    let mut teacher = Table::new();
    for (old, new) in [
        ("teacher_tie_m", "tie_m"),
        ("teacher_accepts_student", "accepts_student"),
        ("teacher_horizon", "horizon"),
        ("teacher_lag_signs", "lag_signs"),
        ("teacher_gaits", "gaits"),
    ] {
        if let Some(v) = file.remove(old) {
            teacher.insert(new.into(), v);
        }
    }
    teacher.entry("lag_signs").or_insert_with(|| Value::String("both".into()));
    let gait = |lag: Value| Value::Array(vec![Value::Float(1.0), Value::Float(0.5), lag.clone(), lag]);
    match (file.remove("teacher_lags_rad"), teacher.contains_key("gaits")) {
        (Some(_), true) => return Err(ConfigError("give teacher_gaits or the older teacher_lags_rad, not both".into())),
        (Some(Value::Array(lags)), false) => {
            teacher.insert("gaits".into(), Value::Array(lags.into_iter().map(gait).collect()));
        }
        (Some(other), false) => return Err(ConfigError(format!("teacher_lags_rad must be a list of angles, got {other}"))),
        (None, false) => {
            teacher.insert("gaits".into(), Value::Array(vec![gait(Value::Float(1.0))]));
        }
        (None, true) => {}
    }
    Ok(teacher)
}

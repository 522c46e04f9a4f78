//! The training recipe: one config struct, [`TrainConfig`], holds every
//! setting of `slither train`, each default beside its meaning.

use std::path::Path;

use serde::{Deserialize, Serialize};
use slither_learn::{AgentConfig, LoopConfig};
use slither_task::{LocalNavConfig, RewardWeights};

use crate::error::{ConfigError, TrainError};
use crate::method::Method;
use crate::migrate::CONFIG_VERSION;
use crate::sections::{PriorConfig, ScheduleConfig, TeacherConfig};

/// Everything `slither train` needs, loadable from TOML. A key a version 3
/// file (or one without `version`) leaves out takes its value in
/// [`TrainConfig::default`] (the shipped recipe), at any depth: an empty
/// file is the shipped recipe. Older versions migrate first.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// The file format (3; files marked `version = 1` or `2` are migrated).
    pub version: u32,
    /// Training method.
    pub method: Method,
    /// Seed of everything random.
    pub seed: u64,
    /// The task.
    pub env: LocalNavConfig,
    /// Networks and learner. `algo` must be the method's (DDPG for `ddpg`,
    /// TD3 for `td3`, `rlpd` and `dagger-td3bc`); `bc_alpha` is TD3+BC's α
    /// (on the prior rows for `rlpd`, on the labels for `dagger-td3bc`).
    pub agent: AgentConfig,
    /// Data collection. `teacher_steps` is DAgger's (`bc` always acts with
    /// the teacher, `rlpd` with it for `prior.teacher_acts` decisions).
    pub rollout: LoopConfig,
    /// Budget and evaluation.
    pub schedule: ScheduleConfig,
    /// `rlpd`: the teacher's prior data and warm start.
    pub prior: PriorConfig,
    /// The look-ahead teacher (imitation methods and `rlpd`'s prior phase).
    pub teacher: TeacherConfig,
    /// `bc` and `dagger` only: the policy scores the teacher's 12 gaits and
    /// holds the best (a discrete head), instead of regressing on the 7
    /// values — regression averages between equally good but distant gaits.
    pub discrete_head: bool,
}

impl Default for TrainConfig {
    fn default() -> Self {
        // The shipped recipe (docs/BENCHMARKS.md, "Learning"): the
        // 0.5 Hz recipe of version 2 files deciding at 5 Hz, everything
        // measured in time kept per simulated second and everything the
        // teacher does kept per label. The decision-rate ablation
        // (docs/BENCHMARKS.md, "Decision rate") found 1–5 Hz better than
        // 0.5 Hz on mazes, and the 5 Hz policy passed the suite's test for
        // a faster rate (docs/DECISIONS.md).
        let v2 = crate::migrate::v2_recipe();
        // Decisions of 0.2 s, episodes of 160 s as before.
        let env = LocalNavConfig {
            decision_s: 0.2,
            episode_decisions: 800,
            // Proximity and smoothness are paid per decision: a tenth each.
            reward: RewardWeights { proximity: 0.01, smoothness: 0.002, ..v2.env.reward },
            ..v2.env
        };
        TrainConfig {
            env,
            // 0.95 per 2 s simulated.
            agent: AgentConfig { gamma: 0.994_884, ..v2.agent },
            // 2 updates per 2 s simulated; the buffer holds the same
            // 80,000 s simulated as before.
            rollout: LoopConfig { updates_per_step: 0.2, buffer_size: 400_000, ..v2.rollout },
            // 80,000 s simulated, as before, evaluated every 4,000 s: 7–9
            // min on this 2-core VM; the wall budget only stops a machine
            // more than about 6× slower.
            schedule: ScheduleConfig { max_minutes: 60.0, max_decisions: 400_000, eval_every: 20_000, ..v2.schedule },
            // Each label looks 2 s ahead, as one 0.5 Hz decision did.
            teacher: TeacherConfig { horizon: 10, ..v2.teacher },
            ..v2
        }
    }
}

impl TrainConfig {
    /// The recipe shipped until 2026-12-24, deciding at the paper's 0.5 Hz
    /// (`configs/decision-rate-0.5hz.toml`; what a version 2 file's
    /// left-out keys mean).
    pub fn recipe_at_paper_rate() -> TrainConfig {
        crate::migrate::v2_recipe()
    }

    /// The config of a `slither train` run into `out`: the file at `path`
    /// (the defaults for `None`; a resumed run keeps `out/config.toml`
    /// unless given one), then `method`, `seed` and `minutes` where given.
    pub fn for_run(
        path: Option<&Path>,
        out: &Path,
        resume: bool,
        method: Option<Method>,
        seed: Option<u64>,
        minutes: Option<f64>,
    ) -> Result<TrainConfig, TrainError> {
        crate::state::check_resume(out, resume)?;
        let saved = out.join("config.toml");
        let path = if resume && path.is_none() && saved.exists() { Some(saved.as_path()) } else { path };
        let mut cfg = TrainConfig::load(path)?;
        if let Some(m) = method {
            cfg = cfg.with_method(m);
        }
        cfg.seed = seed.unwrap_or(cfg.seed);
        cfg.schedule.max_minutes = minutes.unwrap_or(cfg.schedule.max_minutes);
        cfg.validate()?;
        Ok(cfg)
    }

    /// The config with another method, and the learner that method trains
    /// with (`--algo` on the command line: the one place a method is chosen
    /// over a file's).
    pub fn with_method(mut self, method: Method) -> TrainConfig {
        self.method = method;
        if let Some(algo) = method.algo() {
            self.agent.algo = algo;
        }
        self
    }

    /// Reads a training config file (TOML), or the defaults for `None`.
    pub fn load(path: Option<&Path>) -> Result<TrainConfig, TrainError> {
        let Some(p) = path else { return Ok(TrainConfig::default()) };
        let path = || p.display().to_string();
        let text = std::fs::read_to_string(p).map_err(|cause| TrainError::ConfigRead { path: path(), cause })?;
        TrainConfig::from_toml(&text).map_err(|cause| TrainError::ConfigFile { path: path(), cause })
    }

    /// Parses TOML: an older version is migrated first; every key left out
    /// takes the default's value; unknown, contradicting and bad keys are
    /// refused by name.
    pub fn from_toml(text: &str) -> Result<TrainConfig, ConfigError> {
        let file: toml::Table = toml::from_str(text).map_err(|e| ConfigError(slither_io::toml_error(text, &e)))?;
        let file = crate::migrate::to_current(file)?;
        crate::migrate::refuse_overwritten(&file)?;
        let mut table = toml::Table::try_from(TrainConfig::default()).expect("the default config serialises");
        slither_io::merge_toml(&mut table, &file);
        let cfg: TrainConfig = table.try_into().map_err(|e: toml::de::Error| ConfigError(e.message().to_string()))?;
        cfg.validate()?;
        let env = cfg.env.validated().map_err(|e| ConfigError(format!("env: {e}")))?;
        Ok(TrainConfig { env, ..cfg })
    }

    /// The config as TOML, every key written (what a run records as its
    /// `config.toml`).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a training config serialises")
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |section: &str, e: String| ConfigError(format!("{section}: {e}"));
        if self.version != CONFIG_VERSION {
            return Err(bad("version", format!("this build reads versions 1 to {CONFIG_VERSION}, got {}", self.version)));
        }
        self.env.validate().map_err(|e| bad("env", e))?;
        self.agent.validate().map_err(|e| bad("agent", e))?;
        self.rollout.validate().map_err(|e| bad("rollout", e))?;
        if let Some(algo) = self.method.algo()
            && self.agent.algo != algo
        {
            return Err(bad(
                "agent",
                format!("algo {:?} contradicts method {}; the method trains with {algo:?}", self.agent.algo, self.method),
            ));
        }
        if self.discrete_head && !matches!(self.method, Method::Bc | Method::Dagger) {
            return Err(bad("discrete_head", format!("applies to methods bc and dagger only, not {}", self.method)));
        }
        if self.method == Method::DaggerTd3bc && self.agent.bc_alpha <= 0.0 {
            return Err(bad("agent", "bc_alpha must be > 0 for method dagger-td3bc (its fine-tuning is TD3+BC)".into()));
        }
        let s = &self.schedule;
        if !(s.max_minutes.is_finite() && s.max_minutes > 0.0) {
            return Err(bad("schedule", format!("max_minutes must be a finite number > 0, got {}", s.max_minutes)));
        }
        if !(s.eval_seconds.is_finite() && s.eval_seconds > 0.0) || s.eval_every == 0 || s.eval_episodes == 0 {
            return Err(bad("schedule", "eval_every, eval_episodes and eval_seconds must be > 0".into()));
        }
        if !s.stop_success.is_finite() {
            return Err(bad("schedule", "stop_success must be finite".into()));
        }
        self.teacher.validate()?;
        self.prior.validate(self.method)
    }
}

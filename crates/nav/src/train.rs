//! `slither train`: the local-navigation policy, by DDPG, TD3, behaviour
//! cloning / DAgger from the look-ahead teacher, or DAgger followed by
//! TD3+BC fine-tuning. One config struct holds every setting.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use slither_learn::checkpoint::Policy;
use slither_learn::{Agent, AgentConfig, Algo, Dagger, LoopConfig, OffPolicy, Progress, Replay};

use crate::local::{LocalNavConfig, LocalNavEnv, LookaheadTeacher, OBS_DIM, local_eval};

/// How the policy is trained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// DDPG, as in the paper.
    Ddpg,
    /// TD3.
    Td3,
    /// Behaviour cloning: the teacher acts and labels throughout.
    Bc,
    /// DAgger: the teacher labels, the student acts after `teacher_steps`.
    Dagger,
    /// DAgger for `dagger_decisions`, then TD3 with a BC term on the teacher's labels.
    DaggerTd3bc,
}

impl Method {
    /// Every method with its command-line name.
    pub const ALL: [(&'static str, Method); 5] = [
        ("ddpg", Method::Ddpg),
        ("td3", Method::Td3),
        ("bc", Method::Bc),
        ("dagger", Method::Dagger),
        ("dagger-td3bc", Method::DaggerTd3bc),
    ];
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Method, String> {
        Method::ALL.iter().find(|(n, _)| *n == s).map(|(_, m)| *m).ok_or_else(|| {
            let names: Vec<&str> = Method::ALL.iter().map(|(n, _)| *n).collect();
            format!("unknown method '{s}'; choose one of {}", names.join(", "))
        })
    }
}

/// Budget, evaluation and output cadence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScheduleConfig {
    /// Stop after this many minutes of wall time.
    pub max_minutes: f64,
    /// Stop after this many env decisions (all envs).
    pub max_decisions: u64,
    /// Stop once an evaluation reaches this success rate (> 1 never stops).
    pub stop_success: f64,
    /// Evaluate (and checkpoint) every this many decisions.
    pub eval_every: u64,
    /// Goals per evaluation (SPEC §4: 100).
    pub eval_episodes: usize,
    /// Seconds per evaluation goal (SPEC §4: 60).
    pub eval_seconds: f64,
    /// Seed of the evaluation goals (the same goals every time).
    pub eval_seed: u64,
    /// For `dagger-td3bc`: decisions of DAgger before fine-tuning.
    pub dagger_decisions: u64,
}

impl Default for ScheduleConfig {
    fn default() -> Self {
        ScheduleConfig {
            max_minutes: 60.0,
            max_decisions: 1_000_000,
            stop_success: 2.0,
            eval_every: 1000,
            eval_episodes: 100,
            eval_seconds: 60.0,
            eval_seed: 424_242,
            dagger_decisions: 8000,
        }
    }
}

/// Everything `slither train` needs, loadable from TOML.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainConfig {
    /// Training method.
    pub method: Method,
    /// Seed of everything random.
    pub seed: u64,
    /// The task.
    pub env: LocalNavConfig,
    /// Networks and learner.
    pub agent: AgentConfig,
    /// Data collection.
    #[serde(rename = "loop")]
    pub rollout: LoopConfig,
    /// Budget and evaluation.
    pub schedule: ScheduleConfig,
    /// Look-ahead teacher (imitation methods): candidates ending within this
    /// distance of the best are equally good, and the one nearest the
    /// student's action is the label, m.
    pub teacher_tie_m: f64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            method: Method::Dagger,
            seed: 1,
            env: LocalNavConfig::default(),
            agent: AgentConfig::default(),
            rollout: LoopConfig { updates_per_step: 8.0, ..LoopConfig::default() },
            schedule: ScheduleConfig::default(),
            teacher_tie_m: 0.2,
        }
    }
}

impl TrainConfig {
    /// Parses TOML, naming unknown or bad fields.
    pub fn from_toml(text: &str) -> anyhow::Result<TrainConfig> {
        let cfg: TrainConfig = toml::from_str(text).map_err(|e| anyhow::anyhow!("bad training config: {}", e.message()))?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Checks every field.
    pub fn validate(&self) -> anyhow::Result<()> {
        let bad = |section: &str, e: String| anyhow::anyhow!("bad training config: {section}: {e}");
        self.env.validate().map_err(|e| bad("env", e))?;
        self.agent.validate().map_err(|e| bad("agent", e))?;
        self.rollout.validate().map_err(|e| bad("loop", e))?;
        let s = &self.schedule;
        if !(s.max_minutes.is_finite() && s.max_minutes > 0.0) {
            return Err(bad("schedule", format!("max_minutes must be a finite number > 0, got {}", s.max_minutes)));
        }
        if !(s.eval_seconds.is_finite() && s.eval_seconds > 0.0) || s.eval_every == 0 || s.eval_episodes == 0 {
            return Err(bad("schedule", "eval_every, eval_episodes and eval_seconds must be > 0".into()));
        }
        if !(self.teacher_tie_m.is_finite() && self.teacher_tie_m >= 0.0) {
            return Err(bad("teacher_tie_m", format!("must be a finite number ≥ 0, got {}", self.teacher_tie_m)));
        }
        if !s.stop_success.is_finite() {
            return Err(bad("schedule", "stop_success must be finite".into()));
        }
        Ok(())
    }
}

/// One row of `metrics.csv`, written at every evaluation.
#[derive(Clone, Debug, Serialize)]
pub struct MetricsRow {
    /// Env decisions so far.
    pub env_steps: u64,
    /// Wall time since the start, s.
    pub wall_s: f64,
    /// Learner updates so far.
    pub updates: u64,
    /// Teacher labels so far.
    pub labels: u64,
    /// Training episodes finished so far.
    pub episodes: u64,
    /// Mean return of the training episodes finished since the last row.
    pub episode_return: f64,
    /// Goals reached per training episode since the last row.
    pub goals_per_episode: f64,
    /// Local-evaluation success rate (SPEC §4).
    pub success_rate: f64,
    /// Median time to reach an evaluation goal, s (NaN if none).
    pub median_time_s: f64,
    /// Mean learner loss since the last row.
    pub loss: f64,
    /// Simulator divergences caught so far.
    pub divergences: u64,
}

impl MetricsRow {
    /// CSV header.
    pub const HEADER: &'static str =
        "env_steps,wall_s,updates,labels,episodes,episode_return,goals_per_episode,success_rate,median_time_s,loss,divergences";

    /// CSV line.
    pub fn csv(&self) -> String {
        format!(
            "{},{:.2},{},{},{},{:.4},{:.4},{:.4},{:.3},{:.6},{}",
            self.env_steps,
            self.wall_s,
            self.updates,
            self.labels,
            self.episodes,
            self.episode_return,
            self.goals_per_episode,
            self.success_rate,
            self.median_time_s,
            self.loss,
            self.divergences
        )
    }
}

/// What a training run leaves behind.
#[derive(Clone, Debug)]
pub struct TrainOutcome {
    /// One row per evaluation.
    pub rows: Vec<MetricsRow>,
    /// Best evaluation success rate.
    pub best_success: f64,
    /// Where the best policy was written.
    pub policy_path: PathBuf,
}

/// The running tallies between evaluations.
#[derive(Default)]
struct Tally {
    returns: f64,
    goals: u64,
    episodes: u64,
    loss: f64,
    loss_n: u64,
}

impl Tally {
    fn add(&mut self, p: &Progress) {
        for e in &p.episodes {
            self.returns += e.ret as f64;
            self.goals += e.successes as u64;
            self.episodes += 1;
        }
        if p.loss.is_finite() {
            self.loss += p.loss as f64;
            self.loss_n += 1;
        }
    }
}

/// Either data-collection loop.
enum Phase {
    Imitation(Dagger<LocalNavEnv>),
    Rl(OffPolicy<LocalNavEnv>),
}

/// Trains per `cfg`, writing into `out`: `metrics.csv` (a row per
/// evaluation), `policy.safetensors` (+ `.json`: the best evaluation so far)
/// and `last.safetensors`. `on_eval` sees the rows after each evaluation
/// (for plots and progress lines).
pub fn train(cfg: &TrainConfig, out: &Path, mut on_eval: impl FnMut(&[MetricsRow])) -> anyhow::Result<TrainOutcome> {
    cfg.validate()?;
    std::fs::create_dir_all(out).map_err(|e| anyhow::anyhow!("cannot create output directory {}: {e}", out.display()))?;
    let mut agent_cfg = cfg.agent.clone();
    if cfg.method == Method::Ddpg {
        agent_cfg.algo = Algo::Ddpg;
    }
    if cfg.method == Method::Td3 || cfg.method == Method::DaggerTd3bc {
        agent_cfg.algo = Algo::Td3;
    }
    let mut agent = Agent::new(OBS_DIM, slither_gait::ACTION_DIM, agent_cfg, cfg.seed);
    let envs: Vec<LocalNavEnv> = (0..cfg.rollout.n_envs).map(|_| LocalNavEnv::new(cfg.env.clone())).collect::<anyhow::Result<_>>()?;
    let teacher = LookaheadTeacher { tie_m: cfg.teacher_tie_m, ..LookaheadTeacher::default() };
    let gamma = cfg.agent.gamma;
    let mut phase = match cfg.method {
        Method::Ddpg | Method::Td3 => Phase::Rl(OffPolicy::new(envs, cfg.rollout.clone(), gamma, cfg.seed, None)),
        Method::Bc | Method::Dagger | Method::DaggerTd3bc => {
            let mut rollout = cfg.rollout.clone();
            if cfg.method == Method::Bc {
                rollout.teacher_steps = u64::MAX;
            }
            Phase::Imitation(Dagger::new(envs, rollout, gamma, cfg.seed))
        }
    };
    let metrics_path = out.join("metrics.csv");
    let policy_path = out.join("policy.safetensors");
    let mut csv = format!("{}\n", MetricsRow::HEADER);
    let start = Instant::now();
    let (mut env_steps, mut updates, mut labels, mut episodes) = (0u64, 0u64, 0u64, 0u64);
    let mut next_eval = cfg.schedule.eval_every;
    let mut tally = Tally::default();
    let mut rows = Vec::new();
    let mut best = -1.0;
    let mut iteration = 0u64;
    loop {
        // Reseeded per iteration so a resumed run draws the same minibatches.
        agent.reseed(cfg.seed.wrapping_mul(0x2545_F491_4F6C_DD1D).wrapping_add(iteration));
        iteration += 1;
        let p = match &mut phase {
            Phase::Imitation(d) => d.iterate(&mut agent, &teacher),
            Phase::Rl(o) => o.iterate(&mut agent),
        };
        env_steps += p.env_steps;
        updates += p.updates;
        labels += p.labels;
        episodes += p.episodes.len() as u64;
        tally.add(&p);
        if let Phase::Imitation(d) = &mut phase
            && cfg.method == Method::DaggerTd3bc
            && env_steps >= cfg.schedule.dagger_decisions
        {
            // Fine-tune on the labelled data and new experience, keeping the BC term.
            let replay: Replay = std::mem::replace(&mut d.replay, Replay::new(1, 1, 1));
            let envs = std::mem::take(&mut d.envs.envs);
            let mut rollout = cfg.rollout.clone();
            rollout.warmup_steps = 0;
            phase = Phase::Rl(OffPolicy::new(envs, rollout, gamma, cfg.seed ^ 0xF1E7, Some(replay)));
            if agent.cfg.bc_alpha == 0.0 {
                agent.cfg.bc_alpha = 2.5;
            }
        }
        let wall_s = start.elapsed().as_secs_f64();
        let out_of_budget = wall_s >= cfg.schedule.max_minutes * 60.0 || env_steps >= cfg.schedule.max_decisions;
        if env_steps >= next_eval || out_of_budget {
            next_eval += cfg.schedule.eval_every;
            let policy = Policy::new(
                &agent.actor,
                &agent.normalizer,
                serde_json::json!({"method": cfg.method, "seed": cfg.seed, "env_steps": env_steps}),
            );
            let act = |obs: &[f32]| policy.act(obs);
            let eval = local_eval(&cfg.env, &act, cfg.schedule.eval_episodes, cfg.schedule.eval_seed, cfg.schedule.eval_seconds)?;
            let divergences = match &phase {
                Phase::Imitation(d) => d.envs.envs.iter().map(|e| e.divergences).sum(),
                Phase::Rl(o) => o.envs.envs.iter().map(|e| e.divergences).sum(),
            };
            let row = MetricsRow {
                env_steps,
                wall_s: start.elapsed().as_secs_f64(),
                updates,
                labels,
                episodes,
                episode_return: if tally.episodes > 0 { tally.returns / tally.episodes as f64 } else { f64::NAN },
                goals_per_episode: if tally.episodes > 0 { tally.goals as f64 / tally.episodes as f64 } else { f64::NAN },
                success_rate: eval.success_rate,
                median_time_s: eval.median_time_s.unwrap_or(f64::NAN),
                loss: if tally.loss_n > 0 { tally.loss / tally.loss_n as f64 } else { f64::NAN },
                divergences,
            };
            tally = Tally::default();
            csv.push_str(&row.csv());
            csv.push('\n');
            slither_learn::checkpoint::write_atomic(&metrics_path, csv.as_bytes())?;
            let provenance = serde_json::json!({
                "method": cfg.method, "seed": cfg.seed, "env_steps": env_steps, "wall_s": row.wall_s,
                "success_rate": row.success_rate, "config": cfg,
            });
            let policy = Policy::new(&agent.actor, &agent.normalizer, provenance);
            policy.save(&out.join("last.safetensors"))?;
            if row.success_rate > best {
                best = row.success_rate;
                policy.save(&policy_path)?;
            }
            let stop = row.success_rate >= cfg.schedule.stop_success;
            rows.push(row);
            on_eval(&rows);
            if stop || out_of_budget {
                break;
            }
        }
    }
    Ok(TrainOutcome { rows, best_success: best, policy_path })
}

//! `slither compare` (paper Fig. 22): RL over CPG parameters against RL in
//! joint space with the same wall-clock budget each. The joint-space agent
//! is TD3; the CPG agent is either the same TD3 (same hyper-parameters,
//! discount per unit of simulated time: the paper's same-algorithm
//! comparison) or the shipped recipe (`slither train`'s default).

use std::time::Instant;

use serde::Serialize;
use slither_learn::checkpoint::Policy;
use slither_learn::{Agent, AgentConfig, Algo, LoopConfig, OffPolicy};

use slither_task::{JointSpaceEnv, LocalNavConfig, LocalNavEnv, LocalTask, local_eval_in};

use crate::error::TrainError;

/// Settings of a comparison.
#[derive(Clone, Debug)]
pub struct CompareConfig {
    /// Training wall time per agent, minutes (evaluations not counted).
    pub budget_minutes: f64,
    /// Seed of both agents.
    pub seed: u64,
    /// Evaluations per agent over the budget.
    pub evaluations: usize,
    /// Goals per evaluation (SPEC §4 local evaluation).
    pub eval_episodes: usize,
    /// The task.
    pub env: LocalNavConfig,
    /// The learner both agents use.
    pub agent: AgentConfig,
    /// Data collection both agents use.
    pub rollout: LoopConfig,
    /// The CPG agent's recipe and the directory its training run writes
    /// to; None: the same TD3 as the joint-space agent. A recipe's budget
    /// includes its own evaluations (`slither train` times the whole run),
    /// a small handicap against the TD3 agents, whose evaluations are not
    /// counted.
    pub cpg_recipe: Option<(crate::config::TrainConfig, std::path::PathBuf)>,
}

impl Default for CompareConfig {
    fn default() -> Self {
        CompareConfig {
            budget_minutes: 30.0,
            seed: 1,
            evaluations: 20,
            eval_episodes: 50,
            env: LocalNavConfig::default(),
            agent: AgentConfig { algo: Algo::Td3, ..AgentConfig::default() },
            // Plain TD3 at one update per env step: the fastest TD3 setting
            // measured on the CPG task (docs/BENCHMARKS.md, method table).
            rollout: LoopConfig::default(),
            cpg_recipe: None,
        }
    }
}

/// One evaluation of one agent: a row of `compare.csv` (its fields are the
/// columns, through [`slither_io::csv`]).
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct CompareRow {
    /// "rl-cpg" or "joint-space".
    pub agent: String,
    /// Env steps so far (decisions of the CPG agent's task for rl-cpg, 20
    /// ms steps for joint-space).
    pub env_steps: u64,
    /// Learner updates so far.
    pub updates: u64,
    /// Training wall time so far, s.
    pub wall_s: f64,
    /// Local-evaluation success rate.
    pub success_rate: f64,
}

impl CompareRow {
    /// `compare.csv` of `rows` (wall time to 10 ms, success to 1e-4).
    pub fn csv(rows: &[CompareRow]) -> String {
        use slither_io::csv::round_to;
        let rounded: Vec<CompareRow> = rows
            .iter()
            .map(|r| CompareRow { wall_s: round_to(r.wall_s, 2), success_rate: round_to(r.success_rate, 4), ..r.clone() })
            .collect();
        slither_io::csv::write(&rounded)
    }

    /// Reads a `compare.csv` text.
    pub fn read_csv(text: &str) -> Result<Vec<CompareRow>, slither_io::csv::CsvError> {
        slither_io::csv::read(text, "compare")
    }

    /// Reads a `compare.csv` file.
    pub fn read(path: &std::path::Path) -> Result<Vec<CompareRow>, TrainError> {
        let text = std::fs::read_to_string(path).map_err(|cause| TrainError::Read { path: path.display().to_string(), cause })?;
        CompareRow::read_csv(&text).map_err(|cause| TrainError::Csv { path: path.display().to_string(), cause })
    }
}

/// `compare.json`: the run's settings and each agent's summary.
pub fn compare_json(cfg: &CompareConfig, summaries: &[AgentSummary]) -> serde_json::Value {
    let cpg_agent = match &cfg.cpg_recipe {
        None => "td3, as the joint-space agent",
        Some((recipe, _)) if *recipe == crate::TrainConfig::default() => "shipped recipe (rlpd, slither train's default)",
        Some((recipe, _)) if *recipe == crate::TrainConfig::recipe_at_paper_rate() => {
            "shipped recipe of 2026-12-24 (rlpd at 0.5 Hz, configs/decision-rate-0.5hz.toml)"
        }
        Some(_) => "rlpd, a recipe of its own",
    };
    serde_json::json!({"budget_minutes": cfg.budget_minutes, "seed": cfg.seed, "algorithm": "td3", "n_step": cfg.rollout.n_step,
        "cpg_agent": cpg_agent, "agents": summaries})
}

impl AgentSummary {
    /// One line for people: steps, updates, time, when it reached 50 % and 90 %, final success.
    pub fn text(&self) -> String {
        let minutes = |v: &serde_json::Value| v.as_f64().map(|s| format!("{:.1} min", s / 60.0)).unwrap_or_else(|| "not reached".into());
        format!(
            "{}: {} env steps, {} updates, {:.1} min; 50 % at {}, 90 % at {}; final success {:.2}",
            self.agent,
            self.env_steps,
            self.updates,
            self.wall_time_s / 60.0,
            minutes(&self.time_to_50),
            minutes(&self.time_to_90),
            self.final_success
        )
    }
}

impl CompareConfig {
    /// Checks every setting, naming the first bad one.
    pub fn validate(&self) -> Result<(), TrainError> {
        let bad = |section: &str, e: String| TrainError::Compare(format!("{section}: {e}"));
        self.env.validate().map_err(|e| bad("env", e))?;
        self.agent.validate().map_err(|e| bad("agent", e))?;
        self.rollout.validate().map_err(|e| bad("rollout", e))?;
        if !(self.budget_minutes.is_finite() && self.budget_minutes > 0.0) {
            return Err(TrainError::Compare(format!(
                "the training budget must be a finite number of minutes > 0, got {}",
                self.budget_minutes
            )));
        }
        if self.evaluations == 0 || self.eval_episodes == 0 {
            return Err(TrainError::Compare("evaluations and eval_episodes must be ≥ 1".into()));
        }
        Ok(())
    }
}

/// Summary of one agent's run.
#[derive(Clone, Debug, Serialize)]
pub struct AgentSummary {
    /// Which agent.
    pub agent: &'static str,
    /// Env steps taken.
    pub env_steps: u64,
    /// Updates done.
    pub updates: u64,
    /// Training wall time, s.
    pub wall_time_s: f64,
    /// Wall time to the first evaluation at ≥ 50 % success, s, or "not reached".
    pub time_to_50: serde_json::Value,
    /// Wall time to the first evaluation at ≥ 90 % success, s, or "not reached".
    pub time_to_90: serde_json::Value,
    /// Last evaluation's success rate.
    pub final_success: f64,
}

fn summarise(agent: &'static str, rows: &[CompareRow]) -> AgentSummary {
    let first = |level: f64| {
        rows.iter()
            .find(|r| r.success_rate >= level)
            .map(|r| serde_json::json!(r.wall_s))
            .unwrap_or_else(|| serde_json::json!("not reached"))
    };
    let last = rows.last();
    AgentSummary {
        agent,
        env_steps: last.map(|r| r.env_steps).unwrap_or(0),
        updates: last.map(|r| r.updates).unwrap_or(0),
        wall_time_s: last.map(|r| r.wall_s).unwrap_or(0.0),
        time_to_50: first(0.5),
        time_to_90: first(0.9),
        final_success: last.map(|r| r.success_rate).unwrap_or(0.0),
    }
}

/// Trains one agent on copies of `template` for the budget.
fn run_agent<E: LocalTask + 'static>(
    name: &'static str,
    template: E,
    gamma: f32,
    cfg: &CompareConfig,
    on_row: &mut dyn FnMut(&CompareRow),
) -> Result<Vec<CompareRow>, TrainError> {
    let agent_cfg = AgentConfig { gamma, ..cfg.agent.clone() };
    let mut agent = Agent::new(template.obs_dim(), template.act_dim(), agent_cfg, cfg.seed)?;
    let envs = vec![template.clone(); cfg.rollout.n_envs];
    let mut lp = OffPolicy::new(envs, cfg.rollout.clone(), gamma, cfg.seed, None);
    let budget_s = cfg.budget_minutes * 60.0;
    let every_s = budget_s / cfg.evaluations.max(1) as f64;
    let (mut trained_s, mut next_eval, mut updates) = (0.0, every_s, 0u64);
    let mut rows = Vec::new();
    loop {
        let t = Instant::now();
        updates += lp.iterate(&mut agent).updates;
        trained_s += t.elapsed().as_secs_f64();
        if trained_s >= next_eval || trained_s >= budget_s {
            next_eval += every_s;
            let policy = Policy::new(&agent.actor, &agent.normalizer, serde_json::Value::Null);
            let act = |obs: &[f32]| policy.act(obs);
            let eval = local_eval_in(&template, &act, cfg.eval_episodes, 424_242, 60.0);
            let row =
                CompareRow { agent: name.into(), env_steps: lp.env_steps, updates, wall_s: trained_s, success_rate: eval.success_rate };
            on_row(&row);
            rows.push(row);
            if trained_s >= budget_s {
                break;
            }
        }
    }
    Ok(rows)
}

/// Trains the CPG agent with `recipe` for the budget, evaluating as `cfg` says.
fn run_recipe(
    recipe: &crate::config::TrainConfig,
    dir: &std::path::Path,
    cfg: &CompareConfig,
    on_row: &mut dyn FnMut(&CompareRow),
) -> Result<Vec<CompareRow>, TrainError> {
    let mut recipe = recipe.clone();
    recipe.seed = cfg.seed;
    recipe.env = cfg.env.clone();
    let s = &mut recipe.schedule;
    (s.max_minutes, s.max_decisions, s.eval_episodes, s.eval_seed) = (cfg.budget_minutes, u64::MAX, cfg.eval_episodes, 424_242);
    let as_row = |m: &crate::metrics::MetricsRow| CompareRow {
        agent: "rl-cpg".into(),
        env_steps: m.env_steps,
        updates: m.updates,
        wall_s: m.wall_s,
        success_rate: m.success_rate,
    };
    let outcome = crate::run::train(&recipe, dir, false, |rows| {
        if let Some(last) = rows.last() {
            on_row(&as_row(last));
        }
    })?;
    Ok(outcome.rows.iter().map(as_row).collect())
}

/// Runs both agents; returns every evaluation and a summary of each.
pub fn compare(cfg: &CompareConfig, mut on_row: impl FnMut(&CompareRow)) -> Result<(Vec<CompareRow>, Vec<AgentSummary>), TrainError> {
    cfg.validate()?;
    let cpg = LocalNavEnv::new(cfg.env.clone())?;
    let joint = JointSpaceEnv::new(cfg.env.clone())?;
    // The same discount per second of simulated time for both.
    let per_step = (joint.control_s / cfg.env.decision_s) as f32;
    let joint_gamma = cfg.agent.gamma.powf(per_step);
    let mut rows = match &cfg.cpg_recipe {
        None => run_agent("rl-cpg", cpg, cfg.agent.gamma, cfg, &mut on_row)?,
        Some((recipe, dir)) => run_recipe(recipe, dir, cfg, &mut on_row)?,
    };
    rows.extend(run_agent("joint-space", joint, joint_gamma, cfg, &mut on_row)?);
    let summaries = vec![
        summarise("rl-cpg", &rows.iter().filter(|r| r.agent == "rl-cpg").cloned().collect::<Vec<_>>()),
        summarise("joint-space", &rows.iter().filter(|r| r.agent == "joint-space").cloned().collect::<Vec<_>>()),
    ];
    Ok((rows, summaries))
}

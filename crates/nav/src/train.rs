//! `slither train`: the local-navigation policy, by DDPG, TD3, behaviour
//! cloning / DAgger from the look-ahead teacher, or DAgger followed by
//! TD3+BC fine-tuning. One config struct holds every setting.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use slither_learn::checkpoint::Policy;
use slither_learn::{Agent, AgentConfig, Algo, Dagger, LoopConfig, OffPolicy, Progress, Replay};

use crate::local::{DomainRandomization, LagSigns, LocalNavConfig, LocalNavEnv, LookaheadTeacher, OBS_DIM, TeacherGait, local_eval};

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
    /// TD3 with prior data (RLPD-style, the shipped recipe): the teacher
    /// drives `prior.decisions` decisions whose transitions become prior
    /// data, the actor is behaviour-cloned on them meanwhile and the critics
    /// learn its value; then TD3 maximises the reward with every minibatch
    /// drawn half from the prior data and half from its own experience.
    Rlpd,
}

impl Method {
    /// Every method with its command-line name.
    pub const ALL: [(&'static str, Method); 6] = [
        ("ddpg", Method::Ddpg),
        ("td3", Method::Td3),
        ("bc", Method::Bc),
        ("dagger", Method::Dagger),
        ("dagger-td3bc", Method::DaggerTd3bc),
        ("rlpd", Method::Rlpd),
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
            max_minutes: 15.0,
            max_decisions: 1_000_000,
            stop_success: 2.0,
            eval_every: 500,
            eval_episodes: 100,
            eval_seconds: 60.0,
            eval_seed: 424_242,
            dagger_decisions: 8000,
        }
    }
}

/// The teacher's share in `rlpd`: prior data and the warm start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PriorConfig {
    /// Decisions (all envs) of the prior phase; their transitions, each
    /// with the teacher's label, are the prior data. Each costs one label.
    pub decisions: u64,
    /// Of those, the first this many are driven by the teacher; in the rest
    /// the student acts (DAgger), so the prior data also covers the states
    /// and actions of the cloned actor that RL starts from.
    pub teacher_acts: u64,
    /// Behaviour-cloning updates of the actor per prior decision (the warm start).
    pub bc_updates_per_decision: f32,
    /// Critic-only updates on the prior data before the actor starts to
    /// follow the critic, so it follows a critic that already knows the
    /// cloned gait's value instead of a random one.
    pub critic_warmup_updates: u64,
    /// Fraction of every RL minibatch drawn from the prior data (RLPD: 0.5).
    pub fraction: f32,
    /// TD3+BC's α on the prior rows of each minibatch (the teacher's labels);
    /// 0 = pure RL on the mixed data.
    pub bc_alpha: f32,
}

impl Default for PriorConfig {
    fn default() -> Self {
        PriorConfig {
            decisions: 2000,
            teacher_acts: 500,
            bc_updates_per_decision: 8.0,
            critic_warmup_updates: 2000,
            fraction: 0.5,
            bc_alpha: 2.5,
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
    /// The task. A file without `[env]` means the plain task, randomising
    /// nothing (what every config before the shipped recipe randomised
    /// meant); only `TrainConfig::default()`, `slither train` without a
    /// config, is the shipped recipe's randomised one.
    #[serde(default)]
    pub env: LocalNavConfig,
    /// Networks and learner.
    pub agent: AgentConfig,
    /// Data collection (TOML `[rollout]`; `[loop]`, its name until session 5, still reads).
    #[serde(alias = "loop")]
    pub rollout: LoopConfig,
    /// Budget and evaluation.
    pub schedule: ScheduleConfig,
    /// `rlpd`: the teacher's prior data and warm start.
    pub prior: PriorConfig,
    /// Look-ahead teacher (imitation methods): candidates ending within this
    /// distance of the best are equally good, and the one nearest the
    /// student's action is the label, m.
    pub teacher_tie_m: f64,
    /// Look-ahead teacher: also try the student's action and keep it as the
    /// label when it is within `teacher_tie_m` of the best candidate.
    pub teacher_accepts_student: bool,
    /// Look-ahead teacher: decisions each candidate is held for.
    pub teacher_horizon: u32,
    /// Look-ahead teacher of a continuous actor: the signs of phase lag its
    /// gaits take (see [`LagSigns`]). A file without the key means `both`,
    /// what every run before the key trained with; the shipped recipe uses
    /// `positive`. A discrete head always scores SPEC §4's 12 gaits.
    #[serde(default)]
    pub teacher_lag_signs: LagSigns,
    /// Look-ahead teacher of a continuous actor: the shapes of its gaits,
    /// each `[R_yaw, R_pitch, θ_yaw, θ_pitch]` (rad; see [`TeacherGait`]).
    /// Default: SPEC §4's `[1.0, 0.5, 1.0, 1.0]`.
    #[serde(default = "spec_gaits")]
    pub teacher_gaits: Vec<TeacherGait>,
    /// Read only (configs before `teacher_gaits`): lag magnitudes, each the
    /// gait `[1.0, 0.5, lag, lag]`; [`TrainConfig::from_toml`] turns them
    /// into `teacher_gaits`.
    #[serde(default, skip_serializing)]
    pub teacher_lags_rad: Option<Vec<f64>>,
    /// Imitation methods: the policy scores the teacher's 12 gaits and holds
    /// the best (a discrete head), instead of regressing on the 7 values —
    /// regression averages between equally good but distant gaits.
    pub discrete_head: bool,
}

impl Default for TrainConfig {
    fn default() -> Self {
        // The shipped recipe (docs/BENCHMARKS.md, "RL-CPG with prior data").
        TrainConfig {
            method: Method::Rlpd,
            seed: 1,
            // Each training episode draws its robot and ground (SPEC §8:
            // on in the shipped recipe; evaluations stay nominal).
            env: LocalNavConfig { randomize: DomainRandomization::shipped(), ..LocalNavConfig::default() },
            // Layer norm in the critics: without it the critic, fitted on
            // the teacher's few gaits, extrapolated to the actor's actions
            // and fine-tuning fell to 0.8–0.9 (with the Q-filter, to 0).
            agent: AgentConfig { critic_layer_norm: true, ..AgentConfig::default() },
            // 2 learner updates per decision (4 was no better per decision);
            // the student explores with N(0, 0.1) while DAgger labels it.
            rollout: LoopConfig { updates_per_step: 2.0, student_noise: 0.1, ..LoopConfig::default() },
            // Bounded by decisions (reproducible): 11 min on this 2-core VM; the
            // wall budget only stops a machine more than about 2× slower.
            schedule: ScheduleConfig { max_minutes: 30.0, max_decisions: 40_000, eval_every: 2000, ..ScheduleConfig::default() },
            prior: PriorConfig::default(),
            teacher_tie_m: 0.2,
            teacher_accepts_student: false,
            teacher_horizon: 1,
            teacher_lag_signs: LagSigns::Positive,
            // Two fast shapes with the pitch lag half the yaw lag: 0.97 and
            // 1.04 m/s on flat ground against SPEC §4's gait's 0.64, and
            // the first keeps 0.69 m/s on rough:0.05 (the SPEC gait 0.25),
            // the second climbs 10° slopes (docs/BENCHMARKS.md, "Terrain").
            teacher_gaits: vec![TeacherGait::from([1.5, 0.5, 1.0, 0.5]), TeacherGait::from([1.5, 0.25, 1.0, 0.5])],
            teacher_lags_rad: None,
            discrete_head: true,
        }
    }
}

/// SPEC §4's teacher gait.
fn spec_gaits() -> Vec<TeacherGait> {
    vec![TeacherGait::SPEC]
}

impl TrainConfig {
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
    ) -> anyhow::Result<TrainConfig> {
        let saved = out.join("config.toml");
        let path = if resume && path.is_none() && saved.exists() { Some(saved.as_path()) } else { path };
        let mut cfg = TrainConfig::load(path)?;
        cfg.method = method.unwrap_or(cfg.method);
        cfg.seed = seed.unwrap_or(cfg.seed);
        cfg.schedule.max_minutes = minutes.unwrap_or(cfg.schedule.max_minutes);
        cfg.validate()?;
        Ok(cfg)
    }

    /// Reads a training config file (TOML), or the defaults for `None`.
    pub fn load(path: Option<&Path>) -> anyhow::Result<TrainConfig> {
        let Some(p) = path else { return Ok(TrainConfig::default()) };
        let text = std::fs::read_to_string(p).map_err(|e| anyhow::anyhow!("cannot read config {}: {e}", p.display()))?;
        TrainConfig::from_toml(&text).map_err(|e| anyhow::anyhow!("{}: {e:#}", p.display()))
    }

    /// Parses TOML, naming unknown or bad fields.
    pub fn from_toml(text: &str) -> anyhow::Result<TrainConfig> {
        let mut cfg: TrainConfig =
            toml::from_str(text).map_err(|e| anyhow::anyhow!("bad training config: {}", crate::params::toml_error(text, &e)))?;
        if let Some(lags) = cfg.teacher_lags_rad.take() {
            if cfg.teacher_gaits != spec_gaits() {
                anyhow::bail!("bad training config: give teacher_gaits or the older teacher_lags_rad, not both");
            }
            cfg.teacher_gaits = lags.into_iter().map(TeacherGait::equal_lags).collect();
        }
        cfg.validate()?;
        cfg.env = cfg.env.validated().map_err(|e| anyhow::anyhow!("bad training config: env: {e}"))?;
        Ok(cfg)
    }

    /// Checks every field.
    pub fn validate(&self) -> anyhow::Result<()> {
        let bad = |section: &str, e: String| anyhow::anyhow!("bad training config: {section}: {e}");
        self.env.validate().map_err(|e| bad("env", e))?;
        self.agent.validate().map_err(|e| bad("agent", e))?;
        self.rollout.validate().map_err(|e| bad("rollout", e))?;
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
        if self.teacher_horizon == 0 || self.teacher_horizon > 10 {
            return Err(bad("teacher_horizon", format!("must be in 1..=10, got {}", self.teacher_horizon)));
        }
        if self.teacher_gaits.is_empty() {
            return Err(bad("teacher_gaits", "needs at least one gait".into()));
        }
        for gait in &self.teacher_gaits {
            gait.validate().map_err(|e| bad("teacher_gaits", e))?;
        }
        if !s.stop_success.is_finite() {
            return Err(bad("schedule", "stop_success must be finite".into()));
        }
        let p = &self.prior;
        if !(p.fraction.is_finite() && (0.0..=1.0).contains(&p.fraction)) {
            return Err(bad("prior", format!("fraction must be in [0, 1], got {}", p.fraction)));
        }
        if !(p.bc_alpha.is_finite() && p.bc_alpha >= 0.0) {
            return Err(bad("prior", format!("bc_alpha must be a finite number ≥ 0, got {}", p.bc_alpha)));
        }
        if !(p.bc_updates_per_decision.is_finite() && p.bc_updates_per_decision >= 0.0) {
            return Err(bad("prior", format!("bc_updates_per_decision must be a finite number ≥ 0, got {}", p.bc_updates_per_decision)));
        }
        if self.method == Method::Rlpd && p.decisions == 0 {
            return Err(bad("prior", "decisions must be ≥ 1 for method rlpd (use td3 for no prior data)".into()));
        }
        Ok(())
    }
}

/// One row of `metrics.csv`, written at every evaluation; its fields are
/// the file's columns (through [`slither_learn::csv`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// Reads a `metrics.csv` text (columns by name, so files of every
    /// earlier session read).
    pub fn read_csv(text: &str) -> Result<Vec<MetricsRow>, slither_learn::csv::CsvError> {
        slither_learn::csv::read(text, "metrics")
    }

    /// The metrics of a run: `RUN/metrics.csv` for a training directory,
    /// the `NAME-metrics.csv` committed beside a policy file
    /// (`policies/local-nav.safetensors` → `policies/local-nav-metrics.csv`),
    /// or a CSV file itself.
    pub fn read_run(run: &Path) -> anyhow::Result<Vec<MetricsRow>> {
        let path = match run.extension().and_then(|e| e.to_str()) {
            Some("csv") => run.to_path_buf(),
            Some("safetensors") => {
                let stem = run.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                run.with_file_name(format!("{stem}-metrics.csv"))
            }
            _ => run.join("metrics.csv"),
        };
        let text = std::fs::read_to_string(&path).map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?;
        MetricsRow::read_csv(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
    }

    /// A `slither curves` argument: a run (named by its last path
    /// component) or `NAME=RUN1,RUN2,…`, several seeds of one recipe.
    pub fn read_named_runs(arg: &str) -> anyhow::Result<(String, Vec<Vec<MetricsRow>>)> {
        let (name, runs): (String, Vec<&str>) = match arg.split_once('=') {
            Some((name, runs)) => (name.to_string(), runs.split(',').collect()),
            None => (Path::new(arg).file_name().map_or_else(|| arg.to_string(), |n| n.to_string_lossy().into_owned()), vec![arg]),
        };
        Ok((name, runs.iter().map(|r| MetricsRow::read_run(Path::new(r))).collect::<anyhow::Result<_>>()?))
    }

    /// One line for people: decisions, minutes, local success, return, loss.
    pub fn progress_line(&self) -> String {
        format!(
            "{} decisions, {:.1} min: local success {:.2} (median {:.1} s), return {:.1}, loss {:.4}",
            self.env_steps,
            self.wall_s / 60.0,
            self.success_rate,
            self.median_time_s,
            self.episode_return,
            self.loss
        )
    }

    /// Several seeds of one recipe as one curve: at each evaluation (seeds
    /// evaluate at the same decisions, so their k-th rows line up; the
    /// shortest run sets the length), x is the median of `x` over the seeds
    /// and the success rate's median, minimum and maximum. Returns the
    /// median line and the (x, min, max) band.
    #[allow(clippy::type_complexity)]
    pub fn seed_band(seeds: &[Vec<MetricsRow>], x: impl Fn(&MetricsRow) -> f64) -> (Vec<(f64, f64)>, Vec<(f64, f64, f64)>) {
        let n = seeds.iter().map(|s| s.len()).min().unwrap_or(0);
        let median = |mut v: Vec<f64>| -> f64 {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        (0..n)
            .map(|k| {
                let ys: Vec<f64> = seeds.iter().map(|s| s[k].success_rate).collect();
                let xm = median(seeds.iter().map(|s| x(&s[k])).collect());
                let (lo, hi) = ys.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
                ((xm, median(ys)), (xm, lo, hi))
            })
            .unzip()
    }

    /// The row with each float at the precision the log keeps (wall time
    /// to 10 ms, rates and returns to 1e-4, times to 1 ms, the loss to 1e-6).
    fn rounded(self) -> MetricsRow {
        let r = slither_learn::csv::round_to;
        MetricsRow {
            wall_s: r(self.wall_s, 2),
            episode_return: r(self.episode_return, 4),
            goals_per_episode: r(self.goals_per_episode, 4),
            success_rate: r(self.success_rate, 4),
            median_time_s: r(self.median_time_s, 3),
            loss: r(self.loss, 6),
            ..self
        }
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
    /// The metrics row of an evaluation: the counters, this tally's
    /// episodes since the last row, and the evaluation.
    fn row(&self, c: &Counters, wall_s: f64, eval: &crate::local::LocalEval, divergences: u64) -> MetricsRow {
        let per_episode = |v: f64| if self.episodes > 0 { v / self.episodes as f64 } else { f64::NAN };
        MetricsRow {
            env_steps: c.env_steps,
            wall_s,
            updates: c.updates,
            labels: c.labels,
            episodes: c.episodes,
            episode_return: per_episode(self.returns),
            goals_per_episode: per_episode(self.goals as f64),
            success_rate: eval.success_rate,
            median_time_s: eval.median_time_s.unwrap_or(f64::NAN),
            loss: if self.loss_n > 0 { self.loss / self.loss_n as f64 } else { f64::NAN },
            divergences,
        }
        .rounded()
    }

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
// One value per training run: the size difference does not matter.
#[allow(clippy::large_enum_variant)]
enum Phase {
    Imitation(Dagger<LocalNavEnv>),
    Rl(OffPolicy<LocalNavEnv>),
}

impl Phase {
    fn replay(&mut self) -> &mut Replay {
        match self {
            Phase::Imitation(d) => &mut d.replay,
            Phase::Rl(o) => &mut o.replay,
        }
    }

    fn divergences(&self) -> u64 {
        match self {
            Phase::Imitation(d) => d.envs.envs.iter().map(|e| e.divergences).sum(),
            Phase::Rl(o) => o.envs.envs.iter().map(|e| e.divergences).sum(),
        }
    }
}

/// Counters saved with a resumable checkpoint (`state.safetensors`).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Counters {
    format: String,
    env_steps: u64,
    updates: u64,
    labels: u64,
    episodes: u64,
    iteration: u64,
    next_eval: u64,
    best: f64,
    /// The best evaluation's median time to a goal, s (none before a goal
    /// is reached, and in checkpoints from before the tie-break).
    #[serde(default)]
    best_median_s: Option<f64>,
    /// Whether the best policy so far is one RL has trained.
    #[serde(default)]
    best_trained_by_rl: bool,
    wall_s: f64,
    fine_tuning: bool,
    divergences: u64,
}

const STATE_FORMAT: &str = "slither-train-state-1";

/// Everything method-specific, in one place: adding a method means a
/// variant of [`Method`] and its arms here.
impl Method {
    /// Decisions of imitation before RL trains the actor: RLPD's prior
    /// phase, DAgger+TD3BC's DAgger phase; 0 for the RL methods and for
    /// those that only imitate (every policy of theirs is eligible as best).
    fn imitation_decisions(self, cfg: &TrainConfig) -> u64 {
        match self {
            Method::Rlpd => cfg.prior.decisions,
            Method::DaggerTd3bc => cfg.schedule.dagger_decisions,
            _ => 0,
        }
    }

    /// The learner: DDPG or TD3 for the RL methods (RLPD with its BC weight
    /// on the prior half), the configured one for the imitation methods.
    fn agent_config(self, cfg: &TrainConfig) -> AgentConfig {
        let mut agent = cfg.agent.clone();
        match self {
            Method::Ddpg => agent.algo = Algo::Ddpg,
            Method::Td3 | Method::DaggerTd3bc => agent.algo = Algo::Td3,
            Method::Rlpd => {
                agent.algo = Algo::Td3;
                agent.bc_alpha = cfg.prior.bc_alpha;
            }
            Method::Bc | Method::Dagger => {}
        }
        agent
    }

    /// Whether the policy scores the teacher's gaits instead of setting the
    /// 7 values (imitation with `discrete_head`).
    fn uses_head(self, cfg: &TrainConfig) -> bool {
        cfg.discrete_head && matches!(self, Method::Bc | Method::Dagger)
    }

    /// The phase a run starts in, or resumes into (`saved`: what the
    /// checkpoint held).
    fn first_phase(self, setup: &Setup, c: &Counters, saved: &mut Saved, agent: &mut Agent, seed: u64) -> anyhow::Result<Phase> {
        let cfg = setup.cfg;
        let fresh = || Replay::new(OBS_DIM, setup.act_dim, cfg.rollout.buffer_size);
        Ok(match self {
            Method::Ddpg | Method::Td3 => {
                let mut o = OffPolicy::new(setup.envs()?, cfg.rollout.clone(), cfg.agent.gamma, seed, saved.replay.take());
                o.env_steps = c.env_steps;
                Phase::Rl(o)
            }
            Method::DaggerTd3bc if c.fine_tuning => setup.fine_tune(setup.envs()?, saved.replay.take().unwrap_or_else(fresh), agent, seed),
            Method::Rlpd if c.fine_tuning => {
                let prior = saved.prior.take().ok_or_else(|| anyhow::anyhow!("cannot resume: the training state lacks the prior data"))?;
                let mut o = setup.with_prior(setup.envs()?, Some(saved.replay.take().unwrap_or_else(fresh)), prior, seed);
                o.env_steps = c.env_steps;
                Phase::Rl(o)
            }
            Method::Bc | Method::Dagger | Method::DaggerTd3bc | Method::Rlpd => {
                let mut rollout = cfg.rollout.clone();
                if self == Method::Bc {
                    rollout.teacher_steps = u64::MAX;
                }
                if self == Method::Rlpd {
                    rollout.teacher_steps = cfg.prior.teacher_acts;
                    rollout.updates_per_step = cfg.prior.bc_updates_per_decision;
                }
                let mut d = Dagger::new(setup.envs()?, rollout, cfg.agent.gamma, seed);
                d.labels = c.labels;
                if let Some(r) = saved.replay.take() {
                    d.replay = r;
                }
                Phase::Imitation(d)
            }
        })
    }

    /// The phase that follows `phase` once its budget is spent, if any:
    /// DAgger → TD3+BC fine-tuning on the labels, and RLPD's prior phase →
    /// critic warm-up on the prior data, then TD3 with it in every batch.
    fn next_phase(self, setup: &Setup, c: &mut Counters, phase: &mut Phase, agent: &mut Agent) -> Option<Phase> {
        let cfg = setup.cfg;
        let Phase::Imitation(d) = phase else { return None };
        let data = |d: &mut Dagger<LocalNavEnv>| (std::mem::replace(&mut d.replay, Replay::new(1, 1, 1)), std::mem::take(&mut d.envs.envs));
        match self {
            Method::DaggerTd3bc if c.env_steps >= cfg.schedule.dagger_decisions => {
                let (replay, envs) = data(d);
                c.fine_tuning = true;
                Some(setup.fine_tune(envs, replay, agent, cfg.seed))
            }
            Method::Rlpd if c.env_steps >= cfg.prior.decisions => {
                // The teacher's decisions become prior data; the critics first
                // learn the cloned actor's value on them, then RL takes over.
                let (prior, envs) = data(d);
                for _ in 0..cfg.prior.critic_warmup_updates {
                    agent.update_from(&prior, None, false);
                }
                c.updates += cfg.prior.critic_warmup_updates;
                c.fine_tuning = true;
                Some(Phase::Rl(setup.with_prior(envs, None, prior, cfg.seed)))
            }
            _ => None,
        }
    }
}

/// A run's fixed setup: the config, the discrete head (if any) and the
/// builders every method shares.
struct Setup<'a> {
    cfg: &'a TrainConfig,
    head: Option<Vec<[f32; slither_gait::ACTION_DIM]>>,
    act_dim: usize,
}

impl Setup<'_> {
    fn new(cfg: &TrainConfig) -> Setup<'_> {
        let head = cfg.method.uses_head(cfg).then(|| LookaheadTeacher::default().candidates);
        let act_dim = head.as_ref().map(|h| h.len()).unwrap_or(slither_gait::ACTION_DIM);
        Setup { cfg, head, act_dim }
    }

    /// `rollout.n_envs` fresh envs of the task.
    fn envs(&self) -> anyhow::Result<Vec<LocalNavEnv>> {
        (0..self.cfg.rollout.n_envs)
            .map(|_| {
                let env = LocalNavEnv::new(self.cfg.env.clone())?;
                Ok(match &self.head {
                    Some(h) => env.with_head(h.clone()),
                    None => env,
                })
            })
            .collect()
    }

    /// The agent's actor as a policy file with header `extra`.
    fn policy(&self, agent: &Agent, extra: serde_json::Value) -> Policy {
        let p = Policy::new(&agent.actor, &agent.normalizer, extra);
        match &self.head {
            Some(h) => p.with_action_table(h.iter().map(|r| r.to_vec()).collect()),
            None => p,
        }
    }

    fn teacher(&self) -> LookaheadTeacher {
        let cfg = self.cfg;
        // The discrete head scores SPEC §4's 12 gaits, so its teacher does too.
        let gaits = match &self.head {
            Some(_) => LookaheadTeacher::default(),
            None => LookaheadTeacher::with_gaits(&cfg.teacher_gaits, cfg.teacher_lag_signs),
        };
        LookaheadTeacher { tie_m: cfg.teacher_tie_m, accept_student: cfg.teacher_accepts_student, horizon: cfg.teacher_horizon, ..gaits }
    }

    /// TD3+BC fine-tuning from `replay` (the labelled data).
    fn fine_tune(&self, envs: Vec<LocalNavEnv>, replay: Replay, agent: &mut Agent, seed: u64) -> Phase {
        let rollout = LoopConfig { warmup_steps: 0, ..self.cfg.rollout.clone() };
        if agent.cfg.bc_alpha == 0.0 {
            agent.cfg.bc_alpha = 2.5;
        }
        Phase::Rl(OffPolicy::new(envs, rollout, self.cfg.agent.gamma, seed ^ 0xF1E7, Some(replay)))
    }

    /// RLPD's second phase: TD3 from the warm start, prior data in every batch.
    fn with_prior(&self, envs: Vec<LocalNavEnv>, replay: Option<Replay>, prior: Replay, seed: u64) -> OffPolicy<LocalNavEnv> {
        let rollout = LoopConfig { warmup_steps: 0, ..self.cfg.rollout.clone() };
        OffPolicy::new(envs, rollout, self.cfg.agent.gamma, seed ^ 0x9_71D, replay).with_prior(prior, self.cfg.prior.fraction)
    }
}

/// What a checkpoint held beyond the counters and networks.
#[derive(Default)]
struct Saved {
    replay: Option<Replay>,
    prior: Option<Replay>,
}

/// The files of a run in `out`.
struct Files {
    metrics: PathBuf,
    policy: PathBuf,
    last: PathBuf,
    state: PathBuf,
    /// TensorBoard events beside metrics.csv (`tensorboard --logdir OUT`).
    events: slither_learn::tensorboard::EventWriter,
}

impl Files {
    fn new(out: &Path) -> anyhow::Result<Files> {
        let events = slither_learn::tensorboard::EventWriter::create(out)
            .map_err(|e| anyhow::anyhow!("cannot write a TensorBoard event file in {}: {e}", out.display()))?;
        Ok(Files {
            metrics: out.join("metrics.csv"),
            policy: out.join("policy.safetensors"),
            last: out.join("last.safetensors"),
            state: out.join("state.safetensors"),
            events,
        })
    }

    /// Counters, networks and data from the last checkpoint, and the metrics
    /// rows up to it (a kill between writes may have left one more).
    fn resume(
        &self,
        cfg: &TrainConfig,
        act_dim: usize,
        agent: &mut Agent,
        rows: &mut Vec<MetricsRow>,
    ) -> anyhow::Result<(Counters, Saved)> {
        let name = self.state.display().to_string();
        let bytes = std::fs::read(&self.state)
            .map_err(|e| anyhow::anyhow!("cannot resume from {name}: {e}; start a run in that directory first"))?;
        let (tensors, meta) = slither_learn::checkpoint::tensors_from_bytes(&bytes, &name)?;
        let c: Counters = serde_json::from_str(meta.get("counters").map(|s| s.as_str()).unwrap_or(""))
            .map_err(|e| anyhow::anyhow!("{name}: not a slither training state ({e})"))?;
        if c.format != STATE_FORMAT {
            anyhow::bail!("{name}: training state format '{}', this build reads '{STATE_FORMAT}'", c.format);
        }
        if c.fine_tuning && cfg.method == Method::DaggerTd3bc && agent.cfg.bc_alpha == 0.0 {
            agent.cfg.bc_alpha = 2.5;
        }
        agent.load_state_tensors(&tensors).map_err(|e| anyhow::anyhow!("{name}: {e} (was it written with another config?)"))?;
        let load = |prefix: &str| -> anyhow::Result<Replay> {
            let mut r = Replay::new(OBS_DIM, act_dim, cfg.rollout.buffer_size);
            r.load_tensors(prefix, &tensors).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
            Ok(r)
        };
        let saved =
            Saved { replay: Some(load("replay")?), prior: if tensors.contains_key("prior.reward") { Some(load("prior")?) } else { None } };
        if let Ok(text) = std::fs::read_to_string(&self.metrics) {
            let read = MetricsRow::read_csv(&text).map_err(|e| anyhow::anyhow!("{}: {e}", self.metrics.display()))?;
            rows.extend(read.into_iter().filter(|row| row.env_steps <= c.env_steps));
        }
        Ok((c, saved))
    }

    /// After an evaluation: metrics.csv, last and best policy, and the state
    /// to resume from.
    fn checkpoint(&self, setup: &Setup, agent: &Agent, phase: &mut Phase, c: &mut Counters, rows: &[MetricsRow]) -> anyhow::Result<()> {
        let cfg = setup.cfg;
        let Some(row) = rows.last() else { return Ok(()) };
        slither_learn::checkpoint::write_atomic(&self.metrics, slither_learn::csv::write(rows).as_bytes())?;
        self.events.add_scalars(
            row.env_steps,
            &[
                ("eval/success_rate", row.success_rate),
                ("eval/median_time_s", row.median_time_s),
                ("train/episode_return", row.episode_return),
                ("train/goals_per_episode", row.goals_per_episode),
                ("train/loss", row.loss),
                ("train/updates", row.updates as f64),
                ("train/teacher_labels", row.labels as f64),
                ("time/wall_s", row.wall_s),
            ],
        )?;
        let provenance = serde_json::json!({
            "method": cfg.method, "seed": cfg.seed, "env_steps": c.env_steps, "decisions": c.env_steps,
            "teacher_labels": c.labels, "updates": c.updates, "wall_s": row.wall_s,
            "machine": machine_description(), "success_rate": row.success_rate, "config": cfg,
        });
        let policy = setup.policy(agent, provenance);
        policy.save(&self.last)?;
        // The best evaluation: the highest success rate, and among equal
        // rates the fastest (evaluations of 100 goals often tie at 0.99–1.00
        // while their median times differ by a third). A method that starts
        // by imitation picks only among policies RL has trained: the
        // shipped policy is trained by RL (SPEC §4), not a clone.
        let median_s = Some(row.median_time_s).filter(|t| !t.is_nan());
        let faster = median_s.unwrap_or(f64::INFINITY) < c.best_median_s.unwrap_or(f64::INFINITY);
        // (Until RL has trained, the best clone stands in, so a run cut short still leaves a policy.)
        let trained_by_rl = c.env_steps > cfg.method.imitation_decisions(cfg);
        let better = row.success_rate > c.best || (row.success_rate == c.best && faster);
        if (trained_by_rl && !c.best_trained_by_rl) || (trained_by_rl == c.best_trained_by_rl && better) {
            c.best_trained_by_rl = trained_by_rl;
            c.best = row.success_rate;
            c.best_median_s = median_s;
            policy.save(&self.policy)?;
        }
        c.divergences = row.divergences;
        let mut tensors = agent.state_tensors();
        tensors.extend(phase.replay().to_tensors("replay"));
        if let Phase::Rl(o) = &phase
            && let Some((prior, _)) = &o.prior
        {
            tensors.extend(prior.to_tensors("prior"));
        }
        let meta = std::collections::HashMap::from([("counters".to_string(), serde_json::to_string(&c)?)]);
        slither_learn::checkpoint::write_atomic(&self.state, &slither_learn::checkpoint::tensors_to_bytes(&tensors, meta))?;
        Ok(())
    }
}

/// Trains per `cfg`, writing into `out`: `config.toml` (the effective
/// config), `metrics.csv` (a row per
/// evaluation), `policy.safetensors` (+ `.json`: the best evaluation so far),
/// `last.safetensors` and `state.safetensors` (everything needed to resume).
/// With `resume`, continues from `out/state.safetensors`. `on_eval` sees the
/// rows after each evaluation (for plots and progress lines).
pub fn train(cfg: &TrainConfig, out: &Path, resume: bool, mut on_eval: impl FnMut(&[MetricsRow])) -> anyhow::Result<TrainOutcome> {
    cfg.validate()?;
    std::fs::create_dir_all(out).map_err(|e| anyhow::anyhow!("cannot create output directory {}: {e}", out.display()))?;
    let effective = toml::to_string(cfg).map_err(|e| anyhow::anyhow!("serialising the config: {e}"))?;
    slither_learn::checkpoint::write_atomic(&out.join("config.toml"), effective.as_bytes())
        .map_err(|e| anyhow::anyhow!("cannot write into {}: {e}", out.display()))?;
    let setup = Setup::new(cfg);
    let mut agent = Agent::new(OBS_DIM, setup.act_dim, cfg.method.agent_config(cfg), cfg.seed)?;
    let files = Files::new(out)?;
    let mut rows = Vec::new();
    let (mut c, mut saved) = if resume {
        // The envs start fresh episodes, seeded by the iteration reached.
        files.resume(cfg, setup.act_dim, &mut agent, &mut rows)?
    } else {
        (Counters { format: STATE_FORMAT.into(), next_eval: cfg.schedule.eval_every, best: -1.0, ..Counters::default() }, Saved::default())
    };
    let seed = cfg.seed.wrapping_add(c.iteration.wrapping_mul(0x9E37_79B9));
    let mut phase = cfg.method.first_phase(&setup, &c, &mut saved, &mut agent, seed)?;
    let teacher = setup.teacher();
    let divergences_before = c.divergences;
    // Wall time of the run so far: what earlier sessions used plus this one.
    let wall_before = c.wall_s;
    let start = Instant::now();
    let mut tally = Tally::default();
    loop {
        // Reseeded per iteration so a resumed run draws fresh, reproducible minibatches.
        agent.reseed(cfg.seed.wrapping_mul(0x2545_F491_4F6C_DD1D).wrapping_add(c.iteration));
        c.iteration += 1;
        let p = match &mut phase {
            Phase::Imitation(d) => d.iterate(&mut agent, &teacher),
            Phase::Rl(o) => o.iterate(&mut agent),
        };
        c.env_steps += p.env_steps;
        c.updates += p.updates;
        c.labels += p.labels;
        c.episodes += p.episodes.len() as u64;
        tally.add(&p);
        if let Some(next) = cfg.method.next_phase(&setup, &mut c, &mut phase, &mut agent) {
            phase = next;
        }
        let wall_s = wall_before + start.elapsed().as_secs_f64();
        let out_of_budget = wall_s >= cfg.schedule.max_minutes * 60.0 || c.env_steps >= cfg.schedule.max_decisions;
        if c.env_steps < c.next_eval && !out_of_budget {
            continue;
        }
        c.next_eval += cfg.schedule.eval_every;
        let policy = setup.policy(&agent, serde_json::Value::Null);
        let act = |obs: &[f32]| policy.act(obs);
        let eval = local_eval(&cfg.env, &act, cfg.schedule.eval_episodes, cfg.schedule.eval_seed, cfg.schedule.eval_seconds)?;
        let row = tally.row(&c, wall_before + start.elapsed().as_secs_f64(), &eval, divergences_before + phase.divergences());
        tally = Tally::default();
        c.wall_s = wall_s;
        let stop = row.success_rate >= cfg.schedule.stop_success;
        rows.push(row);
        files.checkpoint(&setup, &agent, &mut phase, &mut c, &rows)?;
        on_eval(&rows);
        if stop || out_of_budget {
            break;
        }
    }
    Ok(TrainOutcome { rows, best_success: c.best, policy_path: files.policy })
}

/// The machine a run is on, for policy headers: CPU model and core count.
pub fn machine_description() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| t.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split(':').nth(1)).map(|m| m.trim().to_string()))
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    format!("{cpu}, {cores} cores, {}", std::env::consts::OS)
}

//! The training loop: evaluate, checkpoint, resume.

use std::path::{Path, PathBuf};
use std::time::Instant;

use slither_learn::{Agent, Progress, Replay};
use slither_task::{LocalEval, LookaheadTeacher, TrainingRecord, local_eval};

use crate::config::TrainConfig;
use crate::error::TrainError;
use crate::metrics::MetricsRow;
use crate::phases::{Phase, Setup};
use crate::state::{Counters, STATE_FORMAT, Saved};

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
    fn row(&self, c: &Counters, wall_s: f64, eval: &LocalEval, divergences: u64) -> MetricsRow {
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

/// The tensors of a training state.
pub(crate) type StateTensors = std::collections::HashMap<String, (Vec<usize>, Vec<f32>)>;

/// Reads the training state at `path` into `agent` (built with the run's
/// config), returning its counters and every tensor it holds.
pub(crate) fn read_state(path: &Path, agent: &mut Agent) -> Result<(Counters, StateTensors), TrainError> {
    let name = path.display().to_string();
    let bad = |reason: String| TrainError::BadState { path: name.clone(), reason };
    let bytes = std::fs::read(path).map_err(|cause| TrainError::NoState { path: name.clone(), cause })?;
    let (tensors, meta) = slither_learn::checkpoint::tensors_from_bytes(&bytes, &name)?;
    let c: Counters = serde_json::from_str(meta.get("counters").map(|s| s.as_str()).unwrap_or(""))
        .map_err(|e| bad(format!("not a slither training state ({e})")))?;
    if c.format != STATE_FORMAT {
        return Err(bad(format!(
            "training state format '{}', this build reads '{STATE_FORMAT}' (resume with the build that wrote it, or start a new run)",
            c.format
        )));
    }
    agent.load_state_tensors(&tensors).map_err(|e| bad(format!("{e} (was it written with another config?)")))?;
    Ok((c, tensors))
}

/// The files of a run in `out`.
struct Files {
    dir: PathBuf,
    metrics: PathBuf,
    policy: PathBuf,
    last: PathBuf,
    state: PathBuf,
    /// TensorBoard events beside metrics.csv (`tensorboard --logdir OUT`).
    events: slither_io::tensorboard::EventWriter,
}

impl Files {
    pub(crate) fn new(out: &Path) -> Result<Files, TrainError> {
        let events = slither_io::tensorboard::EventWriter::create(out)
            .map_err(|cause| TrainError::Events { dir: out.display().to_string(), cause })?;
        Ok(Files {
            dir: out.to_path_buf(),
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
    ) -> Result<(Counters, Saved), TrainError> {
        let (c, tensors) = read_state(&self.state, agent)?;
        let bad = |reason: String| TrainError::BadState { path: self.state.display().to_string(), reason };
        let load = |prefix: &str| -> Result<Replay, TrainError> {
            let mut r = Replay::new(cfg.env.observation.dim(), act_dim, cfg.rollout.buffer_size);
            r.load_tensors(prefix, &tensors).map_err(bad)?;
            Ok(r)
        };
        let saved =
            Saved { replay: Some(load("replay")?), prior: if tensors.contains_key("prior.reward") { Some(load("prior")?) } else { None } };
        if let Ok(text) = std::fs::read_to_string(&self.metrics) {
            let read = MetricsRow::read_csv(&text).map_err(|cause| TrainError::Csv { path: self.metrics.display().to_string(), cause })?;
            rows.extend(read.into_iter().filter(|row| row.env_steps <= c.env_steps));
        }
        Ok((c, saved))
    }

    /// After an evaluation: metrics.csv, last and best policy, and the state
    /// to resume from.
    fn checkpoint(&self, setup: &Setup, agent: &Agent, phase: &mut Phase, c: &mut Counters, rows: &[MetricsRow]) -> Result<(), TrainError> {
        let cfg = setup.cfg;
        let Some(row) = rows.last() else { return Ok(()) };
        slither_io::write_atomic(&self.metrics, slither_io::csv::write(rows).as_bytes())?;
        self.events
            .add_scalars(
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
            )
            .map_err(|cause| TrainError::Events { dir: self.dir.display().to_string(), cause })?;
        let record = TrainingRecord {
            method: cfg.method.name().to_string(),
            seed: cfg.seed,
            decisions: c.env_steps,
            env_steps: c.env_steps,
            teacher_labels: c.labels,
            updates: c.updates,
            wall_s: row.wall_s,
            machine: machine_description(),
            success_rate: row.success_rate,
            config: cfg,
        };
        let provenance = serde_json::to_value(&record).map_err(|cause| TrainError::Serialize { what: "training record", cause })?;
        let policy = setup.policy(agent, provenance);
        policy.save(&self.last)?;
        if c.new_best(cfg, row) {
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
        let counters = serde_json::to_string(&c).map_err(|cause| TrainError::Serialize { what: "training counters", cause })?;
        let meta = std::collections::HashMap::from([("counters".to_string(), counters)]);
        slither_io::write_atomic(&self.state, &slither_learn::checkpoint::tensors_to_bytes(&tensors, meta))?;
        Ok(())
    }
}

impl Counters {
    /// Whether the evaluation `row` makes the best policy so far (and if
    /// so, records it as the best).
    fn new_best(&mut self, cfg: &TrainConfig, row: &MetricsRow) -> bool {
        // The best evaluation: the highest success rate, and among equal
        // rates the fastest (evaluations of 100 goals often tie at 0.99–1.00
        // while their median times differ by a third). A method that starts
        // by imitation picks only among policies RL has trained: the
        // shipped policy is trained by RL (SPEC §4), not a clone.
        let median_s = Some(row.median_time_s).filter(|t| !t.is_nan());
        let faster = median_s.unwrap_or(f64::INFINITY) < self.best_median_s.unwrap_or(f64::INFINITY);
        // (Until RL has trained, the best clone stands in, so a run cut short still leaves a policy.)
        let trained_by_rl = self.env_steps > cfg.method.imitation_decisions(cfg);
        let better = row.success_rate > self.best || (row.success_rate == self.best && faster);
        if (trained_by_rl && !self.best_trained_by_rl) || (trained_by_rl == self.best_trained_by_rl && better) {
            self.best_trained_by_rl = trained_by_rl;
            self.best = row.success_rate;
            self.best_median_s = median_s;
            return true;
        }
        false
    }
}

/// Wall time of a run so far: what earlier runs into its directory used
/// plus this one.
struct Clock {
    before: f64,
    start: Instant,
}

impl Clock {
    fn wall_s(&self) -> f64 {
        self.before + self.start.elapsed().as_secs_f64()
    }
}

/// A training run under way: its setup, learner, data loop, counters and
/// metrics rows.
struct Run<'a> {
    setup: Setup<'a>,
    agent: Agent,
    files: Files,
    rows: Vec<MetricsRow>,
    c: Counters,
    phase: Phase,
    teacher: LookaheadTeacher,
    /// Divergences counted by earlier runs into the directory.
    divergences_before: u64,
    clock: Clock,
    /// Training episodes and losses since the last evaluation.
    tally: Tally,
}

impl<'a> Run<'a> {
    /// Writes `out/config.toml` and starts the run, or resumes it from
    /// `out/state.safetensors`.
    fn start(cfg: &'a TrainConfig, out: &Path, resume: bool) -> Result<Run<'a>, TrainError> {
        cfg.validate()?;
        crate::state::check_resume(out, resume)?;
        if resume {
            crate::state::check_same_run(out, cfg)?;
        }
        std::fs::create_dir_all(out).map_err(|cause| TrainError::CreateDir { path: out.display().to_string(), cause })?;
        let effective = cfg.to_toml();
        slither_io::write_atomic(&out.join("config.toml"), effective.as_bytes())
            .map_err(|cause| TrainError::WriteInto { dir: out.display().to_string(), cause })?;
        let setup = Setup::new(cfg);
        let mut agent = Agent::new(setup.obs_dim, setup.act_dim, cfg.agent.clone(), cfg.seed)?;
        let files = Files::new(out)?;
        let mut rows = Vec::new();
        let (c, mut saved) = if resume {
            // The envs start fresh episodes, seeded by the iteration reached.
            files.resume(cfg, setup.act_dim, &mut agent, &mut rows)?
        } else {
            (
                Counters { format: STATE_FORMAT.into(), next_eval: cfg.schedule.eval_every, best: -1.0, ..Counters::default() },
                Saved::default(),
            )
        };
        let seed = cfg.seed.wrapping_add(c.iteration.wrapping_mul(0x9E37_79B9));
        let phase = cfg.method.first_phase(&setup, &c, &mut saved, seed)?;
        let teacher = setup.teacher();
        let divergences_before = c.divergences;
        let clock = Clock { before: c.wall_s, start: Instant::now() };
        Ok(Run { setup, agent, files, rows, c, phase, teacher, divergences_before, clock, tally: Tally::default() })
    }

    /// One iteration of the data loop and its learner updates, and the
    /// hand-over to the next phase when this one's budget is spent.
    fn iterate(&mut self) {
        let cfg = self.setup.cfg;
        // Reseeded per iteration so a resumed run draws fresh, reproducible minibatches.
        self.agent.reseed(cfg.seed.wrapping_mul(0x2545_F491_4F6C_DD1D).wrapping_add(self.c.iteration));
        self.c.iteration += 1;
        let p = match &mut self.phase {
            Phase::Imitation(d) => d.iterate(&mut self.agent, &self.teacher),
            Phase::Rl(o) => o.iterate(&mut self.agent),
        };
        self.c.env_steps += p.env_steps;
        self.c.updates += p.updates;
        self.c.labels += p.labels;
        self.c.episodes += p.episodes.len() as u64;
        self.tally.add(&p);
        if let Some(next) = cfg.method.next_phase(&self.setup, &mut self.c, &mut self.phase, &mut self.agent) {
            self.phase = next;
        }
    }

    /// Evaluates the policy, adds its metrics row and checkpoints;
    /// `wall_s`: the run's wall time before the evaluation. Returns whether
    /// the evaluation reached `schedule.stop_success`.
    fn evaluate_and_checkpoint(&mut self, wall_s: f64) -> Result<bool, TrainError> {
        let cfg = self.setup.cfg;
        self.c.next_eval += cfg.schedule.eval_every;
        let policy = self.setup.policy(&self.agent, serde_json::Value::Null);
        let act = |obs: &[f32]| policy.act(obs);
        let eval = local_eval(&cfg.env, &act, cfg.schedule.eval_episodes, cfg.schedule.eval_seed, cfg.schedule.eval_seconds)?;
        let tally = std::mem::take(&mut self.tally);
        let row = tally.row(&self.c, self.clock.wall_s(), &eval, self.divergences_before + self.phase.divergences());
        self.c.wall_s = wall_s;
        let stop = row.success_rate >= cfg.schedule.stop_success;
        self.rows.push(row);
        self.files.checkpoint(&self.setup, &self.agent, &mut self.phase, &mut self.c, &self.rows)?;
        Ok(stop)
    }
}

/// Trains per `cfg`, writing into `out`: `config.toml` (the effective
/// config), `metrics.csv` (a row per
/// evaluation), `policy.safetensors` (+ `.json`: the best evaluation so far),
/// `last.safetensors` and `state.safetensors` (everything needed to resume).
/// With `resume`, continues from `out/state.safetensors`. `on_eval` sees the
/// rows after each evaluation (for plots and progress lines).
pub fn train(cfg: &TrainConfig, out: &Path, resume: bool, mut on_eval: impl FnMut(&[MetricsRow])) -> Result<TrainOutcome, TrainError> {
    let mut run = Run::start(cfg, out, resume)?;
    loop {
        run.iterate();
        let wall_s = run.clock.wall_s();
        let out_of_budget = wall_s >= cfg.schedule.max_minutes * 60.0 || run.c.env_steps >= cfg.schedule.max_decisions;
        if run.c.env_steps < run.c.next_eval && !out_of_budget {
            continue;
        }
        let stop = run.evaluate_and_checkpoint(wall_s)?;
        on_eval(&run.rows);
        if stop || out_of_budget {
            break;
        }
    }
    Ok(TrainOutcome { rows: run.rows, best_success: run.c.best, policy_path: run.files.policy })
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

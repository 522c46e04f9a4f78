//! The Gymnasium envs' core: one env ([`CoreEnv`]), n envs stepped in Rust
//! threads ([`CoreVecEnv`]) and the all-Rust reference the tests compare
//! the Python envs against ([`reference_trace`]).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use slither_learn::Env;
use slither_task::{JointSpaceEnv, LocalNavConfig, LocalNavEnv};

use crate::{check_action, value_error};

/// Overlays the JSON object `over` on `base`, object by object.
fn merge_json(base: &mut serde_json::Value, over: &serde_json::Value) {
    match (base, over) {
        (serde_json::Value::Object(b), serde_json::Value::Object(o)) => {
            for (k, v) in o {
                merge_json(b.entry(k.clone()).or_insert(serde_json::Value::Null), v);
            }
        }
        (b, o) => *b = o.clone(),
    }
}

/// The local task with `overrides` (JSON of LocalNavConfig fields, e.g.
/// `{"sim": {"terrain": "rough:0.03"}, "frame": "head"}`) over the defaults.
fn local_config(overrides: Option<&str>) -> PyResult<LocalNavConfig> {
    let Some(text) = overrides else { return Ok(LocalNavConfig::default()) };
    let over: serde_json::Value = serde_json::from_str(text).map_err(value_error)?;
    let mut cfg = serde_json::to_value(LocalNavConfig::default()).map_err(value_error)?;
    merge_json(&mut cfg, &over);
    let cfg: LocalNavConfig = serde_json::from_value(cfg).map_err(|e| PyValueError::new_err(format!("bad env keyword: {e}")))?;
    cfg.validate().map_err(PyValueError::new_err)?;
    Ok(cfg)
}

/// One of the core's envs: both share the local task (robot, goal).
#[derive(Clone)]
enum AnyEnv {
    Local(LocalNavEnv),
    Joint(JointSpaceEnv),
}

impl AnyEnv {
    fn env(&mut self) -> &mut dyn Env {
        match self {
            AnyEnv::Local(e) => e,
            AnyEnv::Joint(e) => e,
        }
    }

    fn task(&self) -> &LocalNavEnv {
        match self {
            AnyEnv::Local(e) => e,
            AnyEnv::Joint(e) => &e.task,
        }
    }
}

impl Env for AnyEnv {
    fn obs_dim(&self) -> usize {
        match self {
            AnyEnv::Local(e) => e.obs_dim(),
            AnyEnv::Joint(e) => e.obs_dim(),
        }
    }
    fn act_dim(&self) -> usize {
        match self {
            AnyEnv::Local(e) => e.act_dim(),
            AnyEnv::Joint(e) => e.act_dim(),
        }
    }
    fn reset(&mut self, seed: u64) -> Vec<f32> {
        self.env().reset(seed)
    }
    fn step(&mut self, action: &[f32]) -> slither_learn::Step {
        self.env().step(action)
    }
}

/// One of the core's envs, chosen by name, on the local task with `overrides`.
fn make_env(kind: &str, overrides: Option<&str>) -> PyResult<AnyEnv> {
    let cfg = local_config(overrides)?;
    match kind {
        "local-nav" => Ok(AnyEnv::Local(LocalNavEnv::new(cfg).map_err(value_error)?)),
        "joint-space" => Ok(AnyEnv::Joint(JointSpaceEnv::new(cfg).map_err(value_error)?)),
        other => Err(PyValueError::new_err(format!("unknown env '{other}': use 'local-nav' or 'joint-space'"))),
    }
}

/// f32 values as little-endian bytes: NumPy reads them with
/// `np.frombuffer(b, "<f4")`, no Python list in between.
fn f32_bytes<'py>(py: Python<'py>, values: &[f32]) -> Bound<'py, PyBytes> {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    PyBytes::new(py, &bytes)
}

/// Little-endian f32 bytes (from `array.astype("<f4").tobytes()`) as values.
fn f32_values(bytes: &[u8]) -> PyResult<Vec<f32>> {
    if !bytes.len().is_multiple_of(4) {
        return Err(PyValueError::new_err("action bytes must hold whole float32 values"));
    }
    Ok(bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
}

/// obs (float32 bytes), reward, terminated, truncated, goals reached this
/// step, whether the step ended with the body on top of an arena wall.
type StepOut<'py> = (Bound<'py, PyBytes>, f32, bool, bool, u32, bool);

/// One env ("local-nav": SPEC §4, CPG parameters every 2 s; "joint-space":
/// 11 joint targets at 50 Hz).
#[pyclass(module = "slither._core")]
pub struct CoreEnv {
    env: AnyEnv,
    /// The range sensor of SPEC §9, when asked for: one scan at the end of
    /// each reset and step, reported beside the observation.
    sensor: Option<slither_sim::RangeSensor>,
}

/// A scan as Python gets it: time, s; origin (x, y), m; each beam's world
/// angle, rad; each range, m (inf: no return, NaN: dropout or blind zone).
type ScanOut = (f64, (f64, f64), Vec<f64>, Vec<f64>);

#[pymethods]
impl CoreEnv {
    #[new]
    #[pyo3(signature = (kind, overrides=None))]
    fn new(kind: &str, overrides: Option<&str>) -> PyResult<Self> {
        Ok(CoreEnv { env: make_env(kind, overrides)?, sensor: None })
    }

    /// Adds the range sensor with the settings in `settings` (JSON of
    /// RangeSensorConfig fields over SPEC §9's defaults); a bad setting is
    /// refused naming it and its range.
    fn set_range_sensor(&mut self, settings: &str) -> PyResult<()> {
        let mut cfg = serde_json::to_value(slither_sim::RangeSensorConfig::default()).map_err(value_error)?;
        let over: serde_json::Value =
            serde_json::from_str(settings).map_err(|e| PyValueError::new_err(format!("range_sensor must be a dict of settings: {e}")))?;
        merge_json(&mut cfg, &over);
        let cfg: slither_sim::RangeSensorConfig =
            serde_json::from_value(cfg).map_err(|e| PyValueError::new_err(format!("range_sensor: {e}")))?;
        self.sensor = Some(slither_sim::RangeSensor::new(cfg).map_err(value_error)?);
        Ok(())
    }

    /// A scan now from the head, when the env has a range sensor.
    fn scan(&mut self) -> Option<ScanOut> {
        let sensor = self.sensor.as_mut()?;
        let scan = sensor.scan(&self.env.task().robot.sim);
        let angles = scan.beams(sensor.config()).map(|(angle, _)| angle).collect();
        Some((scan.time_s, (scan.origin[0], scan.origin[1]), angles, scan.ranges_m))
    }

    #[getter]
    fn act_dim(&self) -> usize {
        self.env.act_dim()
    }

    /// The first observation, as float32 bytes.
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> Bound<'py, PyBytes> {
        f32_bytes(py, &self.env.reset(seed))
    }

    /// One step with `action` (float32 bytes).
    fn step<'py>(&mut self, py: Python<'py>, action: &[u8]) -> PyResult<StepOut<'py>> {
        let action = f32_values(action)?;
        check_action(&action, self.env.act_dim())?;
        let over_walls = self.env.task().over_walls;
        let s = self.env.step(&action);
        let over_wall = self.env.task().over_walls > over_walls;
        Ok((f32_bytes(py, &s.obs), s.reward, s.terminated, s.truncated, s.successes, over_wall))
    }

    /// What a top view draws: the link origins (head first), m, the goal
    /// (x, y), m, the ground height under each link origin, m, and the
    /// arena's wall footprints as (x_min, y_min, x_max, y_max), m.
    #[allow(clippy::type_complexity)]
    fn scene(&self) -> (Vec<[f64; 3]>, (f64, f64), Vec<f64>, Vec<[f64; 4]>) {
        let task = self.env.task();
        let sim = &task.robot.sim;
        let links: Vec<[f64; 3]> = sim.link_frames().iter().map(|f| [f.pos.x, f.pos.y, f.pos.z]).collect();
        let ground = links.iter().map(|l| sim.ground_height(l[0], l[1])).collect();
        let walls = sim.walls().iter().map(|w| [w.min[0], w.min[1], w.max[0], w.max[1]]).collect();
        (links, (task.goal.x, task.goal.y), ground, walls)
    }
}

/// The reference the Python envs are tested against: `actions` applied in
/// one Rust loop, no Python between steps; an episode that ends is reset
/// with the next of `seeds`. Returns every observation (the reset ones
/// included) and every reward.
#[pyfunction]
#[pyo3(signature = (kind, seeds, actions, overrides=None))]
pub fn reference_trace(
    py: Python<'_>,
    kind: &str,
    seeds: Vec<u64>,
    actions: Vec<Vec<f32>>,
    overrides: Option<&str>,
) -> PyResult<(Vec<Vec<f32>>, Vec<f32>)> {
    let mut env = make_env(kind, overrides)?;
    for a in &actions {
        check_action(a, env.act_dim())?;
    }
    let mut seeds = seeds.into_iter();
    let first = seeds.next().ok_or_else(|| PyValueError::new_err("give at least one seed"))?;
    py.allow_threads(move || {
        let mut obs = vec![env.reset(first)];
        let mut rewards = Vec::with_capacity(actions.len());
        for a in &actions {
            let s = env.step(a);
            rewards.push(s.reward);
            obs.push(s.obs);
            if s.terminated || s.truncated {
                let seed = seeds.next().ok_or_else(|| PyValueError::new_err("more episodes than seeds"))?;
                obs.push(env.reset(seed));
            }
        }
        Ok((obs, rewards))
    })
}

/// n envs stepped together in Rust threads: the Rust rollout's own
/// `VecEnv`, so its seeding rule (`slither_learn::episode_seed`) is the
/// one: after `reset(seed)` env k starts episode k, and each episode that
/// ends is followed by the next episode number, in env order.
#[pyclass(module = "slither._core")]
pub struct CoreVecEnv {
    batch: Option<slither_learn::VecEnv<AnyEnv>>,
    /// The envs before the first reset.
    idle: Vec<AnyEnv>,
    act_dim: usize,
}

/// Every env's step: all observations (float32 bytes, n × obs_dim), rewards
/// (float32 bytes), terminated, truncated, goals reached, the final
/// observations of the episodes that ended (float32 bytes or None), and
/// whether each step ended with the body on top of an arena wall.
type VecStepOut<'py> =
    (Bound<'py, PyBytes>, Bound<'py, PyBytes>, Vec<bool>, Vec<bool>, Vec<u32>, Vec<Option<Bound<'py, PyBytes>>>, Vec<bool>);

#[pymethods]
impl CoreVecEnv {
    #[new]
    #[pyo3(signature = (kind, n, overrides=None))]
    fn new(kind: &str, n: usize, overrides: Option<&str>) -> PyResult<Self> {
        if n == 0 || n > 4096 {
            return Err(PyValueError::new_err(format!("n must be in 1..=4096, got {n}")));
        }
        let idle = (0..n).map(|_| make_env(kind, overrides)).collect::<PyResult<Vec<_>>>()?;
        let act_dim = idle[0].act_dim();
        Ok(CoreVecEnv { batch: None, idle, act_dim })
    }

    /// Every env's first observation, float32 bytes (n × obs_dim).
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> Bound<'py, PyBytes> {
        let envs = match self.batch.take() {
            Some(b) => b.envs,
            None => std::mem::take(&mut self.idle),
        };
        let batch = py.allow_threads(|| slither_learn::VecEnv::new(envs, seed));
        let obs: Vec<f32> = batch.obs().concat();
        self.batch = Some(batch);
        f32_bytes(py, &obs)
    }

    /// One step of every env with `actions` (float32 bytes, n × act_dim).
    fn step<'py>(&mut self, py: Python<'py>, actions: &[u8]) -> PyResult<VecStepOut<'py>> {
        let dim = self.act_dim;
        let batch = self.batch.as_mut().ok_or_else(|| PyValueError::new_err("call reset before step"))?;
        let n = batch.envs.len();
        let flat = f32_values(actions)?;
        if flat.len() != n * dim {
            return Err(PyValueError::new_err(format!("one action per env: {n} envs × {dim} values, got {} values", flat.len())));
        }
        let actions: Vec<Vec<f32>> = flat.chunks_exact(dim).map(<[f32]>::to_vec).collect();
        for a in &actions {
            check_action(a, dim)?;
        }
        // The counters survive resets, so a step's own climbs are the difference.
        let over_walls: Vec<u64> = batch.envs.iter().map(|e| e.task().over_walls).collect();
        let (steps, _) = py.allow_threads(|| batch.step(&actions));
        let over_wall = batch.envs.iter().zip(&over_walls).map(|(e, &before)| e.task().over_walls > before).collect();
        let done = |s: &slither_learn::Step| s.terminated || s.truncated;
        let rewards: Vec<f32> = steps.iter().map(|s| s.step.reward).collect();
        Ok((
            f32_bytes(py, &batch.obs().concat()),
            f32_bytes(py, &rewards),
            steps.iter().map(|s| s.step.terminated).collect(),
            steps.iter().map(|s| s.step.truncated).collect(),
            steps.iter().map(|s| s.step.successes).collect(),
            steps.iter().map(|s| done(&s.step).then(|| f32_bytes(py, &s.step.obs))).collect(),
            over_wall,
        ))
    }

    fn __len__(&self) -> usize {
        self.batch.as_ref().map_or(self.idle.len(), |b| b.envs.len())
    }
}

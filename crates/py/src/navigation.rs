//! The navigator and the evaluation, started as `slither navigate` and
//! `slither eval` start them (crates/cli/src/navigation.rs): the policy and
//! settings from [`RunSetup`] (or [`callable_settings`] for a Python
//! callable), the params file and terrain applied there, the run from
//! [`NavRun`], so the same arguments give the same summary as the CLI.
//! Also policy files as Python callables ([`PyPolicyFile`]) and Python
//! callables as local policies ([`PyActor`]).

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use slither_learn::checkpoint::Policy;
use slither_nav::params::callable_settings;
use slither_nav::recording::{RunObserver, Unobserved};
use slither_nav::{
    EvalOptions, EvalWorlds, LocalPolicy, NavConfig, NavRun, PolicySource, Provenance, RunSetup, TrajectoryRows, World, WorldFlags,
    evaluate as nav_evaluate, load_policy,
};
use slither_sim::TerrainSpec;

use crate::worlds::{PyGrid, PyMaze};
use crate::{check_action, value_error};

/// The world settings given in Python, checked as the CLI checks
/// `--wall-height` and `--terrain` (the terrain's error names the spec).
fn world_flags(
    wall_height_m: Option<f64>,
    terrain: Option<&str>,
    knowledge: Option<&str>,
    cell_m: Option<f64>,
    clutter: Option<f64>,
    realism: Option<&str>,
) -> PyResult<WorldFlags> {
    if let Some(h) = wall_height_m
        && !(h.is_finite() && h > 0.0)
    {
        return Err(PyValueError::new_err(format!("wall_height_m must be finite and > 0, got {h}")));
    }
    let terrain = terrain.map(str::parse::<TerrainSpec>).transpose().map_err(value_error)?;
    let knowledge = knowledge
        .map(str::parse::<slither_nav::Knowledge>)
        .transpose()
        .map_err(|e| PyValueError::new_err(format!("knowledge expects {e}")))?;
    let realism =
        realism.map(str::parse::<slither_task::Realism>).transpose().map_err(|e| PyValueError::new_err(format!("realism expects {e}")))?;
    Ok(WorldFlags { wall_height_m, cell_m, clutter_per_100m2: clutter, realism, terrain, knowledge })
}

/// Where `navigate` runs, as Python gave it.
enum PyWorld {
    Maze(PyMaze),
    Grid(PyGrid),
    Map(PathBuf),
}

impl PyWorld {
    fn extract(world: &Bound<'_, PyAny>) -> PyResult<PyWorld> {
        if let Ok(m) = world.downcast::<PyMaze>() {
            Ok(PyWorld::Maze(m.borrow().clone()))
        } else if let Ok(g) = world.downcast::<PyGrid>() {
            Ok(PyWorld::Grid(g.borrow().clone()))
        } else if let Ok(path) = world.extract::<PathBuf>() {
            Ok(PyWorld::Map(path))
        } else {
            Err(PyValueError::new_err("world must be a slither.Maze, a slither.OccupancyGrid or a map file path"))
        }
    }

    /// The navigator's world. A map file or a grid has walls
    /// `setup_wall_height_m` tall (the `wall_height_m` argument, else the
    /// params file's `[world] wall_height_m`, else 1 m); a maze keeps its
    /// own unless `override_maze` (either of those was given).
    fn world(self, setup_wall_height_m: f64, override_maze: bool) -> PyResult<World> {
        match self {
            PyWorld::Maze(m) => Ok(m.world(override_maze.then_some(setup_wall_height_m))),
            PyWorld::Grid(g) => Ok(g.world(setup_wall_height_m)),
            PyWorld::Map(path) => World::map(&path, setup_wall_height_m).map_err(value_error),
        }
    }
}

/// The local policy that drives: a policy file, or a Python callable.
enum Driver {
    File(Box<Policy>),
    Callable(PyActor),
}

/// A run's starting point, as [`RunSetup`] has it, for either driver.
struct Setup {
    driver: Driver,
    source: PolicySource,
    cfg: NavConfig,
    world: slither_nav::WorldSettings,
}

impl Setup {
    /// The CLI's [`RunSetup::load`] for a policy file (the shipped one for
    /// None); for a callable, the default task with the same params file
    /// and flags ([`callable_settings`]).
    fn load(policy: Option<&Path>, actor: Option<Py<PyAny>>, params: Option<&Path>, flags: &WorldFlags, seed: u64) -> PyResult<Setup> {
        match (actor, policy) {
            (Some(_), Some(_)) => Err(PyValueError::new_err("give a policy file or a callable actor, not both")),
            (Some(callable), None) => {
                let (cfg, world) = callable_settings(params, flags, seed).map_err(value_error)?;
                let driver = Driver::Callable(PyActor { callable, error: Mutex::new(None) });
                Ok(Setup { driver, source: PolicySource::python_callable(), cfg, world })
            }
            (None, policy) => {
                let RunSetup { policy, source, cfg, world } = RunSetup::load(policy, params, flags, seed).map_err(value_error)?;
                Ok(Setup { driver: Driver::File(Box::new(policy)), source, cfg, world })
            }
        }
    }
}

/// Drives `run` with the GIL released, telling `observer` about it; a
/// Python actor's first error is raised once the run ends.
fn drive(py: Python<'_>, run: &NavRun, driver: &Driver, observer: &mut (impl RunObserver + Send)) -> PyResult<slither_nav::NavOutcome> {
    match driver {
        Driver::File(policy) => py.allow_threads(|| run.drive_observed(policy.as_ref(), observer)).map_err(value_error),
        Driver::Callable(actor) => {
            let outcome = py.allow_threads(|| run.drive_observed(actor, observer)).map_err(value_error)?;
            match actor.error.lock().map_err(value_error)?.take() {
                Some(e) => Err(e),
                None => Ok(outcome),
            }
        }
    }
}

/// Runs the hierarchical navigator in `world` (a Maze, an OccupancyGrid or
/// a map file path) as `slither navigate` does: `params` is its `--params`
/// file, `terrain` its `--terrain` spec, `wall_height_m` its
/// `--wall-height`. Returns the CLI's summary as JSON text and, when
/// asked, the trajectory rows of trajectory.csv.
#[pyfunction]
#[pyo3(signature = (
    world, start = None, goal = None, seed = 0, policy = None, wall_height_m = None, trajectory = false, actor = None,
    params = None, terrain = None, knowledge = None, clutter = None, realism = None,
))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn navigate(
    py: Python<'_>,
    world: &Bound<'_, PyAny>,
    start: Option<(f64, f64)>,
    goal: Option<(f64, f64)>,
    seed: u64,
    policy: Option<PathBuf>,
    wall_height_m: Option<f64>,
    trajectory: bool,
    actor: Option<Py<PyAny>>,
    params: Option<PathBuf>,
    terrain: Option<&str>,
    knowledge: Option<&str>,
    clutter: Option<f64>,
    realism: Option<&str>,
) -> PyResult<(String, Option<Vec<Vec<f64>>>)> {
    let world = PyWorld::extract(world)?;
    let flags = world_flags(wall_height_m, terrain, knowledge, None, clutter, realism)?;
    let Setup { driver, source, cfg, world: settings } = Setup::load(policy.as_deref(), actor, params.as_deref(), &flags, seed)?;
    let world = world
        .world(settings.wall_height_m, wall_height_m.is_some() || params.is_some())?
        .with_clutter(settings.clutter_per_100m2, seed, &cfg.plan, &[start, goal].into_iter().flatten().collect::<Vec<_>>())
        .map_err(value_error)?;
    let run = NavRun::new(world, cfg, source, seed, start, goal).map_err(value_error)?;
    // Every sample, taken as the run goes (the outcome keeps a bounded set).
    let (outcome, rows) = if trajectory {
        let mut rows = TrajectoryRows::default();
        (drive(py, &run, &driver, &mut rows)?, Some(rows.0))
    } else {
        (drive(py, &run, &driver, &mut Unobserved)?, None)
    };
    Ok((run.summary_json(&outcome).to_string(), rows))
}

/// The maze/map evaluation of `slither eval` (nav::eval), set up once:
/// random N×N mazes with sides in `sizes`, or random start/goal pairs on
/// the map file `map`; `params`, `terrain`, `wall_height_m`, `knowledge`,
/// `cell_m`, `clutter` and `realism` as the CLI's flags. `run` evaluates
/// whole; `shard` and `report` split it across processes or machines
/// (`slither.ray.evaluate`), with the same result.
#[pyclass(module = "slither._core", name = "Evaluation")]
pub struct PyEvaluation {
    setup: RunSetup,
    worlds: EvalWorlds,
    seed: u64,
}

#[pymethods]
impl PyEvaluation {
    #[new]
    #[pyo3(signature = (
        sizes = (4, 8), map = None, seed = 0, policy = None, wall_height_m = None, params = None, terrain = None, knowledge = None,
        cell_m = None, clutter = None, realism = None,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        sizes: (usize, usize),
        map: Option<PathBuf>,
        seed: u64,
        policy: Option<PathBuf>,
        wall_height_m: Option<f64>,
        params: Option<PathBuf>,
        terrain: Option<&str>,
        knowledge: Option<&str>,
        cell_m: Option<f64>,
        clutter: Option<f64>,
        realism: Option<&str>,
    ) -> PyResult<PyEvaluation> {
        let flags = world_flags(wall_height_m, terrain, knowledge, cell_m, clutter, realism)?;
        let sides = slither_plan::SideRange::new(sizes.0, sizes.1).map_err(|e| PyValueError::new_err(format!("sizes expects {e}")))?;
        let setup = RunSetup::load(policy.as_deref(), params.as_deref(), &flags, seed).map_err(value_error)?;
        let worlds = match map {
            Some(path) => EvalWorlds::map(&path, &setup.world).map_err(value_error)?,
            None => EvalWorlds::mazes(None, Some(sides), setup.world).map_err(|e| PyValueError::new_err(format!("sizes expects {e}")))?,
        };
        Ok(PyEvaluation { setup, worlds, seed })
    }

    /// `episodes` episodes: the JSON `slither eval --json` prints.
    fn run(&self, py: Python<'_>, episodes: usize) -> PyResult<String> {
        let s = &self.setup;
        let report = py
            .allow_threads(|| nav_evaluate(&s.cfg, &self.worlds, episodes, self.seed, &s.policy, &|| {}, EvalOptions::default()))
            .map_err(value_error)?;
        Ok(self.report_json(&report))
    }

    /// Episodes `first` to `stop` (excluded), as a JSON array: one shard.
    fn shard(&self, py: Python<'_>, first: u64, stop: u64) -> PyResult<String> {
        let s = &self.setup;
        let runs = py
            .allow_threads(|| {
                slither_nav::eval::run_episodes(&s.cfg, &self.worlds, self.seed, first..stop, &s.policy, &|| {}, EvalOptions::default())
            })
            .map_err(value_error)?;
        serde_json::to_string(&runs).map_err(value_error)
    }

    /// The report of episodes given as JSON (the shards, concatenated in
    /// episode order): field for field what `run` returns for them.
    fn report(&self, episodes_json: &str) -> PyResult<String> {
        let runs: Vec<slither_nav::eval::EvalEpisode> =
            serde_json::from_str(episodes_json).map_err(|err| PyValueError::new_err(format!("episodes_json: {err}")))?;
        if runs.is_empty() {
            return Err(PyValueError::new_err("episodes_json holds no episode"));
        }
        Ok(self.report_json(&slither_nav::EvalReport::of_episodes(runs, &self.worlds, &self.setup.cfg)))
    }
}

impl PyEvaluation {
    /// The report as `slither eval --json` prints it.
    fn report_json(&self, report: &slither_nav::EvalReport) -> String {
        let s = &self.setup;
        Provenance::new(self.seed, self.worlds.source(), s.source.clone(), &s.cfg).attach(report).to_string()
    }
}

/// SPEC §10's suite, as `slither suite --json` prints it: `policies` the
/// policy files (None in the list: the shipped policy), `tiers` a
/// comma-separated list ("T0,T2"; None: every tier).
#[pyfunction]
#[pyo3(signature = (policies, tiers = None))]
pub fn suite(py: Python<'_>, policies: Vec<Option<PathBuf>>, tiers: Option<&str>) -> PyResult<String> {
    use slither_nav::suite;
    let tiers = match tiers {
        Some(list) => suite::parse_tiers(list).map_err(|e| PyValueError::new_err(format!("tiers expects {e}")))?,
        None => suite::Tier::ALL.to_vec(),
    };
    let paths: Vec<Option<&std::path::Path>> = policies.iter().map(|p| p.as_deref()).collect();
    let results = py.allow_threads(|| suite::run_files(&paths, &tiers, &|| {}, &mut |_| {})).map_err(value_error)?;
    Ok(results.json().to_string())
}

/// Writes a slither policy file (continuous, tanh output, no observation
/// normalisation) from an actor trained elsewhere: `weights[l]` is layer
/// l's matrix as PyTorch's `nn.Linear` holds it (out × in), `biases[l]` its
/// bias; hidden layers are ReLU. `extra_json` goes into the header's
/// `extra` (the method and what trained it). `slither navigate --policy`
/// runs the file.
#[pyfunction]
pub fn save_policy(path: PathBuf, weights: Vec<Vec<Vec<f32>>>, biases: Vec<Vec<f32>>, extra_json: &str) -> PyResult<()> {
    if weights.is_empty() || weights.len() != biases.len() {
        return Err(PyValueError::new_err(format!("{} weight matrices but {} biases", weights.len(), biases.len())));
    }
    let mut sizes = vec![weights[0].first().map_or(0, Vec::len)];
    let mut params = Vec::new();
    for (l, (w, b)) in weights.iter().zip(&biases).enumerate() {
        let (out, inp) = (w.len(), *sizes.last().unwrap_or(&0));
        if out == 0 || b.len() != out || w.iter().any(|row| row.len() != inp) {
            return Err(PyValueError::new_err(format!("layer {l}: weight rows must have {inp} entries and the bias {out}")));
        }
        // Ours is in × out, row-major.
        params.extend((0..inp).flat_map(|i| w.iter().map(move |row| row[i])));
        params.extend_from_slice(b);
        sizes.push(out);
    }
    let (obs, act) = (slither_task::OBS_DIM, slither_gait::ACTION_DIM);
    if sizes[0] != obs || sizes.last() != Some(&act) {
        return Err(PyValueError::new_err(format!("a local policy maps {obs} observations to {act} actions, this one {sizes:?}")));
    }
    if params.iter().any(|p| !p.is_finite()) {
        return Err(PyValueError::new_err("the weights must be finite"));
    }
    let extra: serde_json::Value = serde_json::from_str(extra_json).map_err(|e| PyValueError::new_err(format!("extra_json: {e}")))?;
    let actor = slither_learn::Mlp { sizes, output: slither_learn::Output::Tanh, params, layer_norm: false, late_input: None };
    let normalizer = slither_learn::normalizer::Normalizer::new(obs, false);
    Policy::new(&actor, &normalizer, extra).save(&path).map_err(value_error)
}

/// A policy file (`slither train`'s, or the shipped one) as a Python
/// callable: observation (21 floats, or as many as its header's layout
/// has) → action (7 floats).
#[pyclass(module = "slither._core", name = "PolicyFile")]
pub struct PyPolicyFile {
    policy: Policy,
}

#[pymethods]
impl PyPolicyFile {
    #[new]
    #[pyo3(signature = (path = None))]
    fn new(path: Option<PathBuf>) -> PyResult<Self> {
        Ok(PyPolicyFile { policy: load_policy(path.as_deref()).map_err(value_error)? })
    }

    fn __call__(&self, obs: Vec<f32>) -> PyResult<Vec<f32>> {
        let want = self.policy.obs_dim();
        if obs.len() != want {
            return Err(PyValueError::new_err(format!("an observation of this policy has {want} entries, got {}", obs.len())));
        }
        Ok(self.policy.act(&obs))
    }
}

/// A local policy written in Python (Stable-Baselines3, RLlib, anything):
/// `callable(list of 21 floats) -> list of 7 floats in [-1, 1]`. The first
/// error it raises stops the robot (zero action) and is raised when the
/// run ends.
struct PyActor {
    callable: Py<PyAny>,
    error: Mutex<Option<PyErr>>,
}

impl LocalPolicy for PyActor {
    fn act(&self, obs: &[f32]) -> Vec<f32> {
        let rest = vec![0.0; slither_gait::ACTION_DIM];
        if self.error.lock().map(|e| e.is_some()).unwrap_or(true) {
            return rest;
        }
        let result = Python::with_gil(|py| -> PyResult<Vec<f32>> {
            let action: Vec<f32> = self.callable.call1(py, (obs.to_vec(),))?.extract(py)?;
            check_action(&action, slither_gait::ACTION_DIM)?;
            Ok(action)
        });
        match result {
            Ok(action) => action,
            Err(e) => {
                if let Ok(mut slot) = self.error.lock() {
                    *slot = Some(e);
                }
                rest
            }
        }
    }
}

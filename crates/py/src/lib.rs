//! `slither._core`: the Rust envs behind the Python `slither` package.
//! Plain lists cross the boundary; `python/slither/__init__.py` turns them
//! into NumPy arrays and Gymnasium envs.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;
use slither_learn::Env;
use slither_nav::{JointSpaceEnv, LocalNavConfig, LocalNavEnv};

fn check_action(action: &[f32], dim: usize) -> PyResult<()> {
    if action.len() != dim {
        return Err(PyValueError::new_err(format!("action must have {dim} entries, got {}", action.len())));
    }
    if action.iter().any(|a| !a.is_finite()) {
        return Err(PyValueError::new_err("action entries must be finite"));
    }
    Ok(())
}

type StepOut = (Vec<f32>, f32, bool, bool, u32);

fn step_out(s: slither_learn::Step) -> StepOut {
    (s.obs, s.reward, s.terminated, s.truncated, s.successes)
}

/// SPEC §4's local-navigation env (CPG parameters every 2 s).
#[pyclass(module = "slither._core")]
struct LocalNav {
    env: LocalNavEnv,
}

#[pymethods]
impl LocalNav {
    #[new]
    fn new() -> PyResult<Self> {
        let env = LocalNavEnv::new(LocalNavConfig::default()).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(LocalNav { env })
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        self.env.reset(seed)
    }

    fn step(&mut self, action: Vec<f32>) -> PyResult<StepOut> {
        check_action(&action, self.env.act_dim())?;
        Ok(step_out(self.env.step(&action)))
    }

    /// Distance from the robot frame's origin to the goal, m.
    fn distance(&self) -> f64 {
        self.env.distance()
    }
}

/// The joint-space baseline env (11 joint targets at 50 Hz).
#[pyclass(module = "slither._core")]
struct JointSpace {
    env: JointSpaceEnv,
}

#[pymethods]
impl JointSpace {
    #[new]
    fn new() -> PyResult<Self> {
        let env = JointSpaceEnv::new(LocalNavConfig::default()).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(JointSpace { env })
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        self.env.reset(seed)
    }

    fn step(&mut self, action: Vec<f32>) -> PyResult<StepOut> {
        check_action(&action, self.env.act_dim())?;
        Ok(step_out(self.env.step(&action)))
    }
}

/// `n` local-navigation envs stepped together in Rust threads, the GIL released.
#[pyclass(module = "slither._core")]
struct VecLocalNav {
    envs: Vec<LocalNavEnv>,
}

#[pymethods]
impl VecLocalNav {
    #[new]
    fn new(n: usize) -> PyResult<Self> {
        if n == 0 || n > 4096 {
            return Err(PyValueError::new_err(format!("n must be in 1..=4096, got {n}")));
        }
        let env = LocalNavEnv::new(LocalNavConfig::default()).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(VecLocalNav { envs: vec![env; n] })
    }

    fn reset(&mut self, py: Python<'_>, seeds: Vec<u64>) -> PyResult<Vec<Vec<f32>>> {
        if seeds.len() != self.envs.len() {
            return Err(PyValueError::new_err(format!("one seed per env: {} envs, {} seeds", self.envs.len(), seeds.len())));
        }
        let envs = &mut self.envs;
        Ok(py.allow_threads(|| envs.par_iter_mut().zip(seeds).map(|(e, s)| e.reset(s)).collect()))
    }

    fn step(&mut self, py: Python<'_>, actions: Vec<Vec<f32>>) -> PyResult<Vec<StepOut>> {
        if actions.len() != self.envs.len() {
            return Err(PyValueError::new_err(format!("one action per env: {} envs, {} actions", self.envs.len(), actions.len())));
        }
        for a in &actions {
            check_action(a, slither_gait::ACTION_DIM)?;
        }
        let envs = &mut self.envs;
        Ok(py.allow_threads(|| envs.par_iter_mut().zip(actions).map(|(e, a)| step_out(e.step(&a))).collect()))
    }

    fn __len__(&self) -> usize {
        self.envs.len()
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<LocalNav>()?;
    m.add_class::<JointSpace>()?;
    m.add_class::<VecLocalNav>()?;
    m.add("OBS_DIM", slither_nav::OBS_DIM)?;
    Ok(())
}

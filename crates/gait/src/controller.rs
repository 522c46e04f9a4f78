//! The gait layer as the navigator sees it: CPG parameters in, joint torques
//! out. Two CPGs tick at 50 Hz; their outputs are held between ticks and
//! tracked by one PID per joint at every physics step.

use serde::{Deserialize, Serialize};

use crate::cpg::{Cpg, CpgConfig, CpgInput};
use crate::pid::{Pid, PidConfig};
use crate::{CpgParams, GaitError};

/// Gait-layer configuration (SPEC §3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaitConfig {
    /// CPG constants (both CPGs).
    pub cpg: CpgConfig,
    /// Joint PID gains (all joints).
    pub pid: PidConfig,
    /// Phase by which the pitch CPG starts ahead of the yaw CPG, rad
    /// (π/2 gives sidewinding).
    pub pitch_phase_offset_rad: f64,
}

impl Default for GaitConfig {
    fn default() -> Self {
        Self { cpg: CpgConfig::default(), pid: PidConfig::default(), pitch_phase_offset_rad: std::f64::consts::FRAC_PI_2 }
    }
}

impl GaitConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), GaitError> {
        self.cpg.validate()?;
        self.pid.validate()?;
        if !self.pitch_phase_offset_rad.is_finite() {
            return Err(GaitError("pitch_phase_offset_rad must be finite".into()));
        }
        Ok(())
    }
}

/// CPGs + PIDs for a chain whose joints alternate yaw (joint 1, 3, …) and
/// pitch (joint 2, 4, …).
#[derive(Clone, Debug)]
pub struct GaitController {
    config: GaitConfig,
    params: CpgParams,
    yaw: Cpg,
    pitch: Cpg,
    pids: Vec<Pid>,
    target: Vec<f64>,
    target_rate: Vec<f64>,
    torque: Vec<f64>,
    torque_limit_nm: f64,
    until_tick_s: f64,
}

impl GaitController {
    /// A controller for `n_joints` joints, at rest, whose PIDs saturate at
    /// the motors' `torque_limit_nm` (the robot's, N·m).
    pub fn new(config: GaitConfig, n_joints: usize, torque_limit_nm: f64) -> Result<Self, GaitError> {
        config.validate()?;
        crate::check_non_negative("torque_limit_nm", torque_limit_nm)?;
        let n_yaw = n_joints.div_ceil(2);
        let n_pitch = n_joints / 2;
        let yaw = Cpg::new(config.cpg.clone(), n_yaw, 0.0);
        let pitch = Cpg::new(config.cpg.clone(), n_pitch, config.pitch_phase_offset_rad);
        Ok(GaitController {
            config,
            params: CpgParams::REST,
            yaw,
            pitch,
            pids: vec![Pid::default(); n_joints],
            target: vec![0.0; n_joints],
            target_rate: vec![0.0; n_joints],
            torque: vec![0.0; n_joints],
            torque_limit_nm,
            until_tick_s: 0.0,
        })
    }

    /// Sets the CPG parameters; they take effect at the next CPG tick.
    pub fn set_params(&mut self, params: CpgParams) {
        self.params = params;
    }

    /// The motors' torque limit its PIDs saturate at, N·m.
    pub fn torque_limit_nm(&self) -> f64 {
        self.torque_limit_nm
    }

    /// The configuration it was built with.
    pub fn config(&self) -> &GaitConfig {
        &self.config
    }

    /// The parameters in force.
    pub fn params(&self) -> CpgParams {
        self.params
    }

    /// Joint targets currently held (rad), in joint order.
    pub fn targets(&self) -> &[f64] {
        &self.target
    }

    /// The two CPGs (yaw, pitch).
    pub fn cpgs(&self) -> (&Cpg, &Cpg) {
        (&self.yaw, &self.pitch)
    }

    fn tick(&mut self) {
        let p = &self.params;
        let omega = p.omega_rad_per_tick;
        self.yaw.tick(&CpgInput { amplitude: p.amplitude_yaw, omega_rad_per_tick: omega, lag: p.lag_yaw, offset: p.offset_yaw });
        self.pitch.tick(&CpgInput { amplitude: p.amplitude_pitch, omega_rad_per_tick: omega, lag: p.lag_pitch, offset: p.offset_pitch });
        for j in 0..self.target.len() {
            let (cpg, channel) = if j % 2 == 0 { (&self.yaw, j / 2) } else { (&self.pitch, j / 2) };
            self.target[j] = cpg.output(channel);
            self.target_rate[j] = cpg.output_rate(channel, omega);
        }
    }

    /// Joint torques (N·m) for one physics step of `dt_s` from the measured
    /// joint angles and rates; ticks the CPGs every `cpg.dt_s`.
    pub fn torques(&mut self, joint_pos: &[f64], joint_vel: &[f64], dt_s: f64) -> &[f64] {
        if self.until_tick_s <= 1e-9 {
            self.tick();
            self.until_tick_s += self.config.cpg.dt_s;
        }
        self.until_tick_s -= dt_s;
        let pid = &self.config.pid;
        for j in 0..self.torque.len() {
            self.torque[j] =
                self.pids[j].torque(pid, self.torque_limit_nm, self.target[j], self.target_rate[j], joint_pos[j], joint_vel[j], dt_s);
        }
        &self.torque
    }
}

//! Joint PID with anti-windup and torque saturation, run at the physics rate.

use serde::{Deserialize, Serialize};

use crate::{GaitError, check_non_negative};

/// Gains and limits shared by all joints.
///
/// Defaults: tuned on the SPEC robot so the 0.5 rad pitch wave is lifted
/// against gravity and the 1.0 rad yaw wave at 0.8 Hz is tracked within a
/// few degrees without saturating the 10 N·m motors in steady gait.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidConfig {
    /// Proportional gain, N·m/rad.
    pub kp: f64,
    /// Integral gain, N·m/(rad·s).
    pub ki: f64,
    /// Derivative gain on the rate error, N·m·s/rad.
    pub kd: f64,
    /// Largest torque the integral term may contribute, N·m.
    pub integral_limit_nm: f64,
    /// The motor limit as files written before it had one home kept it
    /// here, N·m. The limit is the robot's (`sim.robot.torque_limit_nm`,
    /// handed to [`Pid::torque`]); this copy is read so those files still
    /// load, checked against the robot's where both are known, and never
    /// written.
    #[serde(rename = "torque_limit_nm", skip_serializing)]
    pub legacy_torque_limit_nm: Option<f64>,
}

impl Default for PidConfig {
    fn default() -> Self {
        Self { kp: 30.0, ki: 30.0, kd: 2.0, integral_limit_nm: 2.0, legacy_torque_limit_nm: None }
    }
}

impl PidConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), GaitError> {
        check_non_negative("pid.kp", self.kp)?;
        check_non_negative("pid.ki", self.ki)?;
        check_non_negative("pid.kd", self.kd)?;
        check_non_negative("pid.integral_limit_nm", self.integral_limit_nm)?;
        match self.legacy_torque_limit_nm {
            Some(limit) => check_non_negative("pid.torque_limit_nm", limit),
            None => Ok(()),
        }
    }
}

/// One joint's controller state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pid {
    /// ∫ error dt, rad·s.
    pub integral: f64,
}

impl Pid {
    /// Torque (N·m) for a target angle/rate and the measured angle/rate,
    /// over a step of `dt_s`, saturated at the motor's `limit_nm`. The
    /// integral only grows while the output is not saturated in the same
    /// direction (conditional integration) and is clamped to
    /// `integral_limit_nm`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn torque(&mut self, cfg: &PidConfig, limit_nm: f64, target: f64, target_rate: f64, angle: f64, rate: f64, dt_s: f64) -> f64 {
        let error = target - angle;
        let unsaturated = cfg.kp * error + cfg.ki * self.integral + cfg.kd * (target_rate - rate);
        let saturated = unsaturated.clamp(-limit_nm, limit_nm);
        if saturated == unsaturated || error.signum() != unsaturated.signum() {
            self.integral += error * dt_s;
            if cfg.ki > 0.0 {
                let bound = cfg.integral_limit_nm / cfg.ki;
                self.integral = self.integral.clamp(-bound, bound);
            }
        }
        saturated
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A joint of inertia `inertia` (kg·m²) and viscous friction, driven to a step.
    fn step_response(cfg: &PidConfig, inertia: f64, load_nm: f64) -> (f64, f64) {
        let mut pid = Pid::default();
        let (mut q, mut qd) = (0.0, 0.0);
        let dt = 1e-3;
        let mut peak: f64 = 0.0;
        for _ in 0..5000 {
            let tau = pid.torque(cfg, 10.0, 0.5, 0.0, q, qd, dt);
            qd += dt * (tau - load_nm - 0.01 * qd) / inertia;
            q += dt * qd;
            peak = peak.max(q);
        }
        (peak, q)
    }

    #[test]
    fn step_target_reached_with_bounded_overshoot() {
        let cfg = PidConfig::default();
        // The inertias of one to a few links about a joint, kg·m².
        for inertia in [0.003, 0.01, 0.05] {
            let (peak, last) = step_response(&cfg, inertia, 0.0);
            assert!((last - 0.5).abs() < 1e-3, "settles at target: {last}");
            assert!(peak < 0.5 * 1.15, "overshoot above 15% with I = {inertia}: peak {peak}");
        }
        // Under a constant load the integral removes the steady error.
        let (_, last) = step_response(&cfg, 0.01, 1.0);
        assert!((last - 0.5).abs() < 2e-3, "integral removes load error: {last}");
    }

    #[test]
    fn output_saturates_and_integral_does_not_wind_up() {
        let cfg = PidConfig::default();
        let mut pid = Pid::default();
        for _ in 0..10_000 {
            let tau = pid.torque(&cfg, 10.0, 100.0, 0.0, 0.0, 0.0, 1e-3);
            assert_eq!(tau, 10.0);
        }
        assert!(cfg.ki * pid.integral.abs() <= cfg.integral_limit_nm + 1e-12);
    }
}

//! One central pattern generator (paper eq. 9–11, after Bing et al. 2017):
//!
//! φ̇ = ω + A φ + μ B θ,   r̈ = a (a/4 (R − r) − ṙ),   x = r sin φ + δ
//!
//! with A the chain's coupling Laplacian (rate μ) and B the lag input matrix.
//! The paper's literal B gives a steady-state lag of θ/μ between neighbouring
//! channels; we scale B by μ so that θ *is* the lag (SPEC §3). ω is a phase
//! advance per tick. The offset δ and the lag θ go through the same
//! critically damped filter as the amplitude, so a change of any parameter
//! moves the output smoothly: the paper applies δ directly, which would make
//! the target jump, and feeds θ straight into the phase network, which turns
//! a change of θ into a phase step of μ·dt·Δθ in one tick.

use serde::{Deserialize, Serialize};

use crate::GaitError;
use crate::check_positive;

/// Constants of a CPG.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CpgConfig {
    /// Tick period, s (50 Hz).
    pub dt_s: f64,
    /// Amplitude/offset convergence rate a, 1/s (critically damped).
    pub convergence_rate: f64,
    /// Phase coupling rate μ, 1/s.
    pub coupling_rate: f64,
}

impl Default for CpgConfig {
    fn default() -> Self {
        Self { dt_s: 0.02, convergence_rate: 10.0, coupling_rate: 5.0 }
    }
}

impl CpgConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), GaitError> {
        check_positive("cpg.dt_s", self.dt_s)?;
        check_positive("cpg.convergence_rate", self.convergence_rate)?;
        check_positive("cpg.coupling_rate", self.coupling_rate)?;
        // Explicit integration of the Laplacian coupling needs 4 μ dt < 2.
        if 4.0 * self.coupling_rate * self.dt_s >= 2.0 {
            return Err(GaitError(format!(
                "cpg.coupling_rate × cpg.dt_s = {} must be below 0.5 for a stable phase network",
                self.coupling_rate * self.dt_s
            )));
        }
        Ok(())
    }
}

/// State of one CPG with `n` output channels.
#[derive(Clone, Debug, PartialEq)]
pub struct Cpg {
    config: CpgConfig,
    /// Phases φ, rad.
    pub phase: Vec<f64>,
    /// Amplitudes r, rad.
    pub amplitude: Vec<f64>,
    amplitude_rate: Vec<f64>,
    /// Filtered offset, rad (shared by all channels).
    pub offset: f64,
    offset_rate: f64,
    /// Filtered lag, rad.
    pub lag: f64,
    lag_rate: f64,
    coupling: Vec<f64>,
}

/// The commanded values for one CPG.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CpgInput {
    /// Target amplitude R, rad.
    pub amplitude: f64,
    /// Phase advance per tick ω, rad.
    pub omega_rad_per_tick: f64,
    /// Lag between neighbouring channels θ, rad.
    pub lag: f64,
    /// Offset δ, rad.
    pub offset: f64,
}

impl Cpg {
    /// A CPG at rest with all phases at `phase0` (rad).
    pub fn new(config: CpgConfig, n: usize, phase0: f64) -> Self {
        Cpg {
            config,
            phase: vec![phase0; n],
            amplitude: vec![0.0; n],
            amplitude_rate: vec![0.0; n],
            offset: 0.0,
            offset_rate: 0.0,
            lag: 0.0,
            lag_rate: 0.0,
            coupling: vec![0.0; n],
        }
    }

    /// Advances one tick (semi-implicit Euler) under `input`.
    pub fn tick(&mut self, input: &CpgInput) {
        let n = self.phase.len();
        let dt = self.config.dt_s;
        let mu = self.config.coupling_rate;
        let a = self.config.convergence_rate;
        let filter = |x: &mut f64, rate: &mut f64, target: f64| {
            *rate += dt * a * (a / 4.0 * (target - *x) - *rate);
            *x += dt * *rate;
        };
        filter(&mut self.lag, &mut self.lag_rate, input.lag);
        filter(&mut self.offset, &mut self.offset_rate, input.offset);
        // (A φ + μ B θ)_i with one θ for every neighbour pair.
        for i in 0..n {
            let mut c = 0.0;
            if i > 0 {
                c += self.phase[i - 1] - self.phase[i] - self.lag;
            }
            if i + 1 < n {
                c += self.phase[i + 1] - self.phase[i] + self.lag;
            }
            self.coupling[i] = mu * c;
        }
        for i in 0..n {
            self.phase[i] += input.omega_rad_per_tick + dt * self.coupling[i];
            filter(&mut self.amplitude[i], &mut self.amplitude_rate[i], input.amplitude);
        }
    }

    /// Output of channel i: x = r sin φ + δ, rad.
    #[inline]
    pub fn output(&self, i: usize) -> f64 {
        self.amplitude[i] * self.phase[i].sin() + self.offset
    }

    /// Time derivative of channel i's output between ticks, rad/s, for the
    /// PID's feed-forward (ω/dt + coupling is φ̇).
    pub fn output_rate(&self, i: usize, omega_rad_per_tick: f64) -> f64 {
        let phase_rate = omega_rad_per_tick / self.config.dt_s + self.coupling[i];
        self.amplitude_rate[i] * self.phase[i].sin() + self.amplitude[i] * self.phase[i].cos() * phase_rate + self.offset_rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(amplitude: f64, omega: f64, lag: f64, offset: f64) -> CpgInput {
        CpgInput { amplitude, omega_rad_per_tick: omega, lag, offset }
    }

    fn wrap(x: f64) -> f64 {
        (x + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
    }

    #[test]
    fn converges_to_commanded_amplitude_offset_frequency_and_lag_from_any_start() {
        let target = input(0.8, 0.07, 1.1, -0.05);
        for seed in 0..20u64 {
            let mut cpg = Cpg::new(CpgConfig::default(), 6, 0.0);
            // Deterministic "arbitrary" initial state.
            for i in 0..6 {
                let h = ((seed * 31 + i as u64 * 17) % 97) as f64 / 97.0;
                cpg.phase[i] = 10.0 * (h - 0.5);
                cpg.amplitude[i] = 1.5 * h;
            }
            cpg.offset = 0.1;
            for _ in 0..1500 {
                cpg.tick(&target);
            }
            let before = cpg.phase.clone();
            cpg.tick(&target);
            for i in 0..6 {
                assert!((cpg.amplitude[i] - 0.8).abs() < 1e-6, "amplitude {}", cpg.amplitude[i]);
                assert!((cpg.phase[i] - before[i] - 0.07).abs() < 1e-9, "frequency");
                if i > 0 {
                    // Channel i lags channel i − 1 by θ.
                    assert!((wrap(cpg.phase[i - 1] - cpg.phase[i]) - 1.1).abs() < 1e-6, "lag");
                }
            }
            assert!((cpg.offset + 0.05).abs() < 1e-6, "offset");
        }
    }

    /// Largest per-tick output change while switching every 1 s between
    /// the opposite extremes of every parameter, at CPG period `dt_s`.
    fn worst_change_per_tick(dt_s: f64) -> f64 {
        let config = CpgConfig { dt_s, ..Default::default() };
        let scale = dt_s / 0.02; // same frequency in rad/s at any dt
        let mut cpg = Cpg::new(config, 5, 0.0);
        let a = input(1.5, 0.1 * scale, 3.0, 0.1);
        let b = input(0.0, -0.1 * scale, -3.0, -0.1);
        let ticks_per_s = (1.0 / dt_s).round() as usize;
        let mut last: Vec<f64> = (0..5).map(|i| cpg.output(i)).collect();
        let mut worst: f64 = 0.0;
        for k in 0..8 * ticks_per_s {
            cpg.tick(if (k / ticks_per_s).is_multiple_of(2) { &a } else { &b });
            for i in 0..5 {
                let x = cpg.output(i);
                worst = worst.max((x - last[i]).abs());
                last[i] = x;
            }
        }
        worst
    }

    #[test]
    fn parameter_changes_move_the_output_continuously() {
        // A jump in the target would not shrink with the tick; a continuous
        // output changes by half as much per tick when ticks come twice as often.
        let coarse = worst_change_per_tick(0.02);
        let fine = worst_change_per_tick(0.01);
        assert!(coarse < 0.35, "largest change in one 20 ms tick {coarse} rad");
        assert!(fine < 0.6 * coarse, "per-tick change must scale with dt: {coarse} → {fine}");
    }
}

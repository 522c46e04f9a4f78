//! The range sensor of SPEC §9: a planar ring of beams through the head
//! link, levelled (a gimballed 2-D lidar), cast against the wall boxes and
//! obstacles, not the terrain. Seeded, and deterministic for a seed.

use serde::{Deserialize, Serialize};

use crate::SimError;
use crate::sim::Sim;

/// The sensor's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RangeSensorConfig {
    /// Beams in the ring (SPEC §9: 36, every 10°).
    pub beams: usize,
    /// Field of view, centred on the head's heading, deg (360: all around).
    pub fov_deg: f64,
    /// Closer returns are discarded (the sensor's blind zone), m.
    pub min_range_m: f64,
    /// Farther surfaces give no return, m.
    pub max_range_m: f64,
    /// Scans per second of simulated time, Hz.
    pub rate_hz: f64,
    /// Standard deviation of the range noise at zero range, m …
    pub noise_sigma_m: f64,
    /// … plus this fraction of the range (SPEC §9: σ = 0.01 m + 1 %).
    pub noise_per_m: f64,
    /// Probability that a beam returns nothing.
    pub dropout: f64,
    /// Seed of the noise and dropout.
    pub seed: u64,
}

impl Default for RangeSensorConfig {
    fn default() -> Self {
        RangeSensorConfig {
            beams: 36,
            fov_deg: 360.0,
            min_range_m: 0.05,
            max_range_m: 4.0,
            rate_hz: 10.0,
            noise_sigma_m: 0.01,
            noise_per_m: 0.01,
            dropout: 0.01,
            seed: 0,
        }
    }
}

impl RangeSensorConfig {
    /// Checks every field, naming the first bad one and its allowed range.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |what: String| Err(SimError::Config(format!("range sensor: {what}")));
        if !(1..=4096).contains(&self.beams) {
            return bad(format!("beams must be 1 to 4096, got {}", self.beams));
        }
        if !(self.fov_deg.is_finite() && self.fov_deg > 0.0 && self.fov_deg <= 360.0) {
            return bad(format!("fov_deg must be in (0, 360], got {}", self.fov_deg));
        }
        if !(self.min_range_m.is_finite() && self.min_range_m >= 0.0 && self.max_range_m.is_finite() && self.max_range_m > self.min_range_m)
        {
            return bad(format!("ranges need 0 ≤ min_range_m < max_range_m, finite, got {} and {}", self.min_range_m, self.max_range_m));
        }
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0 && self.rate_hz <= 1000.0) {
            return bad(format!("rate_hz must be in (0, 1000], got {}", self.rate_hz));
        }
        for (name, v) in [("noise_sigma_m", self.noise_sigma_m), ("noise_per_m", self.noise_per_m)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(format!("{name} must be a finite number ≥ 0, got {v}"));
            }
        }
        if !(0.0..=1.0).contains(&self.dropout) {
            return bad(format!("dropout must be in [0, 1], got {}", self.dropout));
        }
        Ok(())
    }

    /// Beam `k`'s angle from the heading, rad (anticlockwise).
    pub fn beam_angle_rad(&self, k: usize) -> f64 {
        let fov = self.fov_deg.to_radians();
        // All around: beams evenly spaced without a duplicate at ±π.
        let step = if self.fov_deg >= 360.0 { fov / self.beams as f64 } else { fov / (self.beams.max(2) - 1) as f64 };
        let first = if self.fov_deg >= 360.0 { -std::f64::consts::PI } else { -0.5 * fov };
        if self.beams == 1 { 0.0 } else { first + k as f64 * step }
    }
}

/// One scan, in the shape of ROS's `sensor_msgs/LaserScan`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scan {
    /// Simulated time of the scan, s.
    pub time_s: f64,
    /// The beams' origin: the head's position in the ground plane, m.
    pub origin: [f64; 2],
    /// Height of the beam plane, m.
    pub height_m: f64,
    /// The head's heading, rad (beam angles are relative to it).
    pub heading_rad: f64,
    /// Each beam's range, m: `f64::INFINITY` when nothing is within
    /// `max_range_m`, `f64::NAN` when the beam dropped out or returned from
    /// inside the blind zone.
    pub ranges_m: Vec<f64>,
}

impl Scan {
    /// Each beam as (world angle, rad; range, m), for `cfg`, the settings
    /// that took the scan.
    pub fn beams<'a>(&'a self, cfg: &'a RangeSensorConfig) -> impl Iterator<Item = (f64, f64)> + 'a {
        self.ranges_m.iter().enumerate().map(|(k, &r)| (self.heading_rad + cfg.beam_angle_rad(k), r))
    }
}

/// The sensor: its settings, its noise stream, and when it scans next.
#[derive(Clone, Debug)]
pub struct RangeSensor {
    cfg: RangeSensorConfig,
    state: u64,
    next_s: f64,
}

impl RangeSensor {
    /// The sensor for `cfg`; refused when a setting is out of range.
    pub fn new(cfg: RangeSensorConfig) -> Result<RangeSensor, SimError> {
        cfg.validate()?;
        Ok(RangeSensor { state: cfg.seed ^ 0x5CA7_7E2D_0000_0001, next_s: 0.0, cfg })
    }

    /// The settings.
    pub fn config(&self) -> &RangeSensorConfig {
        &self.cfg
    }

    /// A scan when one is due at `sim`'s time (at `rate_hz`), else None.
    pub fn poll(&mut self, sim: &Sim) -> Option<Scan> {
        if sim.state.time_s + 1e-12 < self.next_s {
            return None;
        }
        self.next_s = sim.state.time_s + 1.0 / self.cfg.rate_hz;
        Some(self.scan(sim))
    }

    /// A scan now, from the head, levelled.
    pub fn scan(&mut self, sim: &Sim) -> Scan {
        let head = sim.state.head_pos;
        let (_, _, heading_rad) = sim.state.head_rot.euler_angles();
        let ranges_m =
            (0..self.cfg.beams).map(|k| self.beam(sim, [head.x, head.y], head.z, heading_rad + self.cfg.beam_angle_rad(k))).collect();
        Scan { time_s: sim.state.time_s, origin: [head.x, head.y], height_m: head.z, heading_rad, ranges_m }
    }

    fn beam(&mut self, sim: &Sim, origin: [f64; 2], z_m: f64, angle: f64) -> f64 {
        // Every beam draws its noise and dropout, hit or not, so one beam's
        // surroundings never shift another beam's noise.
        let (gaussian, uniform) = (self.gaussian(), self.uniform());
        let c = &self.cfg;
        let true_range = sim.wall_grid().cast_ray(origin, [angle.cos(), angle.sin()], z_m, c.max_range_m);
        match true_range {
            _ if uniform < c.dropout => f64::NAN,
            None => f64::INFINITY,
            Some(r) => {
                let r = r + (c.noise_sigma_m + c.noise_per_m * r) * gaussian;
                if r < c.min_range_m {
                    f64::NAN
                } else if r > c.max_range_m {
                    f64::INFINITY
                } else {
                    r
                }
            }
        }
    }

    /// Uniform in [0, 1) (SplitMix64).
    fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller on two uniforms).
    fn gaussian(&mut self) -> f64 {
        let (u1, u2) = (1.0 - self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

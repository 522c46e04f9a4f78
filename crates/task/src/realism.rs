//! Sensing and actuation as a real robot has them (SPEC §10): IMU noise and
//! bias, an attitude error and a position error in the frame the
//! observation is expressed in, and a latency between a decision and its
//! effect. All zero is the paper's ideal sensing, and then nothing here
//! runs: an ideal run is bit for bit what it was before these existed.

use rand::rngs::SmallRng;
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use slither_sim::{Mat3, Vec3};

/// How far the robot's senses are from the truth (SPEC §10). Each is also
/// a domain-randomisation range (`env.randomize`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Realism {
    /// σ of the noise on each axis of each IMU sample (every 20 ms), m/s².
    pub imu_noise_mps2: f64,
    /// Each axis of the IMU carries a bias drawn per episode, uniform in
    /// ± this, m/s².
    pub imu_bias_mps2: f64,
    /// σ of the error in the attitude of the observation's frame, drawn per
    /// decision, rad (about z for the yaw-only robot frame, about each axis
    /// for the head frame).
    pub attitude_noise_rad: f64,
    /// σ of the error in the position (x and y) of the observation's frame,
    /// the localisation error in the goal displacement, drawn per decision, m.
    pub position_noise_m: f64,
    /// New CPG parameters take effect this long after the decision, ms.
    pub latency_ms: f64,
}

/// The keys of a realism spec and the field each sets.
const KEYS: [&str; 5] = ["imu_noise", "imu_bias", "attitude_noise", "position_noise", "latency_ms"];

impl Realism {
    /// SPEC §10's "realistic": accelerometer σ 0.05 m/s², bias up to
    /// 0.05 m/s², attitude σ 0.02 rad, position σ 0.05 m, latency 50 ms.
    pub fn realistic() -> Realism {
        Realism { imu_noise_mps2: 0.05, imu_bias_mps2: 0.05, attitude_noise_rad: 0.02, position_noise_m: 0.05, latency_ms: 50.0 }
    }

    /// Whether sensing is ideal and actions act at once (the paper's setting).
    pub fn is_ideal(&self) -> bool {
        *self == Realism::default()
    }

    fn values(&self) -> [f64; 5] {
        [self.imu_noise_mps2, self.imu_bias_mps2, self.attitude_noise_rad, self.position_noise_m, self.latency_ms]
    }

    fn set(&mut self, key: &str, value: f64) -> Result<(), String> {
        let field = match key {
            "imu_noise" => &mut self.imu_noise_mps2,
            "imu_bias" => &mut self.imu_bias_mps2,
            "attitude_noise" => &mut self.attitude_noise_rad,
            "position_noise" => &mut self.position_noise_m,
            "latency_ms" => &mut self.latency_ms,
            other => return Err(format!("unknown realism key {other} (known: {})", KEYS.join(", "))),
        };
        *field = value;
        Ok(())
    }

    /// Each value finite and ≥ 0, the latency under `decision_s`, naming
    /// the first that is not.
    pub fn validate(&self, decision_s: f64) -> Result<(), String> {
        for (key, v) in KEYS.iter().zip(self.values()) {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("realism {key} must be a finite number ≥ 0, got {v}"));
            }
        }
        if self.latency_ms >= decision_s * 1e3 {
            return Err(format!("realism latency_ms must be below the {} ms decision period, got {}", decision_s * 1e3, self.latency_ms));
        }
        Ok(())
    }
}

impl std::str::FromStr for Realism {
    type Err = String;

    /// `ideal`, `realistic`, or `KEY=V,…` (keys `imu_noise`, `imu_bias`,
    /// `attitude_noise`, `position_noise`, `latency_ms`), optionally after
    /// `realistic,` to change some of its values.
    fn from_str(text: &str) -> Result<Realism, String> {
        let mut realism = Realism::default();
        for (k, part) in text.split(',').map(str::trim).enumerate() {
            match part {
                "ideal" if k == 0 => {}
                "realistic" if k == 0 => realism = Realism::realistic(),
                _ => {
                    let (key, value) =
                        part.split_once('=').ok_or_else(|| format!("ideal, realistic or KEY=V,… ({}), got '{part}'", KEYS.join(", ")))?;
                    let v = value.trim().parse::<f64>().map_err(|_| format!("a number for {key}, got '{value}'"))?;
                    realism.set(key.trim(), v)?;
                }
            }
        }
        Ok(realism)
    }
}

impl std::fmt::Display for Realism {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_ideal() {
            return f.write_str("ideal");
        }
        let parts: Vec<String> = KEYS.iter().zip(self.values()).filter(|(_, v)| *v != 0.0).map(|(k, v)| format!("{k}={v}")).collect();
        f.write_str(&parts.join(","))
    }
}

/// The errors of one robot's senses in one episode: the IMU's bias, this
/// decision's pose error, and the generator that draws them.
#[derive(Clone, Debug)]
pub struct SensingErrors {
    realism: Realism,
    rng: SmallRng,
    imu_bias: Vec3,
    /// Added to the observation frame's origin, m.
    position_error: Vec3,
    /// Turns the observation frame (world → world).
    attitude_error: Mat3,
    /// The frame has roll and pitch (the head's): its attitude error turns
    /// it about every axis, not about z alone.
    tilt: bool,
}

impl SensingErrors {
    /// The errors of an episode seeded `seed`: its IMU bias, and the pose
    /// error of its first observation, for a frame with roll and pitch
    /// (`tilt`) or a level one.
    pub fn new(realism: &Realism, seed: u64, tilt: bool) -> SensingErrors {
        let mut rng = SmallRng::seed_from_u64(seed ^ 0x5E_45E5);
        let b = realism.imu_bias_mps2;
        let mut bias = || if b > 0.0 { rng.random_range(-b..=b) } else { 0.0 };
        let imu_bias = Vec3::new(bias(), bias(), bias());
        let mut errors = SensingErrors {
            realism: realism.clone(),
            rng,
            imu_bias,
            position_error: Vec3::zeros(),
            attitude_error: Mat3::identity(),
            tilt,
        };
        errors.next_decision();
        errors
    }

    /// The settings.
    pub fn realism(&self) -> &Realism {
        &self.realism
    }

    fn gaussian(&mut self) -> f64 {
        self.rng.sample(StandardNormal)
    }

    /// One IMU sample as the sensor reports it.
    pub fn imu_sample(&mut self, specific_force: Vec3) -> Vec3 {
        let sigma = self.realism.imu_noise_mps2;
        let noise = if sigma > 0.0 { Vec3::new(self.gaussian(), self.gaussian(), self.gaussian()) * sigma } else { Vec3::zeros() };
        specific_force + self.imu_bias + noise
    }

    /// Draws the pose error of the next observation.
    pub fn next_decision(&mut self) {
        let tilt = self.tilt;
        let (p, a) = (self.realism.position_noise_m, self.realism.attitude_noise_rad);
        self.position_error = if p > 0.0 { Vec3::new(self.gaussian() * p, self.gaussian() * p, 0.0) } else { Vec3::zeros() };
        self.attitude_error = if a == 0.0 {
            Mat3::identity()
        } else {
            let axis = if tilt {
                Vec3::new(self.gaussian(), self.gaussian(), self.gaussian()) * a
            } else {
                Vec3::new(0.0, 0.0, self.gaussian() * a)
            };
            nalgebra::Rotation3::new(axis).into_inner()
        };
    }

    /// The frame (origin, rotation frame → world) as the robot believes it.
    pub fn observed(&self, origin: Vec3, rot: Mat3) -> (Vec3, Mat3) {
        (origin + self.position_error, self.attitude_error * rot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_print_and_check() {
        assert!("ideal".parse::<Realism>().unwrap().is_ideal());
        assert_eq!("realistic".parse::<Realism>().unwrap(), Realism::realistic());
        let r: Realism = "realistic, latency_ms=20".parse().unwrap();
        assert_eq!(r, Realism { latency_ms: 20.0, ..Realism::realistic() });
        let r: Realism = "imu_noise=0.1,position_noise=0.2".parse().unwrap();
        assert_eq!(r.to_string(), "imu_noise=0.1,position_noise=0.2");
        assert_eq!(r.to_string().parse::<Realism>().unwrap(), r);
        assert!("noisy".parse::<Realism>().unwrap_err().contains("ideal, realistic or KEY=V"));
        assert!("colour=3".parse::<Realism>().unwrap_err().contains("unknown realism key colour"));
        assert!("latency_ms=soon".parse::<Realism>().unwrap_err().contains("a number for latency_ms"));
        let e = Realism { imu_noise_mps2: -0.1, ..Realism::default() }.validate(2.0).unwrap_err();
        assert!(e.contains("imu_noise must be a finite number ≥ 0, got -0.1"), "{e}");
        let e = Realism { attitude_noise_rad: f64::NAN, ..Realism::default() }.validate(2.0).unwrap_err();
        assert!(e.contains("attitude_noise"), "{e}");
        let e = Realism { latency_ms: 2000.0, ..Realism::default() }.validate(2.0).unwrap_err();
        assert!(e.contains("below the 2000 ms decision period"), "{e}");
        assert!(Realism::realistic().validate(2.0).is_ok());
    }

    #[test]
    fn the_bias_is_one_per_episode_and_the_noise_has_its_sigma() {
        let cfg = Realism { imu_noise_mps2: 0.2, imu_bias_mps2: 0.05, ..Realism::default() };
        let mut errors = SensingErrors::new(&cfg, 3, false);
        let bias = errors.imu_bias;
        assert!(bias.iter().all(|b| b.abs() <= 0.05) && bias.norm() > 0.0);
        assert_ne!(SensingErrors::new(&cfg, 4, false).imu_bias, bias, "another episode, another bias");
        let samples: Vec<Vec3> = (0..20_000).map(|_| errors.imu_sample(Vec3::zeros()) - bias).collect();
        let n = samples.len() as f64;
        for axis in 0..3 {
            let mean = samples.iter().map(|s| s[axis]).sum::<f64>() / n;
            let std = (samples.iter().map(|s| (s[axis] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            assert!((std / 0.2 - 1.0).abs() < 0.03 && mean.abs() < 0.01, "axis {axis}: σ {std}, mean {mean}");
        }
    }

    #[test]
    fn pose_errors_have_their_sigma_and_the_yaw_frame_stays_level() {
        let cfg = Realism { attitude_noise_rad: 0.02, position_noise_m: 0.05, ..Realism::default() };
        let mut errors = SensingErrors::new(&cfg, 1, false);
        let (mut dx, mut yaw) = (Vec::new(), Vec::new());
        for _ in 0..10_000 {
            errors.next_decision();
            let (o, r) = errors.observed(Vec3::zeros(), Mat3::identity());
            assert_eq!(o.z, 0.0);
            assert!((r[(2, 2)] - 1.0).abs() < 1e-12, "about z only");
            dx.push(o.x);
            yaw.push(r[(1, 0)].atan2(r[(0, 0)]));
        }
        let sd = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        assert!((sd(&dx) / 0.05 - 1.0).abs() < 0.04 && (sd(&yaw) / 0.02 - 1.0).abs() < 0.04, "{} {}", sd(&dx), sd(&yaw));
    }
}

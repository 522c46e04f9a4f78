//! Domain randomisation of training episodes (SPEC §8).

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use slither_sim::{SimConfig, TerrainSpec};

use crate::realism::Realism;

/// Domain randomisation (SPEC §8): each training episode draws its robot
/// and its ground from these ranges, with the episode's seed. Everything
/// off (no range, no terrains) by default; evaluations always run the
/// nominal task. A range reads and writes as `[min, max]`, or `[]` for
/// none (so a file can switch off a range its defaults have).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DomainRandomization {
    /// Multiplies the ground's static and Coulomb friction: [min, max].
    #[serde(with = "range")]
    pub friction_scale: Option<[f64; 2]>,
    /// Multiplies every link's mass (one factor per episode): [min, max].
    #[serde(with = "range")]
    pub mass_scale: Option<[f64; 2]>,
    /// Motor torque limit, N·m (the robot's, which the simulator clamps at
    /// and the PIDs saturate at): [min, max].
    #[serde(with = "range")]
    pub torque_limit_nm: Option<[f64; 2]>,
    /// Terrains (SPEC §8); each episode takes one, uniformly, with its
    /// own seed. Empty: the task's own `sim.terrain`.
    pub terrains: Vec<TerrainSpec>,
    /// SPEC §10's realism, each drawn per episode over the task's own
    /// (`env.realism`): IMU noise σ, m/s²: [min, max].
    #[serde(with = "range", skip_serializing_if = "Option::is_none")]
    pub imu_noise_mps2: Option<[f64; 2]>,
    /// IMU bias bound, m/s²: [min, max].
    #[serde(with = "range", skip_serializing_if = "Option::is_none")]
    pub imu_bias_mps2: Option<[f64; 2]>,
    /// Attitude error σ, rad: [min, max].
    #[serde(with = "range", skip_serializing_if = "Option::is_none")]
    pub attitude_noise_rad: Option<[f64; 2]>,
    /// Position error σ, m: [min, max].
    #[serde(with = "range", skip_serializing_if = "Option::is_none")]
    pub position_noise_m: Option<[f64; 2]>,
    /// Action latency, ms: [min, max].
    #[serde(with = "range", skip_serializing_if = "Option::is_none")]
    pub latency_ms: Option<[f64; 2]>,
}

impl DomainRandomization {
    /// The shipped recipe's: friction ×0.8–1.2, link masses ×0.9–1.1,
    /// motor limit 9–11 N·m, and a terrain mix of flat ground (twice), rough
    /// ground (σ 3 and 5 cm), friction patches and 5° and 10° slopes.
    pub fn shipped() -> DomainRandomization {
        DomainRandomization {
            friction_scale: Some([0.8, 1.2]),
            mass_scale: Some([0.9, 1.1]),
            torque_limit_nm: Some([9.0, 11.0]),
            terrains: ["flat", "flat", "rough:0.03", "rough:0.05", "patches:0.3-1.0", "slope:5", "slope:10"]
                .map(|spec| spec.parse().expect("the shipped terrains parse"))
                .to_vec(),
            ..DomainRandomization::default()
        }
    }

    /// The realism ranges, by key.
    fn realism_ranges(&self) -> [(&'static str, Option<[f64; 2]>); 5] {
        [
            ("imu_noise_mps2", self.imu_noise_mps2),
            ("imu_bias_mps2", self.imu_bias_mps2),
            ("attitude_noise_rad", self.attitude_noise_rad),
            ("position_noise_m", self.position_noise_m),
            ("latency_ms", self.latency_ms),
        ]
    }

    /// Whether the robot or the ground is randomised (the episode's robot is
    /// then built anew).
    pub fn changes_the_robot(&self) -> bool {
        self.friction_scale.is_some() || self.mass_scale.is_some() || self.torque_limit_nm.is_some() || !self.terrains.is_empty()
    }

    /// The realism of the episode with `seed`: `base`, with each value that
    /// has a range drawn from it.
    pub fn draw_realism(&self, base: &Realism, seed: u64) -> Realism {
        let mut realism = base.clone();
        if self.realism_ranges().iter().all(|(_, r)| r.is_none()) {
            return realism;
        }
        let mut rng = StdRng::seed_from_u64(seed ^ 0x4EA1_1574);
        let mut pick = |r: Option<[f64; 2]>, v: &mut f64| {
            if let Some([a, b]) = r {
                *v = if b > a { rng.random_range(a..=b) } else { a };
            }
        };
        pick(self.imu_noise_mps2, &mut realism.imu_noise_mps2);
        pick(self.imu_bias_mps2, &mut realism.imu_bias_mps2);
        pick(self.attitude_noise_rad, &mut realism.attitude_noise_rad);
        pick(self.position_noise_m, &mut realism.position_noise_m);
        pick(self.latency_ms, &mut realism.latency_ms);
        realism
    }

    /// Whether anything is randomised.
    pub fn is_off(&self) -> bool {
        !self.changes_the_robot() && self.realism_ranges().iter().all(|(_, r)| r.is_none())
    }

    /// Checks the ranges and specs, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        for (name, range, low) in [
            ("friction_scale", self.friction_scale, 0.0),
            ("mass_scale", self.mass_scale, 0.0),
            ("torque_limit_nm", self.torque_limit_nm, 0.0),
        ] {
            if let Some([a, b]) = range
                && !(a.is_finite() && b.is_finite() && a > low && a <= b)
            {
                return Err(format!("env.randomize.{name} must be [min, max] with 0 < min ≤ max, got [{a}, {b}]"));
            }
        }
        for (name, range) in self.realism_ranges() {
            if let Some([a, b]) = range
                && !(a.is_finite() && b.is_finite() && a >= 0.0 && a <= b)
            {
                return Err(format!("env.randomize.{name} must be [min, max] with 0 ≤ min ≤ max, got [{a}, {b}]"));
            }
        }
        Ok(())
    }

    /// The robot and ground of the episode with `seed`.
    pub fn draw(&self, sim: &SimConfig, seed: u64) -> SimConfig {
        let mut rng = StdRng::seed_from_u64(seed ^ 0xD0_4A1D);
        let mut pick = |r: Option<[f64; 2]>| r.map(|[a, b]| if b > a { rng.random_range(a..=b) } else { a });
        let mut sim = sim.clone();
        if let Some(f) = pick(self.friction_scale) {
            sim.ground.mu_static *= f;
            sim.ground.mu_coulomb *= f;
        }
        if let Some(m) = pick(self.mass_scale) {
            sim.robot.link_mass_kg *= m;
            sim.robot.end_mass_kg *= m;
        }
        if let Some(t) = pick(self.torque_limit_nm) {
            sim.robot.torque_limit_nm = t;
        }
        if !self.terrains.is_empty() {
            sim.terrain = self.terrains[rng.random_range(0..self.terrains.len())].clone();
            sim.terrain_seed = seed;
        }
        sim
    }
}

/// A range as `[min, max]`, none as `[]` (and, in files written before
/// 0.2.0, as JSON `null`).
mod range {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(range: &Option<[f64; 2]>, serializer: S) -> Result<S::Ok, S::Error> {
        let values: &[f64] = match range {
            Some(r) => r,
            None => &[],
        };
        serializer.collect_seq(values)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<[f64; 2]>, D::Error> {
        match Option::<Vec<f64>>::deserialize(deserializer)?.as_deref() {
            None | Some([]) => Ok(None),
            Some(&[min, max]) => Ok(Some([min, max])),
            Some(other) => Err(serde::de::Error::custom(format!("a range is [min, max], or [] for none; got {other:?}"))),
        }
    }
}

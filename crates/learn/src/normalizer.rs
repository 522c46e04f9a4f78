//! Running mean and variance of observations (Welford), applied as
//! (x − mean)/std clipped to ±5 so no input dominates the first layer.

use serde::{Deserialize, Serialize};

/// Clip of normalised inputs.
pub const CLIP: f32 = 5.0;

/// Per-entry observation statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalizer {
    /// Running mean.
    pub mean: Vec<f64>,
    /// Running sum of squared deviations (Welford's M2).
    pub m2: Vec<f64>,
    /// Observations seen.
    pub count: f64,
    /// When false, `normalize` is the identity (statistics are still kept).
    pub enabled: bool,
}

impl Normalizer {
    /// Statistics for `dim` entries, none seen yet.
    pub fn new(dim: usize, enabled: bool) -> Normalizer {
        Normalizer { mean: vec![0.0; dim], m2: vec![0.0; dim], count: 0.0, enabled }
    }

    /// Adds one observation.
    pub fn observe(&mut self, x: &[f32]) {
        self.count += 1.0;
        for ((m, s), &v) in self.mean.iter_mut().zip(self.m2.iter_mut()).zip(x) {
            let d = v as f64 - *m;
            *m += d / self.count;
            *s += d * (v as f64 - *m);
        }
    }

    /// Standard deviation of each entry (1 until two observations are seen;
    /// never below 1e-3 so a constant entry does not blow up).
    pub fn std(&self) -> Vec<f64> {
        self.m2.iter().map(|&s| if self.count < 2.0 { 1.0 } else { (s / self.count).sqrt().max(1e-3) }).collect()
    }

    /// Whether `normalize` changes anything.
    pub fn active(&self) -> bool {
        self.enabled && self.count >= 2.0
    }

    /// Normalises `x` in place (in f32, exactly as a saved policy does).
    pub fn normalize(&self, x: &mut [f32]) {
        if self.active() {
            let mean: Vec<f32> = self.mean.iter().map(|&m| m as f32).collect();
            let std: Vec<f32> = self.std().iter().map(|&s| s as f32).collect();
            apply(x, &mean, &std);
        }
    }
}

/// (x − mean)/std, clipped to ±[`CLIP`], in place.
pub fn apply(x: &mut [f32], mean: &[f32], std: &[f32]) {
    for ((v, m), s) in x.iter_mut().zip(mean).zip(std) {
        *v = ((*v - m) / s).clamp(-CLIP, CLIP);
    }
}

//! Adam (Kingma & Ba 2015) over a flat parameter slice.

/// Adam's state for one parameter vector.
#[derive(Clone, Debug)]
pub struct Adam {
    /// Step size.
    pub lr: f32,
    /// Decay of the first-moment estimate.
    pub beta1: f32,
    /// Decay of the second-moment estimate.
    pub beta2: f32,
    /// Added to the root of the second moment so steps stay bounded.
    pub eps: f32,
    m: Vec<f32>,
    v: Vec<f32>,
    t: i32,
}

impl Adam {
    /// State for `n` parameters with the usual defaults (β = 0.9, 0.999; ε = 1e-8).
    pub fn new(n: usize, lr: f32) -> Adam {
        Adam { lr, beta1: 0.9, beta2: 0.999, eps: 1e-8, m: vec![0.0; n], v: vec![0.0; n], t: 0 }
    }

    /// The moment estimates and step count, for checkpoints.
    pub fn state(&self) -> (&[f32], &[f32], i32) {
        (&self.m, &self.v, self.t)
    }

    /// Restores what [`Adam::state`] returned.
    pub fn set_state(&mut self, m: &[f32], v: &[f32], t: i32) -> Result<(), String> {
        if m.len() != self.m.len() || v.len() != self.v.len() {
            return Err(format!("optimiser state for {} parameters, expected {}", m.len(), self.m.len()));
        }
        self.m.copy_from_slice(m);
        self.v.copy_from_slice(v);
        self.t = t;
        Ok(())
    }

    /// One update of `params` along `-grad`.
    pub fn step(&mut self, params: &mut [f32], grad: &[f32]) {
        assert_eq!(params.len(), self.m.len(), "Adam was built for {} parameters", self.m.len());
        assert_eq!(grad.len(), params.len(), "gradient and parameters differ in length");
        self.t += 1;
        let (b1, b2) = (self.beta1, self.beta2);
        // Bias corrections folded into the step size.
        let step = self.lr * (1.0 - b2.powi(self.t)).sqrt() / (1.0 - b1.powi(self.t));
        for ((p, &g), (m, v)) in params.iter_mut().zip(grad).zip(self.m.iter_mut().zip(self.v.iter_mut())) {
            *m = b1 * *m + (1.0 - b1) * g;
            *v = b2 * *v + (1.0 - b2) * g * g;
            *p -= step * *m / (v.sqrt() + self.eps);
        }
    }
}

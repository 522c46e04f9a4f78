//! A small f32 multi-layer perceptron with hand-written backprop.
//!
//! Parameters live in one flat vector (layer by layer: weights, then biases)
//! so the optimiser, target-network updates and checkpoints all work on one
//! slice. Weights are stored `in × out` row-major, so a batch forward pass is
//! one `sgemm` per layer: `Y = X · W + b` with `X` of shape `batch × in`.
//!
//! Optionally each hidden layer is layer-normalised before its ReLU (Ba et
//! al. 2016), `y = relu(γ·(z − μ)/σ + β)` per row: RLPD (Ball et al. 2023)
//! found this keeps a critic from extrapolating wildly to actions its data
//! does not cover. The gains and shifts follow every linear parameter in
//! `params`, so a network's linear layout is the same with or without them.
//!
//! Optionally the last inputs of a row join later ([`LateInput`]): the DDPG
//! paper's critic reads the observation alone in its first layer and the
//! action from the second on. Rows still arrive whole, `[early | late]`, and
//! the input gradient comes back in that layout.

use rand::RngExt;
use rand::rngs::StdRng;
use serde::{Deserialize, Serialize};

/// The activation of the output layer (hidden layers are ReLU).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Output {
    /// No squashing (critics).
    Linear,
    /// tanh, so outputs lie in (-1, 1) (actors).
    Tanh,
}

/// The last `width` inputs of each row skip the layers before `layer` and
/// join that layer's input, after the previous layer's activations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LateInput {
    /// The layer whose input they join (1 = after the first hidden layer).
    pub layer: usize,
    /// How many of the row's inputs, counted from its end.
    pub width: usize,
}

/// An MLP: `sizes[0]` inputs, ReLU hidden layers, `sizes.last()` outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp {
    /// Layer widths, input first.
    pub sizes: Vec<usize>,
    /// Output activation.
    pub output: Output,
    /// All parameters, layer by layer: `W` (in × out, row-major) then `b`
    /// (out); then, with `layer_norm`, γ and β of each hidden layer. With a
    /// [`LateInput`], layer 0's `W` has only the early inputs' rows and the
    /// joining layer's has the previous activations' rows, then the late
    /// inputs'.
    pub params: Vec<f32>,
    /// Layer-normalise hidden layers.
    pub layer_norm: bool,
    /// Inputs that join after the first layer (`None`: all enter layer 0).
    pub late_input: Option<LateInput>,
}

/// Per-layer activations of the last batch forward pass, kept for backprop.
/// Reused between calls so training allocates nothing per update.
#[derive(Clone, Debug, Default)]
pub struct Cache {
    /// `acts[0]` is the input; `acts[l]` the output of layer `l`.
    acts: Vec<Vec<f32>>,
    /// Scratch gradients w.r.t. each layer's output.
    grad: Vec<Vec<f32>>,
    /// Layer norm: the normalised pre-activations ẑ of each hidden layer …
    normed: Vec<Vec<f32>>,
    /// … and 1/σ of each row.
    inv_std: Vec<Vec<f32>>,
    /// With a late input: `[activations | late inputs]`, the joining layer's input …
    joined: Vec<f32>,
    /// … and the gradient w.r.t. it.
    joined_grad: Vec<f32>,
    /// With a late input: the gradient w.r.t. the early inputs, kept so that
    /// the input gradient's two buffers are reused, not reallocated.
    early_grad: Vec<f32>,
    batch: usize,
}

/// Added to the variance before the square root.
const LN_EPS: f32 = 1e-5;

impl Cache {
    /// The network's output from the last forward pass (`batch × out`).
    pub fn output(&self) -> &[f32] {
        self.acts.last().map(|v| v.as_slice()).unwrap_or(&[])
    }

    /// The gradient w.r.t. the input from the last backward pass (`batch × in`).
    pub fn input_grad(&self) -> &[f32] {
        self.grad.first().map(|v| v.as_slice()).unwrap_or(&[])
    }
}

/// `C = A · B` for row-major `A` (m × k) and `B` (k × n), with arbitrary
/// strides so transposes cost nothing; `beta` = 1 accumulates into `C`.
#[allow(clippy::too_many_arguments)]
fn gemm(m: usize, k: usize, n: usize, a: &[f32], rsa: isize, csa: isize, b: &[f32], rsb: isize, csb: isize, c: &mut [f32], beta: f32) {
    debug_assert!(c.len() >= m * n);
    // SAFETY: the strides describe matrices that lie inside the given slices
    // (checked by the callers' shapes and the debug assertion above).
    unsafe {
        matrixmultiply::sgemm(m, k, n, 1.0, a.as_ptr(), rsa, csa, b.as_ptr(), rsb, csb, beta, c.as_mut_ptr(), n as isize, 1);
    }
}

impl Mlp {
    /// A network with PyTorch's default initialisation (uniform ±1/√fan_in),
    /// except the last layer's weights, drawn in ±`last_layer_scale` as in the
    /// DDPG paper so initial outputs are near zero.
    pub fn new(sizes: &[usize], output: Output, last_layer_scale: f32, rng: &mut StdRng) -> Mlp {
        Self::with_late_input(sizes, None, output, last_layer_scale, rng)
    }

    /// [`Mlp::new`] with the last inputs joining at a later layer. Panics
    /// unless `late.layer` is a layer after the first and `late.width` leaves
    /// at least one early input.
    pub fn with_late_input(sizes: &[usize], late: Option<LateInput>, output: Output, last_layer_scale: f32, rng: &mut StdRng) -> Mlp {
        assert!(sizes.len() >= 2 && sizes.iter().all(|&s| s > 0), "an MLP needs at least input and output sizes, all > 0");
        if let Some(LateInput { layer, width }) = late {
            assert!((1..sizes.len() - 1).contains(&layer), "a late input joins a layer after the first, got layer {layer}");
            assert!((1..sizes[0]).contains(&width), "a late input must leave an early input, got {width} of {}", sizes[0]);
        }
        let mut net = Mlp { sizes: sizes.to_vec(), output, params: Vec::new(), layer_norm: false, late_input: late };
        net.params.reserve(net.linear_param_count());
        for l in 0..sizes.len() - 1 {
            let (fan_in, fan_out) = (net.fan_in(l), sizes[l + 1]);
            let bound = 1.0 / (fan_in as f32).sqrt();
            let w_bound = if l + 2 == sizes.len() { last_layer_scale.min(bound) } else { bound };
            net.params.extend((0..fan_in * fan_out).map(|_| rng.random_range(-w_bound..=w_bound)));
            net.params.extend((0..fan_out).map(|_| rng.random_range(-bound..=bound)));
        }
        net
    }

    /// Inputs of layer `l`'s weights: fewer at layer 0 and more at the
    /// joining layer when some inputs join late.
    fn fan_in(&self, l: usize) -> usize {
        match self.late_input {
            Some(late) if l == 0 => self.sizes[0] - late.width,
            Some(late) if l == late.layer => self.sizes[l] + late.width,
            _ => self.sizes[l],
        }
    }

    /// Weights and biases of every layer (the parameters before any γ, β).
    fn linear_param_count(&self) -> usize {
        (0..self.sizes.len() - 1).map(|l| self.fan_in(l) * self.sizes[l + 1] + self.sizes[l + 1]).sum()
    }

    /// The network with layer norm on its hidden layers (γ = 1, β = 0).
    pub fn with_layer_norm(mut self) -> Mlp {
        if !self.layer_norm {
            let hidden = self.sizes.len() - 2;
            for l in 0..hidden {
                let n = self.sizes[l + 1];
                self.params.extend(std::iter::repeat_n(1.0, n).chain(std::iter::repeat_n(0.0, n)));
            }
            self.layer_norm = true;
        }
        self
    }

    /// Offset of γ of hidden layer `l` in `params` (β follows it).
    fn ln_offset(&self, l: usize) -> usize {
        // After every linear parameter and the γ, β of the hidden layers before `l`.
        self.linear_param_count() + 2 * self.sizes[1..=l].iter().sum::<usize>()
    }

    /// Number of parameters of a network with these layer widths (no late
    /// input, no layer norm).
    pub fn param_count(sizes: &[usize]) -> usize {
        sizes.windows(2).map(|w| w[0] * w[1] + w[1]).sum()
    }

    /// Inputs.
    pub fn input_dim(&self) -> usize {
        self.sizes[0]
    }

    /// Outputs.
    pub fn output_dim(&self) -> usize {
        *self.sizes.last().unwrap_or(&0)
    }

    /// (offset of W, offset of b) of layer `l` in `params`.
    fn offsets(&self, l: usize) -> (usize, usize) {
        let w = (0..l).map(|j| self.fan_in(j) * self.sizes[j + 1] + self.sizes[j + 1]).sum::<usize>();
        (w, w + self.fan_in(l) * self.sizes[l + 1])
    }

    /// Forward pass over `batch` rows of `input`, keeping activations in `cache`.
    pub fn forward<'c>(&self, input: &[f32], batch: usize, cache: &'c mut Cache) -> &'c [f32] {
        assert_eq!(input.len(), batch * self.input_dim(), "input must be batch × {} values", self.input_dim());
        let layers = self.sizes.len() - 1;
        cache.acts.resize_with(layers + 1, Vec::new);
        cache.batch = batch;
        cache.acts[0].clear();
        cache.acts[0].extend_from_slice(input);
        for l in 0..layers {
            let (n_in, n_out) = (self.fan_in(l), self.sizes[l + 1]);
            let (wo, bo) = self.offsets(l);
            let (w, b) = (&self.params[wo..bo], &self.params[bo..bo + n_out]);
            let (before, after) = cache.acts.split_at_mut(l + 1);
            // Layer 0 reads the early columns of each row; the joining layer
            // reads the previous activations with the late columns after them.
            let (x, row_stride) = match self.late_input {
                Some(late) if l == late.layer => {
                    cache.joined.clear();
                    let early = self.sizes[0] - late.width;
                    for (h, row) in before[l].chunks_exact(self.sizes[l]).zip(before[0].chunks_exact(self.sizes[0])) {
                        cache.joined.extend_from_slice(h);
                        cache.joined.extend_from_slice(&row[early..]);
                    }
                    (&cache.joined[..], n_in)
                }
                _ => (&before[l][..], self.sizes[l]),
            };
            let y = &mut after[0];
            y.clear();
            for _ in 0..batch {
                y.extend_from_slice(b);
            }
            gemm(batch, n_in, n_out, x, row_stride as isize, 1, w, n_out as isize, 1, y, 1.0);
            if l + 1 < layers && self.layer_norm {
                let g = self.ln_offset(l);
                let (gain, shift) = (&self.params[g..g + n_out], &self.params[g + n_out..g + 2 * n_out]);
                cache.normed.resize_with(layers, Vec::new);
                cache.inv_std.resize_with(layers, Vec::new);
                let (normed, inv_std) = (&mut cache.normed[l], &mut cache.inv_std[l]);
                normed.clear();
                inv_std.clear();
                for row in y.chunks_exact_mut(n_out) {
                    let mean = row.iter().sum::<f32>() / n_out as f32;
                    let var = row.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / n_out as f32;
                    let inv = 1.0 / (var + LN_EPS).sqrt();
                    inv_std.push(inv);
                    for (k, v) in row.iter_mut().enumerate() {
                        let z = (*v - mean) * inv;
                        normed.push(z);
                        *v = (gain[k] * z + shift[k]).max(0.0);
                    }
                }
            } else if l + 1 < layers {
                y.iter_mut().for_each(|v| *v = v.max(0.0));
            } else if self.output == Output::Tanh {
                y.iter_mut().for_each(|v| *v = v.tanh());
            }
        }
        cache.output()
    }

    /// Backward pass for the batch last run through `forward` with this
    /// `cache`: given dLoss/dOutput, accumulates dLoss/dParams into
    /// `param_grad` (when given) and leaves dLoss/dInput in the cache
    /// ([`Cache::input_grad`]).
    pub fn backward(&self, cache: &mut Cache, output_grad: &[f32], param_grad: Option<&mut [f32]>) {
        self.backward_with(cache, output_grad, param_grad, true)
    }

    /// [`Mlp::backward`], skipping dLoss/dInput (one matrix product) when
    /// `input_grad` is false: a parameter update does not need it.
    pub fn backward_with(&self, cache: &mut Cache, output_grad: &[f32], mut param_grad: Option<&mut [f32]>, input_grad: bool) {
        let layers = self.sizes.len() - 1;
        let batch = cache.batch;
        assert_eq!(output_grad.len(), batch * self.output_dim(), "output gradient must be batch × {}", self.output_dim());
        if let Some(g) = param_grad.as_deref() {
            assert_eq!(g.len(), self.params.len(), "parameter gradient has the wrong length");
        }
        cache.grad.resize_with(layers + 1, Vec::new);
        let mut upstream = std::mem::take(&mut cache.grad[layers]);
        upstream.clear();
        upstream.extend_from_slice(output_grad);
        for l in (0..layers).rev() {
            let (n_in, n_out) = (self.fan_in(l), self.sizes[l + 1]);
            let y = &cache.acts[l + 1];
            // Through the activation: tanh' = 1 − y², relu' = [y > 0].
            if l + 1 == layers {
                if self.output == Output::Tanh {
                    upstream.iter_mut().zip(y).for_each(|(g, &y)| *g *= 1.0 - y * y);
                }
            } else {
                // A select, not a conditional store: it vectorises (a sixth
                // of an update's time was this loop as branches).
                upstream.iter_mut().zip(y).for_each(|(g, &y)| *g = if y <= 0.0 { 0.0 } else { *g });
                if self.layer_norm {
                    // Through y = γẑ + β, then ẑ = (z − μ)/σ per row:
                    // dz = (dẑ − mean(dẑ) − ẑ·mean(dẑ·ẑ)) / σ.
                    let go = self.ln_offset(l);
                    let (normed, inv_std) = (&cache.normed[l], &cache.inv_std[l]);
                    for (r, (row, z)) in upstream.chunks_exact_mut(n_out).zip(normed.chunks_exact(n_out)).enumerate() {
                        if let Some(g) = param_grad.as_deref_mut() {
                            for k in 0..n_out {
                                g[go + k] += row[k] * z[k];
                                g[go + n_out + k] += row[k];
                            }
                        }
                        for k in 0..n_out {
                            row[k] *= self.params[go + k];
                        }
                        let mean_g = row.iter().sum::<f32>() / n_out as f32;
                        let mean_gz = row.iter().zip(z).map(|(g, z)| g * z).sum::<f32>() / n_out as f32;
                        for k in 0..n_out {
                            row[k] = (row[k] - mean_g - z[k] * mean_gz) * inv_std[r];
                        }
                    }
                }
            }
            let (wo, bo) = self.offsets(l);
            let joins = matches!(self.late_input, Some(late) if l == late.layer);
            let (x, row_stride) = if joins { (&cache.joined[..], n_in) } else { (&cache.acts[l][..], self.sizes[l]) };
            if let Some(g) = param_grad.as_deref_mut() {
                // dW += Xᵀ · dY ; db += column sums of dY.
                gemm(n_in, batch, n_out, x, 1, row_stride as isize, &upstream, n_out as isize, 1, &mut g[wo..bo], 1.0);
                let db = &mut g[bo..bo + n_out];
                for row in upstream.chunks_exact(n_out) {
                    db.iter_mut().zip(row).for_each(|(d, &r)| *d += r);
                }
            }
            // dX = dY · Wᵀ.
            let mut down = std::mem::take(if joins { &mut cache.joined_grad } else { &mut cache.grad[l] });
            down.clear();
            down.resize(batch * n_in, 0.0);
            if l > 0 || input_grad {
                gemm(batch, n_out, n_in, &upstream, n_out as isize, 1, &self.params[wo..bo], 1, n_out as isize, &mut down, 0.0);
            }
            cache.grad[l + 1] = upstream;
            if joins {
                // The activations' part goes on down; the late columns' part waits for layer 0.
                let mut activations = std::mem::take(&mut cache.grad[l]);
                activations.clear();
                for row in down.chunks_exact(n_in) {
                    activations.extend_from_slice(&row[..self.sizes[l]]);
                }
                cache.joined_grad = down;
                upstream = activations;
            } else {
                upstream = down;
            }
        }
        if let Some(late) = self.late_input {
            // Rows back in the input's layout, [early | late]; all zeros when
            // the input gradient was skipped, as without a late input.
            let mut whole = std::mem::take(&mut cache.early_grad);
            whole.clear();
            if input_grad {
                let early = self.sizes[0] - late.width;
                let joined_width = self.fan_in(late.layer);
                for (e, j) in upstream.chunks_exact(early).zip(cache.joined_grad.chunks_exact(joined_width)) {
                    whole.extend_from_slice(e);
                    whole.extend_from_slice(&j[joined_width - late.width..]);
                }
            } else {
                whole.resize(batch * self.sizes[0], 0.0);
            }
            cache.early_grad = upstream;
            upstream = whole;
        }
        cache.grad[0] = upstream;
    }

    /// Adds the gradient of `coefficient`·½‖W‖² over every weight matrix
    /// (not the biases, gains or shifts) to `param_grad`: L2 weight decay, as
    /// the DDPG paper puts on its critic.
    pub fn add_weight_decay(&self, param_grad: &mut [f32], coefficient: f32) {
        assert_eq!(param_grad.len(), self.params.len(), "parameter gradient has the wrong length");
        for l in 0..self.sizes.len() - 1 {
            let (wo, bo) = self.offsets(l);
            param_grad[wo..bo].iter_mut().zip(&self.params[wo..bo]).for_each(|(g, &w)| *g += coefficient * w);
        }
    }

    /// One input row through the network (allocates; for acting, not training).
    pub fn predict(&self, input: &[f32]) -> Vec<f32> {
        let mut cache = Cache::default();
        self.forward(input, 1, &mut cache).to_vec()
    }

    /// Polyak averaging toward `source`: θ ← (1 − τ)·θ + τ·θ_source.
    pub fn soft_update(&mut self, source: &Mlp, tau: f32) {
        assert_eq!(self.params.len(), source.params.len(), "networks differ in shape");
        self.params.iter_mut().zip(&source.params).for_each(|(t, &s)| *t += tau * (s - *t));
    }
}

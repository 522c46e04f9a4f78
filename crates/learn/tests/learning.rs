//! The learning layer's contracts: gradients, optimiser, replay, the
//! algorithms on a small control task, checkpoints.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use slither_learn::checkpoint::{CheckpointError, Policy};
use slither_learn::mlp::Cache;
use slither_learn::{
    Agent, AgentConfig, Algo, Dagger, Env, LateInput, LoopConfig, Mlp, NStep, NoiseKind, OffPolicy, Output, Replay, Step, Teacher,
    Transition,
};

/// Central finite differences of `loss(params)` against the analytic gradient.
fn check_gradients(net: &Mlp, input: &[f32], batch: usize, upstream: &[f32]) {
    check_gradients_with_step(net, input, batch, upstream, 2e-4)
}

/// [`check_gradients`] with finite-difference step `h`. The f32 forward pass
/// limits a difference's precision to about ε·|loss|/h, so a network whose
/// outputs are larger (layer norm keeps pre-activations at unit scale) needs
/// a larger step.
fn check_gradients_with_step(net: &Mlp, input: &[f32], batch: usize, upstream: &[f32], h: f32) {
    let loss = |n: &Mlp| -> f64 {
        let mut c = Cache::default();
        n.forward(input, batch, &mut c).iter().zip(upstream).map(|(&y, &g)| y as f64 * g as f64).sum()
    };
    let mut cache = Cache::default();
    net.forward(input, batch, &mut cache);
    let mut grad = vec![0.0f32; net.params.len()];
    net.backward(&mut cache, upstream, Some(&mut grad));
    // Small enough that no perturbation crosses a ReLU kink for these seeds.
    let mut worst: f64 = 0.0;
    for k in 0..net.params.len() {
        let (mut plus, mut minus) = (net.clone(), net.clone());
        plus.params[k] += h;
        minus.params[k] -= h;
        let fd = (loss(&plus) - loss(&minus)) / (2.0 * h as f64);
        let err = (fd - grad[k] as f64).abs() / (1e-2 + fd.abs().max((grad[k] as f64).abs()));
        worst = worst.max(err);
    }
    assert!(worst < 2e-2, "parameter gradient off by {worst:.3e} (relative)");
    // Input gradient (what the actor update takes from the critic).
    let input_grad = cache.input_grad().to_vec();
    for k in 0..input.len() {
        let (mut plus, mut minus) = (input.to_vec(), input.to_vec());
        plus[k] += h;
        minus[k] -= h;
        let f = |x: &[f32]| -> f64 {
            let mut c = Cache::default();
            net.forward(x, batch, &mut c).iter().zip(upstream).map(|(&y, &g)| y as f64 * g as f64).sum()
        };
        let fd = (f(&plus) - f(&minus)) / (2.0 * h as f64);
        let err = (fd - input_grad[k] as f64).abs() / (1e-2 + fd.abs().max((input_grad[k] as f64).abs()));
        assert!(err < 2e-2, "input gradient {k}: finite difference {fd}, backprop {}", input_grad[k]);
    }
}

#[test]
fn actor_and_critic_gradients_match_finite_differences() {
    let mut rng = StdRng::seed_from_u64(3);
    let batch = 5;
    // Actor-shaped (tanh output) and critic-shaped (linear, one output) nets.
    for (sizes, output) in [(vec![6, 16, 12, 3], Output::Tanh), (vec![9, 16, 16, 1], Output::Linear)] {
        let net = Mlp::new(&sizes, output, 0.5, &mut rng);
        let input: Vec<f32> = (0..batch * sizes[0]).map(|_| rng.random_range(-1.0..1.0)).collect();
        let upstream: Vec<f32> = (0..batch * sizes[sizes.len() - 1]).map(|_| rng.random_range(-1.0..1.0)).collect();
        check_gradients(&net, &input, batch, &upstream);
    }
}

#[test]
fn layer_normed_critic_gradients_match_finite_differences() {
    let mut rng = StdRng::seed_from_u64(4);
    let batch = 4;
    for (sizes, output) in [(vec![9, 16, 12, 1], Output::Linear), (vec![6, 10, 3], Output::Tanh)] {
        let mut net = Mlp::new(&sizes, output, 0.5, &mut rng).with_layer_norm();
        let linear = Mlp::param_count(&sizes);
        assert_eq!(net.params.len(), linear + 2 * sizes[1..sizes.len() - 1].iter().sum::<usize>());
        // Gains and shifts away from 1 and 0, so their gradients are tested too.
        for p in &mut net.params[linear..] {
            *p += rng.random_range(-0.3..0.3);
        }
        let input: Vec<f32> = (0..batch * sizes[0]).map(|_| rng.random_range(-1.0..1.0)).collect();
        let upstream: Vec<f32> = (0..batch * sizes[sizes.len() - 1]).map(|_| rng.random_range(-1.0..1.0)).collect();
        check_gradients_with_step(&net, &input, batch, &upstream, 5e-4);
    }
    // A layer-normed net's output does not change when an input row's first
    // layer pre-activations are shifted and scaled together.
    let net = Mlp::new(&[2, 8, 1], Output::Linear, 0.5, &mut rng).with_layer_norm();
    let mut shifted = net.clone();
    let (w, b) = (2 * 8, 8);
    for p in &mut shifted.params[..w + b] {
        *p *= 3.0;
    }
    let x = [0.3f32, -0.7];
    assert!((net.predict(&x)[0] - shifted.predict(&x)[0]).abs() < 1e-4);
}

/// The late-input net's output, parameter and input gradients against the
/// same computation from two plain nets (themselves checked against finite
/// differences above): `first` maps the early inputs to the joining layer's
/// pre-activations, ReLU, then `second` reads `[activations | late inputs]`.
fn check_late_input_against_two_nets(sizes: &[usize], layer: usize, width: usize, seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    let batch = 5;
    let net = Mlp::with_late_input(sizes, Some(LateInput { layer, width }), Output::Linear, 0.5, &mut rng);
    let early = sizes[0] - width;
    let first_sizes = [&[early][..], &sizes[1..=layer]].concat();
    let second_sizes = [&[sizes[layer] + width][..], &sizes[layer + 1..]].concat();
    let mut first = Mlp::new(&first_sizes, Output::Linear, 0.5, &mut rng);
    let mut second = Mlp::new(&second_sizes, Output::Linear, 0.5, &mut rng);
    let split = first.params.len();
    first.params.copy_from_slice(&net.params[..split]);
    second.params.copy_from_slice(&net.params[split..]);

    let input: Vec<f32> = (0..batch * sizes[0]).map(|_| rng.random_range(-1.0..1.0)).collect();
    let upstream: Vec<f32> = (0..batch).map(|_| rng.random_range(-1.0..1.0)).collect();
    let (mut c, mut c1, mut c2) = (Cache::default(), Cache::default(), Cache::default());
    let y = net.forward(&input, batch, &mut c).to_vec();
    let early_rows: Vec<f32> = input.chunks_exact(sizes[0]).flat_map(|r| r[..early].to_vec()).collect();
    let z = first.forward(&early_rows, batch, &mut c1).to_vec();
    let joined: Vec<f32> = z
        .chunks_exact(sizes[layer])
        .zip(input.chunks_exact(sizes[0]))
        .flat_map(|(h, r)| h.iter().map(|v| v.max(0.0)).chain(r[early..].iter().copied()).collect::<Vec<_>>())
        .collect();
    let y2 = second.forward(&joined, batch, &mut c2).to_vec();
    assert_eq!(y, y2, "outputs");

    let mut grad = vec![0.0f32; net.params.len()];
    net.backward(&mut c, &upstream, Some(&mut grad));
    let mut g2 = vec![0.0f32; second.params.len()];
    second.backward(&mut c2, &upstream, Some(&mut g2));
    let joined_grad = c2.input_grad().to_vec();
    let width_joined = sizes[layer] + width;
    let activation_grad: Vec<f32> = joined_grad
        .chunks_exact(width_joined)
        .zip(z.chunks_exact(sizes[layer]))
        .flat_map(|(g, z)| g[..sizes[layer]].iter().zip(z).map(|(g, z)| if *z <= 0.0 { 0.0 } else { *g }).collect::<Vec<_>>())
        .collect();
    let mut g1 = vec![0.0f32; first.params.len()];
    first.backward(&mut c1, &activation_grad, Some(&mut g1));
    assert_eq!(grad, [g1, g2].concat(), "parameter gradients");
    let expected_input_grad: Vec<f32> = c1
        .input_grad()
        .chunks_exact(early)
        .zip(joined_grad.chunks_exact(width_joined))
        .flat_map(|(e, j)| e.iter().chain(&j[sizes[layer]..]).copied().collect::<Vec<_>>())
        .collect();
    assert_eq!(c.input_grad(), &expected_input_grad[..], "input gradients");
}

#[test]
fn late_input_gradients_are_the_two_plain_nets_gradients() {
    // The DDPG paper's critic (the action after the first hidden layer), and a later join.
    check_late_input_against_two_nets(&[9, 16, 12, 1], 1, 3, 5);
    check_late_input_against_two_nets(&[9, 16, 12, 1], 2, 3, 6);
    check_late_input_against_two_nets(&[28, 32, 32, 16, 1], 1, 7, 7);
}

#[test]
fn a_late_input_joins_after_the_first_layer() {
    // 2 observations and 1 action into 4 hidden units and one output:
    // y = W1 · [relu(W0 · obs + b0) | action] + b1, weights stored in × out.
    let mut rng = StdRng::seed_from_u64(6);
    let net = Mlp::with_late_input(&[3, 4, 1], Some(LateInput { layer: 1, width: 1 }), Output::Linear, 0.5, &mut rng);
    assert_eq!(net.params.len(), 2 * 4 + 4 + 5 + 1);
    let p = &net.params;
    let (w0, b0, w1, b1) = (&p[0..8], &p[8..12], &p[12..17], p[17]);
    for (obs, action) in [([0.3f32, -0.8], 0.5f32), ([-1.0, 0.2], -0.9), ([0.0, 0.0], 0.0)] {
        let hidden: Vec<f32> = (0..4).map(|k| (obs[0] * w0[k] + obs[1] * w0[4 + k] + b0[k]).max(0.0)).collect();
        let expected = hidden.iter().zip(w1).map(|(h, w)| h * w).sum::<f32>() + action * w1[4] + b1;
        let got = net.predict(&[obs[0], obs[1], action])[0];
        assert!((got - expected).abs() < 1e-6, "{got} against {expected}");
    }
    // The action never reaches the first layer: moving it moves the output
    // by exactly its weight in the second.
    let (a, b) = (net.predict(&[0.3, -0.8, 0.0])[0], net.predict(&[0.3, -0.8, 1.0])[0]);
    assert!((b - a - w1[4]).abs() < 1e-6);
}

#[test]
fn a_late_input_works_with_layer_norm() {
    // [2 observations | 1 action] → 4 layer-normed hidden units → 1 output,
    // the action joining after the hidden layer; γ, β moved off 1 and 0.
    let mut rng = StdRng::seed_from_u64(8);
    let mut net = Mlp::with_late_input(&[3, 4, 1], Some(LateInput { layer: 1, width: 1 }), Output::Linear, 0.5, &mut rng).with_layer_norm();
    let linear = 2 * 4 + 4 + 5 + 1;
    assert_eq!(net.params.len(), linear + 2 * 4);
    for p in &mut net.params[linear..] {
        *p += rng.random_range(-0.3..0.3);
    }
    let p = net.params.clone();
    let (w0, b0, w1, b1, gain, shift) = (&p[0..8], &p[8..12], &p[12..17], p[17], &p[18..22], &p[22..26]);
    let forward = |obs: [f32; 2], action: f32| {
        let z: Vec<f32> = (0..4).map(|k| obs[0] * w0[k] + obs[1] * w0[4 + k] + b0[k]).collect();
        let mean = z.iter().sum::<f32>() / 4.0;
        let inv = 1.0 / (z.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / 4.0 + 1e-5).sqrt();
        let h: Vec<f32> = (0..4).map(|k| (gain[k] * (z[k] - mean) * inv + shift[k]).max(0.0)).collect();
        h.iter().zip(w1).map(|(h, w)| h * w).sum::<f32>() + action * w1[4] + b1
    };
    for (obs, action) in [([0.3f32, -0.8], 0.5f32), ([-1.0, 0.2], -0.9)] {
        let (got, want) = (net.predict(&[obs[0], obs[1], action])[0], forward(obs, action));
        assert!((got - want).abs() < 1e-5, "{got} against {want}");
    }
    // The gains' and shifts' gradients against central differences.
    let input = [0.3f32, -0.8, 0.5, -1.0, 0.2, -0.9, 0.7, 0.1, 0.4];
    let loss =
        |n: &Mlp| -> f64 { n.predict(&input[..3])[0] as f64 - 2.0 * n.predict(&input[3..6])[0] as f64 + n.predict(&input[6..])[0] as f64 };
    let mut cache = Cache::default();
    net.forward(&input, 3, &mut cache);
    let mut grad = vec![0.0f32; net.params.len()];
    net.backward(&mut cache, &[1.0, -2.0, 1.0], Some(&mut grad));
    let h = 1e-3;
    for k in linear..net.params.len() {
        let (mut plus, mut minus) = (net.clone(), net.clone());
        plus.params[k] += h;
        minus.params[k] -= h;
        let fd = (loss(&plus) - loss(&minus)) / (2.0 * h as f64);
        assert!((fd - grad[k] as f64).abs() < 1e-3 + 1e-2 * fd.abs(), "parameter {k}: finite difference {fd}, backprop {}", grad[k]);
    }
}

#[test]
fn weight_decay_pulls_every_weight_and_no_bias() {
    let mut rng = StdRng::seed_from_u64(7);
    let net = Mlp::with_late_input(&[5, 6, 4, 1], Some(LateInput { layer: 1, width: 2 }), Output::Linear, 0.5, &mut rng).with_layer_norm();
    let mut grad = vec![0.0f32; net.params.len()];
    net.add_weight_decay(&mut grad, 0.01);
    // Layout: W0 (3 × 6), b0, W1 ((6 + 2) × 4), b1, W2 (4 × 1), b2, then γ, β.
    let weights = [(0, 18), (24, 56), (60, 64)];
    for (k, (&g, &w)) in grad.iter().zip(&net.params).enumerate() {
        let is_weight = weights.iter().any(|&(a, b)| (a..b).contains(&k));
        assert_eq!(g, if is_weight { 0.01 * w } else { 0.0 }, "parameter {k}");
    }
    assert_eq!(net.params.len(), 65 + 2 * (6 + 4));
}

#[test]
fn ddpg_with_the_papers_critic_solves_point_mass_reaching_in_6000_steps() {
    // The action joins after the critic's first hidden layer and the
    // critic's weights decay at 1e-2, as in Lillicrap et al.
    let cfg = AgentConfig { critic_action_layer: 1, critic_weight_decay: 1e-2, ..AgentConfig::default() };
    let rate = train_rl_with(Algo::Ddpg, cfg, 1);
    assert!(rate >= 0.9, "DDPG with the paper's critic reached {rate} of the goals");
}

#[test]
fn adam_minimises_a_quadratic() {
    // f(x) = Σ c_k (x_k − t_k)², minimum at t.
    let target = [3.0f32, -1.5, 0.25, 10.0];
    let scale = [1.0f32, 10.0, 0.1, 2.0];
    let mut x = vec![0.0f32; 4];
    let mut opt = slither_learn::adam::Adam::new(4, 0.05);
    for _ in 0..4000 {
        let g: Vec<f32> = x.iter().zip(target.iter().zip(&scale)).map(|(x, (t, c))| 2.0 * c * (x - t)).collect();
        opt.step(&mut x, &g);
    }
    for (x, t) in x.iter().zip(&target) {
        assert!((x - t).abs() < 1e-2, "Adam ended at {x}, minimum at {t}");
    }
}

#[test]
fn replay_samples_uniformly_and_overwrites_the_oldest() {
    let mut replay = Replay::new(1, 1, 50);
    for k in 0..80 {
        let v = [k as f32];
        replay.push(&Transition { obs: &v, action: &v, label: &v, reward: k as f32, next_obs: &v, discount: 1.0 });
    }
    assert_eq!(replay.len(), 50);
    let mut counts = [0usize; 80];
    let mut rng = StdRng::seed_from_u64(1);
    let mut batch = Default::default();
    let draws = 200_000;
    for _ in 0..draws / 100 {
        replay.sample(100, &mut rng, &mut batch);
        for r in &batch.reward {
            counts[*r as usize] += 1;
        }
    }
    assert!(counts[..30].iter().all(|&c| c == 0), "overwritten transitions were sampled");
    // Each of the 50 stored rows expects 4000 draws; a χ² over 49 dof stays far below 100.
    let expected = draws as f64 / 50.0;
    let chi2: f64 = counts[30..].iter().map(|&c| (c as f64 - expected).powi(2) / expected).sum();
    assert!(chi2 < 100.0, "χ² = {chi2:.1} for 49 degrees of freedom: not uniform");
}

#[test]
fn n_step_returns_discount_and_stop_at_episode_ends() {
    let mut replay = Replay::new(1, 1, 100);
    let mut n = NStep::new(3, 0.5);
    let z = [0.0f32];
    // Rewards 1, 2, 4, 8 then a truncation; then 1, 1 and a terminal.
    let steps = [(1.0, false, false), (2.0, false, false), (4.0, false, false), (8.0, false, true)];
    for (k, &(r, term, trunc)) in steps.iter().enumerate() {
        n.push(&mut replay, &[k as f32], &z, &z, r, &[k as f32 + 1.0], term, trunc);
    }
    n.push(&mut replay, &[10.0], &z, &z, 1.0, &[11.0], false, false);
    n.push(&mut replay, &[11.0], &z, &z, 1.0, &[12.0], true, false);
    let rows: Vec<(f32, f32, f32, f32)> =
        (0..replay.len()).map(|k| replay.get(k)).map(|t| (t.obs[0], t.reward, t.next_obs[0], t.discount)).collect();
    assert_eq!(
        rows,
        vec![
            (0.0, 1.0 + 1.0 + 1.0, 3.0, 0.125), // 1 + 0.5·2 + 0.25·4, bootstraps from obs 3
            (1.0, 2.0 + 2.0 + 2.0, 4.0, 0.125), // 2 + 0.5·4 + 0.25·8, truncation still bootstraps
            (2.0, 4.0 + 4.0, 4.0, 0.25),        // cut at the episode end
            (3.0, 8.0, 4.0, 0.5),
            (10.0, 1.5, 12.0, 0.0), // terminal: no bootstrap
            (11.0, 1.0, 12.0, 0.0),
        ]
    );
}

/// A point mass on a plane that must reach a random goal: the action is a
/// velocity command, the observation the goal's offset. Success: within 0.1.
struct PointMass {
    pos: [f32; 2],
    goal: [f32; 2],
    t: u32,
    rng: StdRng,
}

impl PointMass {
    fn new() -> PointMass {
        PointMass { pos: [0.0; 2], goal: [0.5; 2], t: 0, rng: StdRng::seed_from_u64(0) }
    }
    fn offset(&self) -> Vec<f32> {
        vec![self.goal[0] - self.pos[0], self.goal[1] - self.pos[1]]
    }
    fn dist(&self) -> f32 {
        let o = self.offset();
        (o[0] * o[0] + o[1] * o[1]).sqrt()
    }
}

impl Env for PointMass {
    fn obs_dim(&self) -> usize {
        2
    }
    fn act_dim(&self) -> usize {
        2
    }
    fn reset(&mut self, seed: u64) -> Vec<f32> {
        self.rng = StdRng::seed_from_u64(seed);
        self.pos = [0.0; 2];
        self.goal = [self.rng.random_range(-1.0..1.0), self.rng.random_range(-1.0..1.0)];
        self.t = 0;
        self.offset()
    }
    fn step(&mut self, action: &[f32]) -> Step {
        let before = self.dist();
        for k in 0..2 {
            self.pos[k] += 0.1 * action[k].clamp(-1.0, 1.0);
        }
        self.t += 1;
        let reached = self.dist() < 0.1;
        Step {
            obs: self.offset(),
            reward: 10.0 * (before - self.dist()),
            terminated: reached,
            truncated: self.t >= 30,
            successes: reached as u32,
        }
    }
}

/// Goes straight at the goal.
struct Straight;
impl Teacher<PointMass> for Straight {
    fn label(&self, env: &PointMass, _student: &[f32]) -> Vec<f32> {
        env.offset().iter().map(|v| (v * 10.0).clamp(-1.0, 1.0)).collect()
    }
}

fn success_rate(mut act: impl FnMut(&[f32]) -> Vec<f32>) -> f64 {
    let mut env = PointMass::new();
    let mut ok = 0;
    for k in 0..100 {
        let mut obs = env.reset(10_000 + k);
        for _ in 0..30 {
            let s = env.step(&act(&obs));
            obs = s.obs;
            if s.terminated {
                ok += 1;
                break;
            }
        }
    }
    ok as f64 / 100.0
}

fn train_rl(algo: Algo, seed: u64) -> f64 {
    train_rl_with(algo, AgentConfig::default(), seed)
}

/// [`train_rl`] with `base`'s other fields (64-64 networks, γ 0.9 always).
fn train_rl_with(algo: Algo, base: AgentConfig, seed: u64) -> f64 {
    let cfg = AgentConfig { algo, actor_hidden: vec![64, 64], critic_hidden: vec![64, 64], gamma: 0.9, ..base };
    let mut agent = Agent::new(2, 2, cfg.clone(), seed).unwrap();
    let noise = if algo == Algo::Ddpg { NoiseKind::Ou { sigma: 0.3, theta: 0.15 } } else { NoiseKind::Gaussian { sigma: 0.3 } };
    let lc = LoopConfig { n_envs: 2, warmup_steps: 500, noise, buffer_size: 20_000, ..LoopConfig::default() };
    let envs = vec![PointMass::new(), PointMass::new()];
    let mut lp = OffPolicy::new(envs, lc, cfg.gamma, seed, None);
    while lp.env_steps < 6000 {
        lp.iterate(&mut agent);
    }
    success_rate(|o| agent.act(o))
}

#[test]
fn ddpg_solves_point_mass_reaching_in_6000_steps() {
    let rate = train_rl(Algo::Ddpg, 1);
    assert!(rate >= 0.9, "DDPG reached {rate} of the goals (random actions reach ≈ 0.1)");
}

#[test]
fn td3_solves_point_mass_reaching_in_6000_steps() {
    let rate = train_rl(Algo::Td3, 1);
    assert!(rate >= 0.9, "TD3 reached {rate} of the goals");
}

#[test]
fn random_actions_do_not_solve_point_mass_reaching() {
    let mut rng = StdRng::seed_from_u64(9);
    let rate = success_rate(|_| vec![rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)]);
    assert!(rate < 0.5, "the task is too easy to test anything: random reaches {rate}");
}

#[test]
fn dagger_imitates_the_teacher_from_a_few_hundred_labels() {
    let cfg = AgentConfig { actor_hidden: vec![64, 64], critic_hidden: vec![8], ..AgentConfig::default() };
    let mut agent = Agent::new(2, 2, cfg.clone(), 4).unwrap();
    let lc = LoopConfig { n_envs: 2, teacher_steps: 100, updates_per_step: 4.0, ..LoopConfig::default() };
    let mut d = Dagger::new(vec![PointMass::new(), PointMass::new()], lc, cfg.gamma, 4);
    while d.labels < 600 {
        d.iterate(&mut agent, &Straight);
    }
    let rate = success_rate(|o| agent.act(o));
    assert!(
        rate >= 0.9,
        "DAgger student reached {rate} of the goals (teacher: {})",
        success_rate(|o| Straight.label(&PointMass { pos: [0.0; 2], goal: [o[0], o[1]], t: 0, rng: StdRng::seed_from_u64(0) }, &[]))
    );
}

#[test]
fn training_is_deterministic_for_a_seed() {
    let run = || {
        let cfg = AgentConfig { actor_hidden: vec![16], critic_hidden: vec![16], batch_size: 32, ..AgentConfig::default() };
        let mut agent = Agent::new(2, 2, cfg.clone(), 7).unwrap();
        let lc = LoopConfig { n_envs: 3, warmup_steps: 60, ..LoopConfig::default() };
        let mut lp = OffPolicy::new(vec![PointMass::new(), PointMass::new(), PointMass::new()], lc, cfg.gamma, 7, None);
        for _ in 0..100 {
            lp.iterate(&mut agent);
        }
        agent.actor.params.clone()
    };
    assert_eq!(run(), run());
}

#[test]
fn policy_checkpoint_round_trip_restores_identical_actions() {
    let mut rng = StdRng::seed_from_u64(2);
    let actor = Mlp::new(&[5, 32, 16, 3], Output::Tanh, 0.3, &mut rng);
    let mut norm = slither_learn::Normalizer::new(5, true);
    for _ in 0..100 {
        let x: Vec<f32> = (0..5).map(|_| rng.random_range(-3.0..3.0)).collect();
        norm.observe(&x);
    }
    let policy = Policy::new(&actor, &norm, serde_json::json!({"seed": 2}));
    let dir = std::env::temp_dir().join(format!("slither-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("p.safetensors");
    policy.save(&path).unwrap();
    let back = Policy::load(&path).unwrap();
    for _ in 0..20 {
        let x: Vec<f32> = (0..5).map(|_| rng.random_range(-3.0..3.0)).collect();
        assert_eq!(policy.act(&x), back.act(&x));
        let mut n = x.clone();
        norm.normalize(&mut n);
        assert_eq!(actor.predict(&n), back.act(&x), "the file holds the normaliser the agent used");
    }
    assert!(dir.join("p.json").exists(), "readable sidecar");

    // Truncated, foreign and mismatched files are refused with a reason.
    let bytes = std::fs::read(&path).unwrap();
    let err = Policy::from_bytes(&bytes[..bytes.len() / 2], "cut").unwrap_err();
    assert!(matches!(err, CheckpointError::Format(..)), "{err}");
    let err = Policy::from_bytes(b"GIF89a not a policy", "foreign").unwrap_err();
    assert!(err.to_string().contains("not a readable safetensors file"), "{err}");
    let other = slither_learn::checkpoint::tensors_to_bytes(&[("x".into(), vec![2], vec![1.0, 2.0])], Default::default());
    let err = Policy::from_bytes(&other, "other").unwrap_err();
    assert!(err.to_string().contains("not a slither policy"), "{err}");
    assert!(back.check_shape(21, 7).unwrap_err().contains("5 observations to 3 actions"));

    // A discrete head: the network scores table rows, the best row is the action.
    let table = vec![vec![0.5, -0.5], vec![-1.0, 1.0], vec![0.0, 0.25]];
    let discrete = Policy::new(&actor, &norm, serde_json::Value::Null).with_action_table(table.clone());
    let path = dir.join("d.safetensors");
    discrete.save(&path).unwrap();
    let back = Policy::load(&path).unwrap();
    assert_eq!(back.act_dim(), 2);
    for _ in 0..20 {
        let x: Vec<f32> = (0..5).map(|_| rng.random_range(-3.0..3.0)).collect();
        let scores = back.outputs(&x);
        assert_eq!(back.act(&x), table[slither_learn::checkpoint::argmax(&scores)]);
        assert_eq!(back.act(&x), discrete.act(&x));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_bad_agent_config_is_an_error_not_a_panic() {
    let cfg = AgentConfig { actor_lr: -1.0, ..AgentConfig::default() };
    let e = Agent::new(3, 2, cfg, 1).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("actor_lr"), "{e}");
    // Two hidden critic layers: the action can join layer 0, 1 or 2.
    let cfg = AgentConfig { critic_hidden: vec![8, 8], critic_action_layer: 3, ..AgentConfig::default() };
    let e = Agent::new(3, 2, cfg, 1).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("critic_action_layer must be 0..=2"), "{e}");
    let cfg = AgentConfig { critic_weight_decay: -0.1, ..AgentConfig::default() };
    assert!(Agent::new(3, 2, cfg, 1).map(|_| ()).unwrap_err().to_string().contains("critic_weight_decay"));
}

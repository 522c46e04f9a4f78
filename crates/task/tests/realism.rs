//! SPEC §10's realism in the robot and the env: the latency holds the old
//! gait for its milliseconds, the IMU bias and the position error reach
//! the observation at their size, ideal sensing changes nothing, and each
//! value is drawn from its domain-randomisation range.

use slither_gait::CpgParams;
use slither_learn::Env;
use slither_task::{DomainRandomization, FrameKind, LocalNavConfig, LocalNavEnv, Realism, Robot, TickObserver};

/// The joint targets of every CPG tick of a hold.
struct Targets(Vec<Vec<f64>>);

impl TickObserver for Targets {
    fn after_tick(&mut self, _: &slither_sim::Sim, targets: &[f64]) -> bool {
        self.0.push(targets.to_vec());
        false
    }
}

fn settled(realism: &Realism) -> Robot {
    let cfg = LocalNavConfig::default();
    let mut robot = Robot::new(&cfg.sim, &cfg.gait, vec![]).unwrap();
    robot.settle(cfg.settle_s).unwrap();
    robot.set_realism(realism, 1, FrameKind::Robot);
    robot
}

#[test]
fn a_latency_holds_the_previous_gait_for_its_milliseconds() {
    // 50 ms, the realistic latency: not a whole number of 20 ms CPG ticks.
    let mut late = settled(&Realism { latency_ms: 50.0, ..Realism::default() });
    let mut prompt = settled(&Realism::default());
    let (mut a, mut b) = (Targets(Vec::new()), Targets(Vec::new()));
    late.hold(CpgParams::SIDEWIND, 2.0, &mut a).unwrap();
    prompt.hold(CpgParams::SIDEWIND, 2.0, &mut b).unwrap();
    let moving = |t: &[f64]| t.iter().any(|q| q.abs() > 1e-9);
    // Without latency the first CPG tick of the new gait (20 ms) moves the
    // targets; with 50 ms, that tick comes at 70 ms, seen by the 80 ms sample.
    let first = |t: &Targets| t.0.iter().position(|t| moving(t));
    assert_eq!((first(&a), first(&b)), (Some(3), Some(0)));
    // Every 20 ms all the same: 100 ticks in 2 s, and 2,000 physics steps.
    assert_eq!((a.0.len(), b.0.len()), (100, 100));
    assert!((late.sim.state.time_s - prompt.sim.state.time_s).abs() < 1e-9);
}

#[test]
fn ideal_sensing_is_the_env_as_it_was_and_the_imu_bias_reaches_the_observation() {
    let bias = 0.5;
    let mut ideal = LocalNavEnv::new(LocalNavConfig::default()).unwrap();
    let mut explicit = LocalNavEnv::new(LocalNavConfig { realism: "ideal".parse().unwrap(), ..LocalNavConfig::default() }).unwrap();
    let mut biased =
        LocalNavEnv::new(LocalNavConfig { realism: Realism { imu_bias_mps2: bias, ..Realism::default() }, ..LocalNavConfig::default() })
            .unwrap();
    let sidewind = CpgParams::SIDEWIND.to_action().map(|a| a as f32);
    let (o0, o1, o2) = (ideal.reset(5), explicit.reset(5), biased.reset(5));
    assert_eq!(o0, o1);
    // Before any decision the observation reads lying level: no sample yet.
    assert_eq!(o0, o2);
    for _ in 0..2 {
        let (truth, same, seen) = (ideal.step(&sidewind).obs, explicit.step(&sidewind).obs, biased.step(&sidewind).obs);
        assert_eq!(truth, same);
        // Joints and pose are untouched; the IMU block is offset by the bias (in g).
        assert_eq!(truth[..11], seen[..11]);
        assert_eq!(truth[14..], seen[14..]);
        let offset: Vec<f32> = (11..14).map(|k| seen[k] - truth[k]).collect();
        assert!(offset.iter().all(|d| d.abs() <= (bias / 9.81) as f32 + 1e-6) && offset.iter().any(|d| d.abs() > 1e-4), "{offset:?}");
    }
}

#[test]
fn the_position_error_moves_the_goal_displacement_by_its_sigma() {
    let sigma = 0.1;
    let cfg = LocalNavConfig::default();
    let mut ideal = LocalNavEnv::new(cfg.clone()).unwrap();
    let mut noisy =
        LocalNavEnv::new(LocalNavConfig { realism: Realism { position_noise_m: sigma, ..Realism::default() }, ..cfg.clone() }).unwrap();
    let mut errors = Vec::new();
    for seed in 0..400 {
        let (truth, seen) = (ideal.reset(seed), noisy.reset(seed));
        assert_eq!(truth[17..], seen[17..], "the rotation is untouched");
        for k in [14, 15] {
            errors.push(f64::from(seen[k] - truth[k]) / cfg.displacement_scale);
        }
    }
    let sd = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    assert!((sd / sigma - 1.0).abs() < 0.1, "σ {sd} against {sigma}");
}

#[test]
fn each_realism_value_is_drawn_from_its_range_per_episode() {
    let dr = DomainRandomization { latency_ms: Some([0.0, 100.0]), imu_noise_mps2: Some([0.01, 0.05]), ..DomainRandomization::default() };
    assert!(!dr.is_off() && !dr.changes_the_robot());
    let base = Realism { position_noise_m: 0.02, ..Realism::default() };
    let draws: Vec<Realism> = (0..30).map(|seed| dr.draw_realism(&base, seed)).collect();
    for (seed, r) in draws.iter().enumerate() {
        assert!((0.0..=100.0).contains(&r.latency_ms) && (0.01..=0.05).contains(&r.imu_noise_mps2), "{r:?}");
        assert_eq!(r.position_noise_m, 0.02, "a value without a range keeps the task's");
        assert_eq!(&dr.draw_realism(&base, seed as u64), r, "seeded");
    }
    assert!(draws.iter().any(|r| r.latency_ms > 50.0) && draws.iter().any(|r| r.latency_ms < 50.0));
    let bad = DomainRandomization { latency_ms: Some([-1.0, 10.0]), ..DomainRandomization::default() };
    assert!(bad.validate().unwrap_err().contains("env.randomize.latency_ms must be [min, max] with 0 ≤ min ≤ max"));
    assert_eq!(DomainRandomization::default().draw_realism(&base, 3), base);
}

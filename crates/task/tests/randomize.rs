//! Domain randomisation: each episode draws its robot and ground from the
//! configured ranges with its own seed; evaluations stay nominal.

use slither_learn::Env;
use slither_task::{DomainRandomization, LocalNavConfig, LocalNavEnv};

fn ranges() -> DomainRandomization {
    DomainRandomization {
        friction_scale: Some([0.7, 1.3]),
        mass_scale: Some([0.85, 1.15]),
        torque_limit_nm: Some([8.0, 12.0]),
        terrains: ["flat", "rough:0.05", "slope:5"].map(|t| t.parse().unwrap()).to_vec(),
        ..DomainRandomization::default()
    }
}

#[test]
fn draws_stay_in_their_ranges_are_seeded_and_the_pids_saturate_at_the_drawn_motor_limit() {
    let base = LocalNavConfig::default();
    let dr = ranges();
    let mut terrains = std::collections::BTreeSet::new();
    for seed in 0..40 {
        let sim = dr.draw(&base.sim, seed);
        let f = sim.ground.mu_coulomb / base.sim.ground.mu_coulomb;
        let m = sim.robot.link_mass_kg / base.sim.robot.link_mass_kg;
        assert!((0.7..=1.3).contains(&f) && (0.85..=1.15).contains(&m), "seed {seed}: friction ×{f}, mass ×{m}");
        assert!((sim.ground.mu_static / base.sim.ground.mu_static - f).abs() < 1e-12, "static friction scaled alike");
        assert!((sim.robot.end_mass_kg / base.sim.robot.end_mass_kg - m).abs() < 1e-12, "one mass factor for all links");
        assert!((8.0..=12.0).contains(&sim.robot.torque_limit_nm));
        let robot = slither_task::Robot::new(&sim, &base.gait, vec![]).unwrap();
        assert_eq!(robot.gait.torque_limit_nm(), sim.robot.torque_limit_nm, "the simulator's clamp and the PID's are one number");
        assert_eq!(sim.terrain_seed, seed);
        terrains.insert(sim.terrain.to_string());
        assert_eq!(dr.draw(&base.sim, seed), sim, "the same seed draws the same episode");
    }
    assert_eq!(terrains.len(), 3, "every terrain of the mix is drawn: {terrains:?}");
    assert!(DomainRandomization::default().is_off() && !dr.is_off());
}

#[test]
fn episodes_differ_with_randomisation_and_a_bad_range_is_refused() {
    let run = |randomize: DomainRandomization| {
        let mut env = LocalNavEnv::new(LocalNavConfig { randomize, ..LocalNavConfig::default() }).unwrap();
        // The robot's part of the first observation (joints, IMU); the goal part differs by seed anyway.
        (0..3u64).map(|seed| env.reset(seed)[..14].to_vec()).collect::<Vec<_>>()
    };
    let nominal = run(DomainRandomization::default());
    assert_eq!(nominal[0], nominal[1], "without randomisation every episode starts alike");
    let randomised = run(ranges());
    assert_ne!(randomised[0], randomised[1], "each episode its own robot and ground");
    assert_eq!(randomised, run(ranges()), "reproducible from the seeds");
    let bad = LocalNavConfig {
        randomize: DomainRandomization { mass_scale: Some([1.2, 0.8]), ..Default::default() },
        ..LocalNavConfig::default()
    };
    assert!(bad.validate().unwrap_err().contains("mass_scale"));
}

#[test]
fn the_motor_limit_has_one_home_and_older_files_still_load() {
    // Every policy file before the limit moved wrote it under gait.pid too.
    let header: serde_json::Value = serde_json::from_str(include_str!("../../../policies/dagger-discrete.json")).unwrap();
    let env = &header["extra"]["config"]["env"];
    assert_eq!(env["gait"]["pid"]["torque_limit_nm"], 10.0, "the old key is in the old file");
    let cfg: LocalNavConfig = serde_json::from_value(env.clone()).unwrap();
    cfg.validate().unwrap();
    assert!(LocalNavEnv::new(cfg.clone()).is_ok());
    // Never written again.
    let written = serde_json::to_value(&cfg).unwrap();
    assert!(written["gait"]["pid"].get("torque_limit_nm").is_none(), "{}", written["gait"]["pid"]);
    // A file whose two copies disagree is refused, naming both.
    let mut other = cfg;
    other.gait.pid.legacy_torque_limit_nm = Some(8.0);
    let err = other.validate().unwrap_err();
    assert!(err.contains("env.gait.pid.torque_limit_nm (8)") && err.contains("env.sim.robot.torque_limit_nm (10)"), "{err}");
}

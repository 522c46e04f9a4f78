//! Tests that prove the physics: conservation laws, analytic cases, contact.

use slither_sim::{Motion, Sim, SimConfig, SimError, Vec3, WallBox};

fn zero_gravity() -> SimConfig {
    SimConfig { gravity_mps2: [0.0; 3], ..Default::default() }
}

/// A chain floating 1 m up, spinning and flexing (deterministic pseudo-random speeds).
fn tumbling(config: SimConfig) -> Sim {
    let mut sim = Sim::new(config, vec![]).unwrap();
    sim.state.head_pos = Vec3::new(0.0, 0.0, 1.0);
    sim.state.head_vel = Motion { ang: Vec3::new(0.7, -1.1, 1.9), lin: Vec3::new(0.3, -0.2, 0.5) };
    for (j, (q, qd)) in sim.state.joint_pos.iter_mut().zip(sim.state.joint_vel.iter_mut()).enumerate() {
        *q = 0.3 * ((j as f64) * 1.7).sin();
        *qd = 1.5 * ((j as f64) * 2.3).cos();
    }
    sim
}

fn free_flight_config(dt: f64) -> SimConfig {
    let mut cfg = zero_gravity();
    cfg.dt_s = dt;
    cfg.robot.joint_damping_nms = 0.0;
    cfg.robot.joint_limit_rad = 10.0; // no stop inside this test's motion
    cfg
}

/// Relative drift over 1 s of kinetic energy, angular and linear momentum
/// (the momenta relative to their scale M·v_rms·body length and M·v_rms).
fn free_flight_drift(dt: f64, torque: impl Fn(f64, usize) -> f64) -> (f64, f64, f64) {
    let mut sim = tumbling(free_flight_config(dt));
    let ke0 = sim.kinetic_energy();
    let (l0, p0) = sim.momentum();
    let steps = (1.0 / dt).round() as usize;
    let mut tq = vec![0.0; 11];
    for k in 0..steps {
        for (j, t) in tq.iter_mut().enumerate() {
            *t = torque(k as f64 * dt, j);
        }
        sim.step(&tq).unwrap();
    }
    let (l1, p1) = sim.momentum();
    let mass = sim.model().total_mass_kg;
    let v_rms = (2.0 * ke0 / mass).sqrt();
    let (l_scale, p_scale) = (mass * v_rms * 1.8, mass * v_rms);
    ((sim.kinetic_energy() - ke0).abs() / ke0, (l1 - l0).norm() / l_scale, (p1 - p0).norm() / p_scale)
}

#[test]
fn free_flight_conserves_energy_and_momentum_with_drift_shrinking_in_dt() {
    let (e_coarse, l_coarse, p_coarse) = free_flight_drift(1e-3, |_, _| 0.0);
    let (e_fine, l_fine, p_fine) = free_flight_drift(2.5e-4, |_, _| 0.0);
    // Semi-implicit Euler in generalised coordinates is first order: the drifts
    // are small at dt = 1 ms and fall about 4× when dt falls 4×.
    assert!(e_coarse < 0.02, "energy drift {e_coarse}");
    assert!(e_fine < e_coarse / 3.0, "energy drift must shrink with dt: {e_coarse} → {e_fine}");
    assert!(l_coarse < 0.01 && l_fine < l_coarse / 3.0, "angular momentum drift {l_coarse} → {l_fine}");
    assert!(p_coarse < 0.01 && p_fine < p_coarse / 3.0, "linear momentum drift {p_coarse} → {p_fine}");
}

#[test]
fn internal_joint_torques_leave_momentum_unchanged() {
    // Gait-like torques: 0.3 N·m at about 1 Hz, different on every joint.
    let torque = |t: f64, j: usize| 0.3 * (7.0 * t + j as f64).sin();
    let (_, l_coarse, p_coarse) = free_flight_drift(1e-3, torque);
    let (_, l_fine, p_fine) = free_flight_drift(2.5e-4, torque);
    // The torques pump energy in, so the first-order drift is larger than in
    // coasting flight; what proves the dynamics is its 4× fall with dt.
    assert!(p_coarse < 0.05 && p_fine < p_coarse / 3.0, "linear momentum drift {p_coarse} → {p_fine}");
    assert!(l_coarse < 0.05 && l_fine < l_coarse / 3.0, "angular momentum drift {l_coarse} → {l_fine}");
}

#[test]
fn torques_do_work_equal_to_energy_change() {
    // Power balance: ΔKE = ∫ τ·q̇ dt in free flight (no other forces).
    let mut sim = tumbling(free_flight_config(1e-4));
    let ke0 = sim.kinetic_energy();
    let mut work = 0.0;
    let tq: Vec<f64> = (0..11).map(|j| 0.05 * (j as f64 - 5.0)).collect();
    for _ in 0..3000 {
        let before: Vec<f64> = sim.state.joint_vel.clone();
        sim.step(&tq).unwrap();
        work += tq.iter().zip(before.iter().zip(&sim.state.joint_vel)).map(|(t, (a, b))| t * 0.5 * (a + b) * 1e-4).sum::<f64>();
    }
    let gained = sim.kinetic_energy() - ke0;
    assert!((gained - work).abs() < 0.02 * work.abs().max(0.1), "ΔKE {gained} vs work {work}");
}

#[test]
fn free_fall_matches_analytic_parabola() {
    let mut cfg = SimConfig::default();
    cfg.robot.n_links = 1;
    let mut sim = Sim::new(cfg, vec![]).unwrap();
    sim.state.head_pos.z = 10.0;
    for _ in 0..1000 {
        sim.step(&[]).unwrap();
    }
    let expected = 10.0 - 0.5 * 9.81 * 1.0;
    // Semi-implicit Euler is first order: z error = g·dt·t/2 ≈ 4.9 mm here.
    assert!((sim.state.head_pos.z - expected).abs() < 6e-3, "z = {}", sim.state.head_pos.z);
    assert!((sim.sensors().imu_specific_force).norm() < 1e-9, "free fall reads zero specific force");
}

#[test]
fn resting_link_settles_at_penetration_balancing_its_weight() {
    let mut cfg = SimConfig::default();
    cfg.robot.n_links = 1;
    let k1 = cfg.ground.stiffness_n_per_m;
    let mass = cfg.robot.end_mass_kg;
    let mut sim = Sim::new(cfg, vec![]).unwrap();
    for _ in 0..3000 {
        sim.step(&[]).unwrap();
    }
    let penetration = 0.04 - sim.state.head_pos.z;
    let expected = mass * 9.81 / (2.0 * k1);
    assert!((penetration - expected).abs() < 1e-3 * expected, "{penetration} vs {expected}");
    let imu = sim.sensors().imu_specific_force;
    assert!((imu - Vec3::new(0.0, 0.0, 9.81)).norm() < 1e-6, "IMU at rest reads +g: {imu:?}");
}

/// A single link on a slope of `tan_slope` along its axis (gravity tilted);
/// returns its speed after 2 s, starting from rest.
fn speed_on_incline(tan_slope: f64) -> f64 {
    let mut cfg = SimConfig::default();
    cfg.robot.n_links = 1;
    let angle = tan_slope.atan();
    cfg.gravity_mps2 = [-9.81 * angle.sin(), 0.0, -9.81 * angle.cos()];
    let mut sim = Sim::new(cfg, vec![]).unwrap();
    for _ in 0..2000 {
        sim.step(&[]).unwrap();
    }
    sim.com_velocity().norm()
}

#[test]
fn incline_below_static_friction_sticks() {
    // tan α = 0.45 < μ_s = 0.6: no acceleration, only the documented creep of
    // the smoothed law (see `contact`), a hundred times slower than sliding.
    let creep = speed_on_incline(0.45);
    assert!(creep < 0.012, "creep speed {creep} m/s");
}

#[test]
fn incline_above_static_friction_slides() {
    // tan α = 0.7 > μ_s: m v̇ = m g (sin α − μ_c cos α) − 2 μ_v v (two spheres),
    // so v(t) = a/k (1 − e^(−k t)) with k = 2 μ_v / m.
    let speed = speed_on_incline(0.7);
    let angle = 0.7f64.atan();
    let accel = 9.81 * (angle.sin() - 0.5 * angle.cos());
    let k = 2.0 * 0.5 / 0.8;
    let analytic = accel / k * (1.0 - (-k * 2.0f64).exp());
    assert!((speed - analytic).abs() < 0.03 * analytic, "speed {speed}, analytic {analytic}");
}

#[test]
fn sliding_link_stops_at_coulomb_distance() {
    let mut cfg = SimConfig::default();
    cfg.robot.n_links = 1;
    let mut sim = Sim::new(cfg, vec![]).unwrap();
    for _ in 0..200 {
        sim.step(&[]).unwrap(); // settle
    }
    let x0 = sim.state.head_pos.x;
    sim.state.head_vel.lin.x = 1.0;
    for _ in 0..3000 {
        sim.step(&[]).unwrap();
    }
    let travelled = sim.state.head_pos.x - x0;
    // v²/(2 μ g) with μ between μ_c (fast) and μ_s (slow); viscous shortens it a little.
    let (lo, hi) = (1.0 / (2.0 * 0.6 * 9.81), 1.0 / (2.0 * 0.5 * 9.81));
    assert!(travelled > 0.9 * lo && travelled < hi, "travelled {travelled}, expected in [{lo}, {hi}]");
    assert!(sim.com_velocity().norm() < 1e-3);
}

#[test]
fn dropped_chain_comes_to_rest_without_jitter() {
    let mut sim = Sim::new(SimConfig::default(), vec![]).unwrap();
    sim.state.head_pos.z = 0.3;
    sim.state.head_rot = nalgebra::UnitQuaternion::from_euler_angles(0.2, 0.1, 0.5);
    for (j, q) in sim.state.joint_pos.iter_mut().enumerate() {
        *q = 0.2 * (j as f64).sin();
    }
    for _ in 0..5000 {
        sim.step(&[0.0; 11]).unwrap();
    }
    let com0 = sim.com();
    assert!(sim.kinetic_energy() < 1e-5, "KE after 5 s: {}", sim.kinetic_energy());
    for _ in 0..5000 {
        sim.step(&[0.0; 11]).unwrap();
    }
    let creep = (sim.com() - com0).norm();
    assert!(creep < 1e-4, "lying still must not creep: moved {creep} m in 5 s");
    assert!(sim.last_contacts() >= 12, "lies on the ground: {} contacts", sim.last_contacts());
}

/// A straight chain lying along +x pushed at 1.5 m/s toward a wall whose
/// face is `wall_x`; friction alone would stop it about 0.22 m on, so the
/// head starts closer than that and must hit the wall (asserted).
fn push_into_wall(walls: Vec<WallBox>, wall_x: f64, head: (f64, f64)) -> f64 {
    let mut sim = Sim::new(SimConfig::default(), walls).unwrap();
    sim.place_lying(head.0, head.1, 0.0);
    sim.state.head_vel.lin.x = 1.5;
    let mut front = f64::NEG_INFINITY;
    let mut deepest: f64 = 0.0;
    for _ in 0..2000 {
        sim.step(&[0.0; 11]).unwrap();
        front = front.max(sim.state.head_pos.x + 0.075);
        deepest = deepest.max(sim.wall_report().max_penetration_m);
    }
    assert!(deepest > 0.0, "the head never reached the wall");
    assert!(sim.com_velocity().norm() < 0.05, "stopped: {}", sim.com_velocity().norm());
    front - wall_x
}

#[test]
fn link_pushed_into_a_wall_is_stopped() {
    let wall = WallBox::block([0.4, -1.0], [0.5, 1.0], 0.3);
    let overshoot = push_into_wall(vec![wall], 0.4, (0.25, 0.0));
    assert!(overshoot < 0.01, "head went {overshoot} m into the wall");
}

#[test]
fn link_pushed_into_a_rock_is_stopped() {
    // A rock of radius 0.2 m whose near side, on the head's line, is x = 0.4.
    let rock = WallBox::rock([0.6, 0.0], 0.2, 0.3);
    let overshoot = push_into_wall(vec![rock], 0.4, (0.25, 0.0));
    assert!(overshoot < 0.01, "head went {overshoot} m into the rock");
}

#[test]
fn wall_stops_the_robot_in_a_20x20_layout_too() {
    // Grid of 20 × 20 cells of 3 m with walls on every cell boundary but gaps, like a maze.
    let mut walls = Vec::new();
    for i in 0..=20 {
        for k in 0..20 {
            let (a, b) = (i as f64 * 3.0, k as f64 * 3.0);
            if (i + k) % 3 != 0 || i == 0 || i == 20 {
                walls.push(WallBox::block([a - 0.05, b], [a + 0.05, b + 3.0], 0.3));
                walls.push(WallBox::block([b, a - 0.05], [b + 3.0, a + 0.05], 0.3));
            }
        }
    }
    assert!(walls.len() > 500);
    // Cell (10, 11) spans x ∈ [30, 33], y ∈ [33, 36]; (i, k) = (11, 11) has a wall at x = 33.
    let overshoot = push_into_wall(walls, 32.95, (32.8, 34.5));
    assert!(overshoot < 0.01, "head went {overshoot} m into the wall");
}

#[test]
fn joint_limit_stops_a_driven_joint() {
    let mut sim = tumbling(zero_gravity());
    sim.state.head_vel = Motion::zero();
    let mut tq = [0.0; 11];
    tq[4] = 10.0;
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        sim.step(&tq).unwrap();
        worst = worst.max(sim.state.joint_pos[4]);
    }
    let limit = std::f64::consts::FRAC_PI_2;
    assert!(worst > limit - 0.05 && worst < limit + 0.3, "joint reached {worst}, limit {limit}");
}

#[test]
fn divergence_is_an_error_not_a_panic() {
    let mut cfg = SimConfig::default();
    cfg.ground.stiffness_n_per_m = 1e12; // far beyond what dt = 1 ms can integrate
    let mut sim = Sim::new(cfg, vec![]).unwrap();
    sim.state.head_pos.z = 0.2;
    let mut result = Ok(());
    for _ in 0..2000 {
        result = sim.step(&[0.0; 11]);
        if result.is_err() {
            break;
        }
    }
    assert!(matches!(result, Err(SimError::Diverged { .. })), "{result:?}");
}

#[test]
fn bad_config_values_are_rejected_naming_the_field() {
    type Breaker = Box<dyn Fn(&mut SimConfig)>;
    let cases: Vec<(&str, Breaker)> = vec![
        ("dt_s", Box::new(|c| c.dt_s = 0.0)),
        ("dt_s", Box::new(|c| c.dt_s = f64::NAN)),
        ("robot.link_mass_kg", Box::new(|c| c.robot.link_mass_kg = -1.0)),
        ("robot.end_mass_kg", Box::new(|c| c.robot.end_mass_kg = f64::INFINITY)),
        ("robot.link_length_m", Box::new(|c| c.robot.link_length_m = 0.0)),
        ("robot.link_radius_m", Box::new(|c| c.robot.link_radius_m = -0.1)),
        ("ground.stiffness_n_per_m", Box::new(|c| c.ground.stiffness_n_per_m = 0.0)),
        ("wall.stiffness_n_per_m", Box::new(|c| c.wall.stiffness_n_per_m = f64::NAN)),
        ("ground.damping_ns_per_m", Box::new(|c| c.ground.damping_ns_per_m = -5.0)),
    ];
    for (field, break_it) in cases {
        let mut cfg = SimConfig::default();
        break_it(&mut cfg);
        let err = Sim::new(cfg, vec![]).unwrap_err().to_string();
        assert!(err.contains(field), "error for {field} was: {err}");
    }
    let err = SimConfig::from_toml("dt_s = -0.001").unwrap_err().to_string();
    assert!(err.contains("dt_s"), "{err}");
    let err = SimConfig::from_toml("[robot]\nlink_mass = 1.0").unwrap_err().to_string();
    assert!(err.contains("link_mass"), "{err}");
}

#[test]
fn wall_report_tells_a_body_beside_a_wall_from_one_on_top() {
    // A 0.1 m wall across x ∈ [0.95, 1.05] (like a maze wall at x = 1).
    let wall = WallBox::block([0.95, -2.0], [1.05, 2.0], 0.2);
    let mut sim = Sim::new(SimConfig::default(), vec![wall]).unwrap();
    let r = SimConfig::default().robot.link_radius_m;
    // Lying along y with the sphere surfaces just touching the wall face:
    // beside it, not over it, and (at rest) no penetration.
    sim.place_lying(0.95 - r, 0.8, -std::f64::consts::FRAC_PI_2);
    let beside = sim.wall_report();
    assert!(!beside.over_wall);
    assert!(beside.max_penetration_m < 1e-9, "touching only: {}", beside.max_penetration_m);
    // 5 mm into the face: a penetration of 5 mm, still not over.
    sim.place_lying(0.95 - r + 0.005, 0.8, -std::f64::consts::FRAC_PI_2);
    let pressed = sim.wall_report();
    assert!(!pressed.over_wall);
    assert!((pressed.max_penetration_m - 0.005).abs() < 1e-9, "{}", pressed.max_penetration_m);
    // Lying along the wall's top: over it.
    sim.place_lying(1.0, 0.8, -std::f64::consts::FRAC_PI_2);
    sim.state.head_pos.z = 0.2 + r;
    assert!(sim.wall_report().over_wall);
    // Lifted above the footprint but lower than the top (inside the box): not "over".
    sim.state.head_pos.z = 0.2 + r - 0.01;
    assert!(!sim.wall_report().over_wall);
}

#[test]
fn wall_contact_is_stiff_enough_that_a_pushed_body_stays_within_a_centimetre() {
    // The body driven into a 1 m wall at 1.5 m/s (faster than any gait) sinks
    // less than 1 cm into it: a sphere 4 cm inside a wall is not contact.
    let wall = WallBox::block([0.4, -1.0], [0.5, 1.0], 1.0);
    let mut sim = Sim::new(SimConfig::default(), vec![wall]).unwrap();
    sim.place_lying(0.25, 0.0, 0.0);
    sim.state.head_vel.lin.x = 1.5;
    let mut deepest: f64 = 0.0;
    for _ in 0..2000 {
        sim.step(&[0.0; 11]).unwrap();
        deepest = deepest.max(sim.wall_report().max_penetration_m);
    }
    assert!(deepest > 0.0, "the body reached the wall");
    assert!(deepest < 0.01, "deepest penetration {deepest} m");
}

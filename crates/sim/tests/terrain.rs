//! Heightfield ground (SPEC §8): the flat special case, slopes with and
//! without friction, the normal's direction, energy in a frictionless
//! valley, and bit-identical terrain from one seed.

use slither_sim::{Sim, SimConfig};

fn on(terrain: &str, seed: u64, cfg: SimConfig) -> Sim {
    Sim::new(SimConfig { terrain: terrain.parse().unwrap(), terrain_seed: seed, ..cfg }, vec![]).unwrap()
}

/// Torques that make the whole body move and touch the ground everywhere.
fn wiggle(step: usize) -> Vec<f64> {
    (0..11).map(|j| 4.0 * ((step as f64) * 0.01 + j as f64).sin()).collect()
}

#[test]
fn a_flat_heightfield_gives_the_same_contact_as_the_plane() {
    for flat_heightfield in ["slope:0", "rough:0"] {
        let mut plane = on("flat", 0, SimConfig::default());
        let mut field = on(flat_heightfield, 0, SimConfig::default());
        assert!(plane.terrain().is_none() && field.terrain().is_some(), "{flat_heightfield} takes the heightfield path");
        for k in 0..3000 {
            plane.step(&wiggle(k)).unwrap();
            field.step(&wiggle(k)).unwrap();
        }
        let (a, b) = (&plane.state, &field.state);
        let gap = (a.head_pos - b.head_pos).norm()
            + a.joint_pos.iter().zip(&b.joint_pos).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
            + (a.head_vel.lin - b.head_vel.lin).norm();
        assert!(gap < 1e-12, "{flat_heightfield}: gap {gap:e} after 3 s of contact");
        assert!(plane.last_contacts() > 0);
    }
}

/// One link lying along a `deg` slope that rises toward +x, released from
/// rest: its velocity after `seconds` (world, m/s).
fn slide(deg: f64, seconds: f64, frictionless: bool) -> nalgebra::Vector3<f64> {
    let mut cfg = SimConfig::default();
    cfg.robot.n_links = 1;
    if frictionless {
        cfg.ground.mu_static = 0.0;
        cfg.ground.mu_coulomb = 0.0;
        cfg.ground.mu_viscous_ns_per_m = 0.0;
    }
    let mut sim = on(&format!("slope:{deg}"), 0, cfg);
    sim.place_lying(0.0, 0.0, 0.0);
    for _ in 0..(seconds * 1000.0) as usize {
        sim.step(&[]).unwrap();
    }
    sim.com_velocity()
}

#[test]
fn a_body_rests_on_a_slope_below_the_friction_angle_and_slides_above_it() {
    // Below: tan 20° = 0.36 < μ_s = 0.6. The smoothed law creeps (see
    // `contact`): measured 7.0 mm/s after 2 s, a seventieth of sliding at 38°.
    let creep = slide(20.0, 2.0, false).norm();
    eprintln!("creep on 20°: {creep:.5} m/s");
    assert!(creep < 0.01, "creep {creep} m/s on 20°");
    // Above: tan 38° = 0.78 > μ_s; m v̇ = m g (sin α − μ_c cos α) − 2 μ_v v
    // (two spheres), so v(t) = a/k (1 − e^(−k t)) with k = 2 μ_v / m.
    let v = slide(38.0, 2.0, false);
    let angle = 38f64.to_radians();
    let accel = 9.81 * (angle.sin() - 0.5 * angle.cos());
    let k = 2.0 * 0.5 / 0.8;
    let analytic = accel / k * (1.0 - (-k * 2.0f64).exp());
    assert!((v.norm() - analytic).abs() < 0.03 * analytic, "speed {} vs analytic {analytic}", v.norm());
    assert!(v.x < 0.0 && v.z < 0.0, "slides downhill (toward −x, down): {v:?}");
}

#[test]
fn the_normal_on_a_sloped_heightfield_points_out_of_the_ground() {
    // Frictionless, the ground can only push along its normal: the body then
    // accelerates straight down the slope at g·sin α. A normal tilted the
    // wrong way would send it across or up the slope, or at another rate.
    let v = slide(15.0, 1.0, true);
    let angle = 15f64.to_radians();
    let along = v.x * angle.cos() + v.z * angle.sin();
    assert!((along + 9.81 * angle.sin() * 1.0).abs() < 0.02 * 9.81 * angle.sin(), "down-slope speed {along} vs {}", -9.81 * angle.sin());
    assert!(v.y.abs() < 1e-9, "no sideways motion: {v:?}");
    assert!((v.z / v.x - angle.tan()).abs() < 0.01, "parallel to the ground: {v:?}");
}

/// Kinetic + gravitational + the ground springs' stored energy, J.
fn mechanical_energy(sim: &Sim) -> f64 {
    let t = sim.terrain().expect("on terrain");
    let (k, r) = (sim.model().config.ground.stiffness_n_per_m, sim.model().config.robot.link_radius_m);
    let mut spring = 0.0;
    for (frame, link) in sim.link_frames().iter().zip(&sim.model().links) {
        for centre in &link.spheres {
            let p = frame.pos + frame.rot * centre;
            let (h, g) = t.height_and_gradient(p.x, p.y);
            let depth = r - (p.z - h) / (1.0 + g[0] * g[0] + g[1] * g[1]).sqrt();
            spring += 0.5 * k * depth.max(0.0).powi(2);
        }
    }
    sim.kinetic_energy() + sim.potential_energy() + spring
}

#[test]
fn no_energy_gain_in_a_frictionless_valley() {
    // Long bumps (2 m) of 5 cm RMS make valleys; a frictionless, undamped
    // three-link body released on a hillside slides and rolls between them
    // for 20 s, trading up to 5 J between kinetic and potential energy. The
    // normal law along the tangent plane's normal is conservative up to a
    // curvature term (sphere radius × the change of the normal): measured,
    // the energy never rises more than 1.3 % of that exchange above its
    // start (0.5 % at dt 0.25 ms), and it ends lower than it began.
    let mut cfg = SimConfig::default();
    cfg.robot.n_links = 3;
    cfg.ground.mu_static = 0.0;
    cfg.ground.mu_coulomb = 0.0;
    cfg.ground.mu_viscous_ns_per_m = 0.0;
    cfg.ground.damping_ns_per_m = 0.0;
    cfg.robot.joint_damping_nms = 0.0;
    let mut sim = on("rough:0.05:2.0", 9, cfg);
    sim.place_lying(0.7, 0.3, 0.4);
    let e0 = mechanical_energy(&sim);
    let (mut peak_gain, mut peak_kinetic) = (f64::NEG_INFINITY, 0.0f64);
    for _ in 0..20_000 {
        sim.step(&[0.0, 0.0]).unwrap();
        peak_gain = peak_gain.max(mechanical_energy(&sim) - e0);
        peak_kinetic = peak_kinetic.max(sim.kinetic_energy());
    }
    assert!(peak_kinetic > 1.0, "the body moves ({peak_kinetic} J)");
    assert!(peak_gain < 0.02 * peak_kinetic, "energy rose by {peak_gain} J (kinetic up to {peak_kinetic} J)");
    assert!(mechanical_energy(&sim) <= e0, "no net gain over 20 s");
}

#[test]
fn a_terrain_with_the_same_seed_is_bit_identical() {
    let run = |seed| {
        let mut sim = on("rough:0.05+patches:0.3-1.0", seed, SimConfig::default());
        sim.place_lying(1.0, 2.0, 0.5);
        for k in 0..2000 {
            sim.step(&wiggle(k)).unwrap();
        }
        (sim.state.head_pos, sim.state.joint_pos.clone())
    };
    let (a, b, c) = (run(4), run(4), run(5));
    assert_eq!(a.0.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), b.0.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    assert_eq!(a.1, b.1);
    assert_ne!(a.0, c.0, "another seed, another ground");
}

#[test]
fn walls_stand_on_the_terrain() {
    // A wall 1 m tall on a 10° slope: its top follows the ground, so a body
    // lying beside it is neither inside it nor over it.
    let wall = slither_sim::WallBox::block([2.0, -1.0], [2.1, 1.0], 1.0);
    let cfg = SimConfig { terrain: "slope:10".parse().unwrap(), ..SimConfig::default() };
    let mut sim = Sim::new(cfg, vec![wall]).unwrap();
    sim.place_lying(1.8, 0.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..500 {
        sim.step(&[0.0; 11]).unwrap();
    }
    let report = sim.wall_report();
    assert!(!report.over_wall, "beside the wall, not on it");
    assert!(report.max_penetration_m < 0.01);
}

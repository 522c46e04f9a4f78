//! The range sensor: exact ranges to boxes, noise of the configured size,
//! beams through gaps and over low walls, seeded, refusing bad settings.

use slither_sim::{RangeSensor, RangeSensorConfig, Sim, SimConfig, WallBox};

fn wall(min: [f64; 2], max: [f64; 2], height_m: f64) -> WallBox {
    WallBox::block(min, max, height_m)
}

/// The default robot lying with its head near (x, y), facing `heading`.
fn robot(walls: Vec<WallBox>, x: f64, y: f64, heading: f64) -> Sim {
    let mut sim = Sim::new(SimConfig::default(), walls).unwrap();
    sim.place_lying(x, y, heading);
    sim
}

fn exact(beams: usize) -> RangeSensorConfig {
    RangeSensorConfig { beams, noise_sigma_m: 0.0, noise_per_m: 0.0, dropout: 0.0, max_range_m: 20.0, ..RangeSensorConfig::default() }
}

#[test]
fn ranges_to_a_box_are_exact_at_known_poses() {
    // A wall whose face is the plane x = 3 between y = -4 and 4.
    for (x, y, heading) in [(0.0, 0.0, 0.0), (-1.3, 0.7, 0.4), (0.5, -1.0, -0.9)] {
        let sim = robot(vec![wall([3.0, -4.0], [3.5, 4.0], 1.0)], x, y, heading);
        let cfg = exact(72);
        let scan = RangeSensor::new(cfg.clone()).unwrap().scan(&sim);
        let [ox, oy] = scan.origin;
        let mut hits = 0;
        for (k, &r) in scan.ranges_m.iter().enumerate() {
            let a = scan.heading_rad + cfg.beam_angle_rad(k);
            let expected = if a.cos() > 0.0 {
                let t = (3.0 - ox) / a.cos();
                let at_y = oy + t * a.sin();
                if (-4.0..=4.0).contains(&at_y) && t <= cfg.max_range_m { Some(t) } else { None }
            } else {
                None
            };
            match expected {
                Some(t) => {
                    assert!((r - t).abs() < 1e-9, "pose ({x}, {y}, {heading}) beam {k}: {r} against {t}");
                    hits += 1;
                }
                None => assert!(r.is_infinite(), "pose ({x}, {y}, {heading}) beam {k}: {r}, no wall there"),
            }
        }
        assert!(hits >= 10, "{hits} beams hit the wall");
    }
}

#[test]
fn ranges_to_a_rock_are_exact_at_known_poses() {
    // A rock of radius 0.4 m about (3, 0.5): the ray–circle intersection.
    let (c, radius) = ([3.0, 0.5], 0.4);
    for (x, y, heading) in [(0.0, 0.0, 0.0), (-1.0, 1.5, -0.3), (0.8, -0.6, 1.1)] {
        let sim = robot(vec![WallBox::rock(c, radius, 1.0)], x, y, heading);
        let cfg = exact(360);
        let scan = RangeSensor::new(cfg.clone()).unwrap().scan(&sim);
        let [ox, oy] = scan.origin;
        let mut hits = 0;
        for (k, &r) in scan.ranges_m.iter().enumerate() {
            let a = scan.heading_rad + cfg.beam_angle_rad(k);
            let (px, py) = (ox - c[0], oy - c[1]);
            let half_b = px * a.cos() + py * a.sin();
            let disc = half_b * half_b - (px * px + py * py - radius * radius);
            let expected = (disc >= 0.0 && half_b < 0.0).then(|| -half_b - disc.sqrt());
            match expected {
                Some(t) => {
                    assert!((r - t).abs() < 1e-9, "pose ({x}, {y}, {heading}) beam {k}: {r} against {t}");
                    hits += 1;
                }
                None => assert!(r.is_infinite(), "pose ({x}, {y}, {heading}) beam {k}: {r}, no rock there"),
            }
        }
        assert!(hits >= 3, "{hits} beams hit the rock");
    }
}

#[test]
fn range_noise_has_the_configured_deviation() {
    let sim = robot(vec![wall([3.0, -4.0], [3.5, 4.0], 1.0)], 0.0, 0.0, 0.0);
    let sigma = 0.02;
    let cfg = RangeSensorConfig { noise_sigma_m: sigma, seed: 11, fov_deg: 1.0, ..exact(1) };
    let truth = RangeSensor::new(RangeSensorConfig { noise_sigma_m: 0.0, ..cfg.clone() }).unwrap().scan(&sim).ranges_m[0];
    let mut sensor = RangeSensor::new(cfg).unwrap();
    let samples: Vec<f64> = (0..10_000).map(|_| sensor.scan(&sim).ranges_m[0] - truth).collect();
    let n = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / n;
    let std = (samples.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!((std / sigma - 1.0).abs() < 0.03, "σ {std} against {sigma}");
    assert!(mean.abs() < 3.0 * sigma / n.sqrt() + 1e-12, "unbiased: mean error {mean}");
}

#[test]
fn a_beam_through_a_gap_sees_past_and_a_low_wall_is_seen_over() {
    // Two boxes leaving a 0.6 m gap straight ahead, a far wall behind them,
    // and a kerb lower than the beam plane to the side.
    let walls = vec![
        wall([2.0, -3.0], [2.3, -0.3], 1.0),
        wall([2.0, 0.3], [2.3, 3.0], 1.0),
        wall([6.0, -3.0], [6.3, 3.0], 1.0),
        wall([-0.5, 2.0], [0.5, 2.2], 0.01),
    ];
    let sim = robot(walls, 0.0, 0.0, 0.0);
    let cfg = RangeSensorConfig { beams: 4, ..exact(4) };
    let scan = RangeSensor::new(cfg.clone()).unwrap().scan(&sim);
    let [ox, _] = scan.origin;
    // Beam 2 of 4 all around points along the heading (angle 0).
    assert_eq!(cfg.beam_angle_rad(2), 0.0);
    let ahead = scan.ranges_m[2];
    let h = scan.heading_rad;
    assert!((ahead - (6.0 - ox) / h.cos()).abs() < 1e-6, "through the gap to the far wall: {ahead}");
    assert!(scan.height_m > 0.01, "the beam plane is above the kerb");
    assert!(scan.ranges_m[3].is_infinite(), "over the kerb to the left, nothing: {}", scan.ranges_m[3]);
}

#[test]
fn scans_are_seeded_rate_limited_and_dropouts_return_nan() {
    let sim = robot(vec![wall([3.0, -4.0], [3.5, 4.0], 1.0)], 0.0, 0.0, 0.0);
    let cfg = RangeSensorConfig { dropout: 0.3, seed: 5, ..RangeSensorConfig::default() };
    let (a, b) = (RangeSensor::new(cfg.clone()).unwrap().scan(&sim), RangeSensor::new(cfg.clone()).unwrap().scan(&sim));
    let c = RangeSensor::new(RangeSensorConfig { seed: 6, ..cfg.clone() }).unwrap().scan(&sim);
    assert_ne!(format!("{:?}", a.ranges_m), format!("{:?}", c.ranges_m), "another seed, other noise");
    assert_eq!(format!("{:?}", a.ranges_m), format!("{:?}", b.ranges_m), "the same seed, the same scan");
    let all_dropped = RangeSensor::new(RangeSensorConfig { dropout: 1.0, ..cfg.clone() }).unwrap().scan(&sim);
    assert!(all_dropped.ranges_m.iter().all(|r| r.is_nan()));
    // 10 Hz: one scan now, none until 0.1 s later.
    let mut sensor = RangeSensor::new(cfg).unwrap();
    assert!(sensor.poll(&sim).is_some() && sensor.poll(&sim).is_none());
}

#[test]
fn bad_settings_are_refused_naming_the_value_and_its_range() {
    for (cfg, names) in [
        (RangeSensorConfig { beams: 0, ..RangeSensorConfig::default() }, "beams must be 1 to 4096, got 0"),
        (RangeSensorConfig { fov_deg: 400.0, ..RangeSensorConfig::default() }, "fov_deg must be in (0, 360], got 400"),
        (RangeSensorConfig { max_range_m: 0.01, ..RangeSensorConfig::default() }, "min_range_m < max_range_m"),
        (RangeSensorConfig { noise_sigma_m: f64::NAN, ..RangeSensorConfig::default() }, "noise_sigma_m"),
        (RangeSensorConfig { noise_per_m: -0.1, ..RangeSensorConfig::default() }, "noise_per_m must be a finite number ≥ 0, got -0.1"),
        (RangeSensorConfig { dropout: 1.5, ..RangeSensorConfig::default() }, "dropout must be in [0, 1], got 1.5"),
        (RangeSensorConfig { rate_hz: -1.0, ..RangeSensorConfig::default() }, "rate_hz must be in (0, 1000], got -1"),
    ] {
        let e = RangeSensor::new(cfg).unwrap_err().to_string();
        assert!(e.contains(names) && e.lines().count() == 1, "{e}");
    }
}

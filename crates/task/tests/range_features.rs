//! The range features of the `paper-21+sectors-8` layout (SPEC §9): the
//! nearest wall in each 45° sector around the frame's heading, over the
//! 4 m reach, from beams cast at the head; appended to the paper's 21.

use slither_learn::Env;
use slither_sim::WallBox;
use slither_task::{
    ArenaWalls, BEAMS_PER_SECTOR, LocalNavConfig, LocalNavEnv, OBS_DIM, ObservationLayout, RANGE_FEATURE_MAX_M, RANGE_SECTORS, Robot,
    range_features,
};

/// The robot lying straight, head near the origin facing +x, a wall across
/// its way whose near face is at x = 2.
fn before_a_wall() -> Robot {
    let cfg = LocalNavConfig::default();
    Robot::new(&cfg.sim, &cfg.gait, vec![WallBox::block([2.0, -20.0], [2.1, 20.0], 1.0)]).unwrap()
}

#[test]
fn each_sector_sees_its_nearest_wall_over_the_reach() {
    let robot = before_a_wall();
    let head = robot.sim.state.head_pos;
    let gap = 2.0 - head.x;
    // The beam nearest the wall's normal in a sector of 4 is 1/8 of 45° off it.
    let sector_rad = std::f64::consts::TAU / RANGE_SECTORS as f64;
    let nearest = |centre_rad: f64| {
        (0..BEAMS_PER_SECTOR)
            .map(|b| centre_rad + ((b as f64 + 0.5) / BEAMS_PER_SECTOR as f64 - 0.5) * sector_rad)
            .map(|a| if a.cos() > 0.0 { (gap / a.cos()).min(RANGE_FEATURE_MAX_M) } else { RANGE_FEATURE_MAX_M })
            .fold(RANGE_FEATURE_MAX_M, f64::min)
            / RANGE_FEATURE_MAX_M
    };
    let ahead = range_features(&robot.sim, 0.0);
    for (s, &f) in ahead.iter().enumerate() {
        let expected = nearest(s as f64 * sector_rad);
        assert!((f as f64 - expected).abs() < 1e-5, "sector {s}: {f} against {expected}");
    }
    assert!(ahead[0] < 0.6 && ahead[2] == 1.0 && ahead[4] == 1.0, "{ahead:?}");
    // Facing a quarter turn left, the wall is on the right: two sectors
    // clockwise of where it was.
    let left = range_features(&robot.sim, std::f64::consts::FRAC_PI_2);
    for s in 0..RANGE_SECTORS {
        assert!((left[(s + RANGE_SECTORS - 2) % RANGE_SECTORS] - ahead[s]).abs() < 1e-5, "{left:?} {ahead:?}");
    }
}

#[test]
fn the_layout_appends_them_to_the_papers_21_and_open_ground_reads_clear() {
    let open = LocalNavConfig { observation: ObservationLayout::Paper21Sectors8, ..LocalNavConfig::default() };
    let mut env = LocalNavEnv::new(open.clone()).unwrap();
    assert_eq!(env.obs_dim(), OBS_DIM + RANGE_SECTORS);
    let obs = env.reset(3);
    assert_eq!(obs.len(), 29);
    assert!(obs[OBS_DIM..].iter().all(|&f| f == 1.0), "{:?}", &obs[OBS_DIM..]);
    let paper = LocalNavEnv::new(LocalNavConfig::default()).unwrap().reset(3);
    assert_eq!(&obs[..OBS_DIM], &paper[..], "the first 21 are the paper's");

    // In a 3 m arena every direction has a wall within reach.
    let walled = LocalNavConfig { walls: Some(ArenaWalls { side_m: 3.0, goal_clearance_m: 0.5, ..ArenaWalls::default() }), ..open };
    let obs = LocalNavEnv::new(walled).unwrap().reset(3);
    assert!(obs[OBS_DIM..].iter().all(|&f| f < 1.0 && f > 0.0), "{:?}", &obs[OBS_DIM..]);
}

use slither_gait::*;
use slither_nav::*;
use slither_sim::*;
fn main() {
    let s = SimConfig::default();
    let g = GaitConfig::default();
    let t = std::time::Instant::now();
    for (name, p) in [
        ("sidewind", CpgParams::SIDEWIND),
        ("dyaw+", CpgParams { offset_yaw: 0.1, ..CpgParams::SIDEWIND }),
        ("dyaw-", CpgParams { offset_yaw: -0.1, ..CpgParams::SIDEWIND }),
        ("mirror", CpgParams { omega_rad_per_tick: -0.1, lag_yaw: -1.0, lag_pitch: -1.0, ..CpgParams::SIDEWIND }),
        ("lag+pitch-", CpgParams { lag_pitch: -1.0, ..CpgParams::SIDEWIND }),
    ] {
        let r = run_open_loop(&s, &g, p, 20.0, 0.05).unwrap();
        println!("{name}: {:?}", r.summary);
    }
    println!("{:?}", t.elapsed());
}

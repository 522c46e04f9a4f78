//! Open-loop gaits: fixed CPG parameters driving the simulated robot.

use std::fmt::Write as _;

use serde::Serialize;

use crate::TaskError;
use crate::robot::{NoObserver, TickObserver};
use slither_gait::{CpgParams, GaitConfig, GaitController};
use slither_sim::{Sim, SimConfig, Vec3};

/// What an open-loop run recorded, sampled every `sample_dt_s`.
#[derive(Clone, Debug)]
pub struct GaitRun {
    /// Sample times, s (gait starts at 0).
    pub times: Vec<f64>,
    /// Centre of mass at each sample, m.
    pub com: Vec<Vec3>,
    /// Joint targets (CPG output) at each sample, rad.
    pub joint_target: Vec<Vec<f64>>,
    /// Measured joint angles at each sample, rad.
    pub joint_pos: Vec<Vec<f64>>,
    /// Figures of merit.
    pub summary: GaitSummary,
}

impl GaitRun {
    /// `com.csv`: time and CoM, a row per sample.
    pub fn com_csv(&self) -> String {
        let mut csv = String::from("time_s,x_m,y_m,z_m\n");
        for (t, c) in self.times.iter().zip(&self.com) {
            let _ = writeln!(csv, "{t:.3},{:.5},{:.5},{:.5}", c.x, c.y, c.z);
        }
        csv
    }

    /// (time, measured angles, target angles) per sample, as the joint plots take them.
    pub fn joint_samples(&self) -> Vec<(f64, &[f64], &[f64])> {
        self.times
            .iter()
            .zip(&self.joint_pos)
            .zip(&self.joint_target)
            .map(|((&t, q), target)| (t, q.as_slice(), target.as_slice()))
            .collect()
    }

    /// `joints.csv`: time, every joint's target, then every joint's measured angle.
    pub fn joints_csv(&self) -> String {
        let nj = self.joint_pos.first().map_or(0, Vec::len);
        let mut csv = String::from("time_s");
        for kind in ["target", "measured"] {
            for j in 1..=nj {
                let _ = write!(csv, ",{kind}_{j}_rad");
            }
        }
        csv.push('\n');
        for ((t, target), measured) in self.times.iter().zip(&self.joint_target).zip(&self.joint_pos) {
            let _ = write!(csv, "{t:.3}");
            for v in target.iter().chain(measured) {
                let _ = write!(csv, ",{v:.5}");
            }
            csv.push('\n');
        }
        csv
    }
}

/// The `count` fastest gaits of [`sweep`], a line each.
pub fn sweep_text(results: &[(CpgParams, GaitSummary)], count: usize) -> String {
    let mut text = String::new();
    for (p, s) in results.iter().take(count) {
        let _ = writeln!(
            text,
            "  R_yaw {:.2} R_pitch {:.2} θ {:.2}: {:.3} m/s, heading {:+.0}°",
            p.amplitude_yaw, p.amplitude_pitch, p.lag_yaw, s.mean_speed_mps, s.heading_change_deg
        );
    }
    text
}

/// `sweep.csv`: the 7 parameters and the figures of merit of each gait of [`sweep`].
pub fn sweep_csv(results: &[(CpgParams, GaitSummary)]) -> String {
    let mut csv =
        String::from("r_yaw,r_pitch,omega,lag_yaw,lag_pitch,offset_yaw,offset_pitch,distance_m,mean_speed_mps,heading_change_deg\n");
    for (p, s) in results {
        let v = p.as_array();
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{:.4},{:.4},{:.1}",
            v[0], v[1], v[2], v[3], v[4], v[5], v[6], s.distance_m, s.mean_speed_mps, s.heading_change_deg
        );
    }
    csv
}

/// The `slither gait --json` fields (SPEC §7).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct GaitSummary {
    /// CoM displacement start → end, m.
    pub distance_m: f64,
    /// `distance_m` over the run time, m/s.
    pub mean_speed_mps: f64,
    /// Change of the direction of travel, deg, counter-clockwise positive
    /// (unwrapped, so a full circle reads 360).
    pub heading_change_deg: f64,
    /// Gait duration, s.
    pub seconds: f64,
}

impl GaitSummary {
    /// One line for people about the gait called `name`.
    pub fn text(&self, name: &str) -> String {
        format!(
            "{name}: {:.2} m in {:.0} s ({:.3} m/s), heading of travel {:+.1}°",
            self.distance_m, self.seconds, self.mean_speed_mps, self.heading_change_deg
        )
    }
}

/// How long the robot settles, unactuated, before an open-loop gait
/// starts; the run's times count from its end, s.
pub const SETTLE_S: f64 = 0.5;

/// Lets the robot settle for [`SETTLE_S`], then runs `params` for `seconds`.
pub fn run_open_loop(
    sim_config: &SimConfig,
    gait_config: &GaitConfig,
    params: CpgParams,
    seconds: f64,
    sample_dt_s: f64,
) -> Result<GaitRun, TaskError> {
    run_open_loop_observed(sim_config, gait_config, params, seconds, sample_dt_s, &mut NoObserver)
}

/// [`run_open_loop`], showing `observer` the simulator at every sample
/// (its answer is ignored: the run always lasts `seconds`).
pub fn run_open_loop_observed(
    sim_config: &SimConfig,
    gait_config: &GaitConfig,
    params: CpgParams,
    seconds: f64,
    sample_dt_s: f64,
    observer: &mut impl TickObserver,
) -> Result<GaitRun, TaskError> {
    let mut sim = Sim::new(sim_config.clone(), vec![])?;
    let nj = sim.model().n_joints();
    let mut gait = GaitController::new(gait_config.clone(), nj, sim_config.robot.torque_limit_nm)?;
    let dt = sim_config.dt_s;
    let zero = vec![0.0; nj];
    for _ in 0..(SETTLE_S / dt).round() as usize {
        sim.step(&zero)?;
    }
    gait.set_params(params);
    let steps = (seconds / dt).round() as usize;
    let every = ((sample_dt_s / dt).round() as usize).max(1);
    let mut run = GaitRun {
        times: vec![],
        com: vec![],
        joint_target: vec![],
        joint_pos: vec![],
        summary: GaitSummary { distance_m: 0.0, mean_speed_mps: 0.0, heading_change_deg: 0.0, seconds },
    };
    for k in 0..=steps {
        if k % every == 0 {
            run.times.push(k as f64 * dt);
            run.com.push(sim.com());
            run.joint_target.push(gait.targets().to_vec());
            run.joint_pos.push(sim.state.joint_pos.clone());
            observer.after_tick(&sim, gait.targets());
        }
        if k == steps {
            break;
        }
        let state = &sim.state;
        let torques = gait.torques(&state.joint_pos, &state.joint_vel, dt).to_vec();
        sim.step(&torques)?;
    }
    run.summary = summarise(&run.times, &run.com, seconds);
    Ok(run)
}

/// Distance, speed and the unwrapped change of travel direction, the latter
/// from CoM displacements over windows of 2 s (longer than one gait cycle,
/// so the in-cycle wobble averages out).
pub fn summarise(times: &[f64], com: &[Vec3], seconds: f64) -> GaitSummary {
    let first = com.first().copied().unwrap_or_default();
    let last = com.last().copied().unwrap_or_default();
    let distance_m = ((last - first).xy()).norm();
    let window_s = 2.0;
    let mut headings: Vec<f64> = Vec::new();
    let mut start = 0;
    for (i, &t) in times.iter().enumerate() {
        if t - times[start] >= window_s {
            let d = (com[i] - com[start]).xy();
            if d.norm() > 0.02 {
                let h = d.y.atan2(d.x);
                let unwrapped = match headings.last() {
                    Some(&prev) => prev + wrap_angle(h - prev),
                    None => h,
                };
                headings.push(unwrapped);
            }
            start = i;
        }
    }
    let heading_change_deg = match (headings.first(), headings.last()) {
        (Some(a), Some(b)) => (b - a).to_degrees(),
        _ => 0.0,
    };
    GaitSummary { distance_m, mean_speed_mps: distance_m / seconds.max(1e-9), heading_change_deg, seconds }
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let w = (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if w <= -std::f64::consts::PI { w + two_pi } else { w }
}

/// Runs every combination of yaw amplitude, pitch amplitude and lag (the same
/// for both CPGs) at ω = +max for `seconds`, in parallel; results sorted by
/// speed, fastest first.
pub fn sweep(sim_config: &SimConfig, gait_config: &GaitConfig, seconds: f64) -> Result<Vec<(CpgParams, GaitSummary)>, TaskError> {
    use rayon::prelude::*;
    let mut grid = Vec::new();
    for r_yaw in [0.5, 0.75, 1.0, 1.25, 1.5] {
        for r_pitch in [0.25, 0.5, 0.75, 1.0] {
            for lag in [0.5, 0.75, 1.0, 1.25, 1.5, 2.0] {
                grid.push(CpgParams {
                    amplitude_yaw: r_yaw,
                    amplitude_pitch: r_pitch,
                    lag_yaw: lag,
                    lag_pitch: lag,
                    ..CpgParams::SIDEWIND
                });
            }
        }
    }
    let mut results: Vec<(CpgParams, GaitSummary)> = grid
        .into_par_iter()
        .map(|p| run_open_loop(sim_config, gait_config, p, seconds, 0.1).map(|r| (p, r.summary)))
        .collect::<Result<_, TaskError>>()?;
    results.sort_by(|a, b| b.1.mean_speed_mps.total_cmp(&a.1.mean_speed_mps));
    Ok(results)
}

/// Mean time of one gait-layer call (CPG tick share + 11 PIDs), µs, over
/// `steps` physics steps of a sidewinding robot; the robot is stepped too but
/// only the controller is timed.
pub fn time_gait_layer(steps: usize) -> Result<f64, TaskError> {
    let config = SimConfig::default();
    let dt = config.dt_s;
    let mut sim = Sim::new(config, vec![])?;
    let mut gait = GaitController::new(GaitConfig::default(), sim.model().n_joints(), sim.model().config.robot.torque_limit_nm)?;
    gait.set_params(CpgParams::SIDEWIND);
    let mut total = 0.0;
    let mut torques = vec![0.0; sim.model().n_joints()];
    for _ in 0..steps {
        let start = std::time::Instant::now();
        torques.copy_from_slice(gait.torques(&sim.state.joint_pos, &sim.state.joint_vel, dt));
        total += start.elapsed().as_secs_f64();
        sim.step(&torques)?;
    }
    Ok(total / steps as f64 * 1e6)
}

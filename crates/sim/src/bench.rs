//! Step-time measurement for `slither bench sim` (SPEC §7): the robot
//! wriggling on the ground under a fixed sinusoidal joint-space PD drive, so
//! contacts make and break as in a gait.

use std::time::Instant;

use crate::{Sim, SimConfig, SimError, WallBox};

/// Result of timing one layout.
#[derive(Clone, Copy, Debug)]
pub struct StepTiming {
    /// Median time of one physics step over the timed batches, µs.
    pub median_step_us: f64,
    /// Simulated seconds per wall-clock second at that median.
    pub realtime_factor: f64,
    /// Mean number of sphere contacts per step.
    pub mean_contacts: f64,
}

/// Times `batches` batches of `batch_steps` steps with the robot placed at
/// (x, y) among `walls`; reports the median batch.
pub fn time_steps(walls: Vec<WallBox>, x: f64, y: f64, batches: usize, batch_steps: usize) -> Result<StepTiming, SimError> {
    time_steps_on("flat", walls, x, y, batches, batch_steps)
}

/// Step time without and with the range sensor at `sensor`'s rate (polled
/// after every step, its scans inside the timing), batch by batch in
/// alternation on two copies of the same run: (without, with).
pub fn time_steps_with_range(
    walls: Vec<WallBox>,
    x: f64,
    y: f64,
    batches: usize,
    batch_steps: usize,
    sensor: &crate::RangeSensorConfig,
) -> Result<(f64, f64), SimError> {
    let mut plain = Sim::new(SimConfig::default(), walls)?;
    plain.place_lying(x, y, 0.0);
    let mut sensed = plain.clone();
    let mut range = crate::RangeSensor::new(sensor.clone())?;
    let mut torques = vec![0.0; plain.model().n_joints()];
    let (mut without, mut with) = (Vec::with_capacity(batches), Vec::with_capacity(batches));
    for _ in 0..batches {
        for (sim, times, scan) in [(&mut plain, &mut without, false), (&mut sensed, &mut with, true)] {
            let start = Instant::now();
            for _ in 0..batch_steps {
                sweep_torques(sim, &mut torques);
                sim.step(&torques)?;
                if scan {
                    std::hint::black_box(range.poll(sim));
                }
            }
            times.push(start.elapsed().as_secs_f64() / batch_steps as f64);
        }
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2] * 1e6
    };
    Ok((median(without), median(with)))
}

/// The benchmarks' joint torques: a travelling wave tracked by stiff PDs.
pub fn sweep_torques(sim: &Sim, torques: &mut [f64]) {
    let t = sim.state.time_s;
    for (j, tq) in torques.iter_mut().enumerate() {
        let amplitude = if j % 2 == 0 { 0.9 } else { 0.4 };
        let target = amplitude * (5.0 * t - 0.9 * j as f64).sin();
        *tq = 20.0 * (target - sim.state.joint_pos[j]) - 0.5 * sim.state.joint_vel[j];
    }
}

/// [`time_steps`] on the ground of a terrain spec (`crate::terrain`).
pub fn time_steps_on(
    terrain: &str,
    walls: Vec<WallBox>,
    x: f64,
    y: f64,
    batches: usize,
    batch_steps: usize,
) -> Result<StepTiming, SimError> {
    let config = SimConfig { terrain: terrain.parse()?, ..SimConfig::default() };
    let dt = config.dt_s;
    let mut sim = Sim::new(config, walls)?;
    sim.place_lying(x, y, 0.0);
    let nj = sim.model().n_joints();
    let mut torques = vec![0.0; nj];
    let mut per_step = Vec::with_capacity(batches);
    let mut contacts = 0usize;
    let drive = sweep_torques;
    for _ in 0..batch_steps {
        drive(&sim, &mut torques);
        sim.step(&torques)?; // warm-up
    }
    for _ in 0..batches {
        let mut elapsed = 0.0;
        for _ in 0..batch_steps {
            drive(&sim, &mut torques);
            let start = Instant::now();
            sim.step(&torques)?;
            elapsed += start.elapsed().as_secs_f64();
            contacts += sim.last_contacts();
        }
        per_step.push(elapsed / batch_steps as f64);
    }
    per_step.sort_by(f64::total_cmp);
    let median = per_step[per_step.len() / 2];
    Ok(StepTiming {
        median_step_us: median * 1e6,
        realtime_factor: dt / median,
        mean_contacts: contacts as f64 / (batches * batch_steps) as f64,
    })
}

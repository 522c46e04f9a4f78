//! The robot below the RL layer: simulator + gait controller, stepped
//! together, and the ego-centric frames the observation is expressed in.

use nalgebra::{Rotation3, UnitQuaternion};
use serde::{Deserialize, Serialize};
use slither_gait::{CpgParams, GaitConfig, GaitController};
use slither_sim::{Mat3, Sim, SimConfig, SimError, Vec3, WallBox};

/// Which frame observations are expressed in (SPEC §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrameKind {
    /// Origin at the CoM, x along the body's mean axis (tail → head) in the
    /// horizontal plane, z up: steady under the gait's swing.
    Robot,
    /// The head link's frame: swings with the gait.
    Head,
}

/// A frame in the world: origin and orientation (frame → world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Origin, m.
    pub origin: Vec3,
    /// Rotation frame → world.
    pub rot: Mat3,
}

impl Frame {
    /// Heading of the frame's x axis in the horizontal plane, rad (CCW from +x).
    pub fn yaw(&self) -> f64 {
        self.rot[(1, 0)].atan2(self.rot[(0, 0)])
    }
}

/// Simulator and gait layer as one machine.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Physics.
    pub sim: Sim,
    /// CPGs + PIDs.
    pub gait: GaitController,
    imu_sum: Vec3,
    imu_samples: u32,
}

impl Robot {
    /// The robot lying straight with its head at the origin facing +x.
    pub fn new(sim: &SimConfig, gait: &GaitConfig, walls: Vec<WallBox>) -> anyhow::Result<Robot> {
        let sim = Sim::new(sim.clone(), walls)?;
        let gait = GaitController::new(gait.clone(), sim.model().n_joints(), sim.model().config.robot.torque_limit_nm)?;
        Ok(Robot { sim, gait, imu_sum: Vec3::zeros(), imu_samples: 0 })
    }

    /// Time step, s.
    pub fn dt_s(&self) -> f64 {
        self.sim.model().config.dt_s
    }

    /// Lets the robot lie for `seconds` with zero torque (gait at rest).
    pub fn settle(&mut self, seconds: f64) -> Result<(), SimError> {
        self.gait.set_params(CpgParams::REST);
        let zero = vec![0.0; self.sim.model().n_joints()];
        for _ in 0..(seconds / self.dt_s()).round() as usize {
            self.sim.step(&zero)?;
        }
        Ok(())
    }

    /// Runs `params` for up to `seconds`, calling `stop` with the simulator
    /// and the gait's current joint targets (rad) after each CPG tick (every
    /// 20 ms); returns early with `true` when it says so. The IMU mean
    /// restarts with each call.
    pub fn hold(&mut self, params: CpgParams, seconds: f64, mut stop: impl FnMut(&Sim, &[f64]) -> bool) -> Result<bool, SimError> {
        self.gait.set_params(params);
        let tick = self.gait.config().cpg.dt_s;
        // Both closures need the gait: control steps it, stop reads its targets.
        let gait = std::cell::RefCell::new(&mut self.gait);
        let control = |state: &slither_sim::State, dt: f64, torques: &mut Vec<f64>| {
            torques.clear();
            torques.extend_from_slice(gait.borrow_mut().torques(&state.joint_pos, &state.joint_vel, dt));
        };
        let stop = |sim: &Sim| stop(sim, gait.borrow().targets());
        drive(&mut self.sim, &mut self.imu_sum, &mut self.imu_samples, seconds, tick, control, stop)
    }

    /// Like [`Robot::hold`] with the joint torques from `control` (state,
    /// dt → torques) instead of the gait layer; `stop` and the IMU sample
    /// every `sample_s`.
    pub fn run(
        &mut self,
        seconds: f64,
        sample_s: f64,
        control: impl FnMut(&slither_sim::State, f64, &mut Vec<f64>),
        stop: impl FnMut(&Sim) -> bool,
    ) -> Result<bool, SimError> {
        drive(&mut self.sim, &mut self.imu_sum, &mut self.imu_samples, seconds, sample_s, control, stop)
    }

    /// CPG tick, s.
    pub fn gait_tick_s(&self) -> f64 {
        self.gait.config().cpg.dt_s
    }

    /// Mean IMU specific force over the last `hold` (head frame, m/s²);
    /// before any, what the IMU reads lying level under the configured gravity.
    pub fn imu_mean(&self) -> Vec3 {
        if self.imu_samples == 0 {
            let g = self.sim.model().config.gravity_mps2;
            Vec3::new(0.0, 0.0, (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt())
        } else {
            self.imu_sum / self.imu_samples as f64
        }
    }

    /// The ego-centric frame of `kind`.
    pub fn frame(&self, kind: FrameKind) -> Frame {
        match kind {
            FrameKind::Head => Frame { origin: self.sim.state.head_pos, rot: self.sim.state.head_rot.to_rotation_matrix().into_inner() },
            FrameKind::Robot => {
                // Mean of the links' x axes (each points toward the head),
                // projected on the ground plane.
                let links = self.sim.link_frames();
                let axis: Vec3 = links.iter().map(|f| f.rot.column(0).into_owned()).sum();
                let yaw = axis.y.atan2(axis.x);
                Frame { origin: self.sim.com(), rot: yaw_rotation(yaw) }
            }
        }
    }
}

/// The stepping loop shared by the gait layer and direct joint control.
fn drive(
    sim: &mut Sim,
    imu_sum: &mut Vec3,
    imu_samples: &mut u32,
    seconds: f64,
    sample_s: f64,
    mut control: impl FnMut(&slither_sim::State, f64, &mut Vec<f64>),
    mut stop: impl FnMut(&Sim) -> bool,
) -> Result<bool, SimError> {
    *imu_sum = Vec3::zeros();
    *imu_samples = 0;
    let dt = sim.model().config.dt_s;
    let steps = (seconds / dt).round() as usize;
    let every = (sample_s / dt).round().max(1.0) as usize;
    let mut torques = Vec::with_capacity(sim.model().n_joints());
    for k in 1..=steps {
        control(&sim.state, dt, &mut torques);
        sim.step(&torques)?;
        if k % every == 0 {
            *imu_sum += sim.sensors().imu_specific_force;
            *imu_samples += 1;
            if stop(sim) {
                return Ok(true);
            }
        }
    }
    Ok(false)
}

/// Rotation by `yaw` about world z.
pub fn yaw_rotation(yaw: f64) -> Mat3 {
    UnitQuaternion::from_axis_angle(&Vec3::z_axis(), yaw).to_rotation_matrix().into_inner()
}

/// Axis-angle (unit axis, angle in [0, π]) of a rotation matrix; the z axis
/// for the identity.
pub fn axis_angle(rot: &Mat3) -> (Vec3, f64) {
    match Rotation3::from_matrix_unchecked(*rot).axis_angle() {
        Some((axis, angle)) => (axis.into_inner(), angle),
        None => (Vec3::z(), 0.0),
    }
}

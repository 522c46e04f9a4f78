//! The robot below the RL layer: simulator + gait controller, stepped
//! together, and the ego-centric frames the observation is expressed in.

use nalgebra::{Rotation3, UnitQuaternion};
use serde::{Deserialize, Serialize};
use slither_gait::{CpgParams, GaitConfig, GaitController};
use slither_sim::{Mat3, Sim, SimConfig, SimError, Vec3, WallBox};

use crate::realism::{Realism, SensingErrors};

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

impl FrameKind {
    /// The point of `sim` this frame's origin is (the head or the CoM):
    /// what every reach test measures from.
    pub fn origin_in(self, sim: &Sim) -> Vec3 {
        match self {
            FrameKind::Head => sim.state.head_pos,
            FrameKind::Robot => sim.com(),
        }
    }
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
    imu: ImuMean,
    /// The joint torques of the current physics step, reused (no allocation per decision).
    torques: Vec<f64>,
    /// How its senses and actions differ from the truth (SPEC §10); None:
    /// ideal, the paper's setting.
    pub errors: Option<SensingErrors>,
    /// Parameters a latency kept from acting in a hold that stopped early.
    pending: Option<CpgParams>,
}

/// The running mean of the IMU's specific force over a hold.
#[derive(Clone, Debug, Default)]
struct ImuMean {
    sum: Vec3,
    samples: u32,
}

impl Robot {
    /// The robot lying straight with its head at the origin facing +x.
    pub fn new(sim: &SimConfig, gait: &GaitConfig, walls: Vec<WallBox>) -> Result<Robot, crate::TaskError> {
        let sim = Sim::new(sim.clone(), walls)?;
        let gait = GaitController::new(gait.clone(), sim.model().n_joints(), sim.model().config.robot.torque_limit_nm)?;
        let torques = Vec::with_capacity(sim.model().n_joints());
        Ok(Robot { sim, gait, imu: ImuMean::default(), torques, errors: None, pending: None })
    }

    /// Gives the robot `realism`'s errors for an episode seeded `seed`, its
    /// observations expressed in `frame` (none when ideal).
    pub fn set_realism(&mut self, realism: &Realism, seed: u64, frame: FrameKind) {
        self.errors = (!realism.is_ideal()).then(|| SensingErrors::new(realism, seed, frame == FrameKind::Head));
    }

    /// Time step, s.
    pub fn dt_s(&self) -> f64 {
        self.sim.model().config.dt_s
    }

    /// Lays the robot straight and at rest with the middle of its body at
    /// (x, y), m, its head toward `heading_rad` (CCW from +x).
    pub fn lay_centred(&mut self, x: f64, y: f64, heading_rad: f64) {
        let body = &self.sim.model().config.robot;
        let half = 0.5 * body.n_links as f64 * body.link_length_m;
        self.sim.place_lying(x + half * heading_rad.cos(), y + half * heading_rad.sin(), heading_rad);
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

    /// Runs `params` for up to `seconds`, showing `observer` the simulator
    /// and the gait's current joint targets (rad) after each CPG tick (every
    /// 20 ms); returns early with `true` when it says stop. The IMU mean
    /// restarts with each call.
    /// With a latency (SPEC §10), the parameters held before act until
    /// `params` arrive; a hold stopped before they arrived has them arrive
    /// at the start of the next one.
    pub fn hold(&mut self, params: CpgParams, seconds: f64, observer: &mut impl TickObserver) -> Result<bool, SimError> {
        self.imu = ImuMean::default();
        let dt = self.dt_s();
        let every = ((self.gait.config().cpg.dt_s / dt).round() as usize).max(1);
        let steps = (seconds / dt).round() as usize;
        let late = self.errors.as_ref().map_or(0, |e| (e.realism().latency_ms * 1e-3 / dt).round() as usize).min(steps);
        if let Some(sent) = self.pending.take() {
            self.gait.set_params(sent);
        }
        let (sim, imu, errors, torques) = (&mut self.sim, &mut self.imu, &mut self.errors, &mut self.torques);
        let mut stopped = drive(sim, &mut self.gait, imu, errors, torques, 0..late, every, observer)?;
        if stopped {
            self.pending = Some(params);
        } else {
            self.gait.set_params(params);
            stopped = drive(sim, &mut self.gait, imu, errors, torques, late..steps, every, observer)?;
        }
        if let Some(errors) = &mut self.errors {
            errors.next_decision();
        }
        Ok(stopped)
    }

    /// Like [`Robot::hold`] with the joint torques from `controller`
    /// instead of the gait layer; the observer and the IMU sample every
    /// `sample_s`.
    pub fn run(
        &mut self,
        seconds: f64,
        sample_s: f64,
        controller: &mut impl Controller,
        observer: &mut impl TickObserver,
    ) -> Result<bool, SimError> {
        self.imu = ImuMean::default();
        let dt = self.dt_s();
        let (steps, every) = ((seconds / dt).round() as usize, ((sample_s / dt).round() as usize).max(1));
        let stopped = drive(&mut self.sim, controller, &mut self.imu, &mut self.errors, &mut self.torques, 0..steps, every, observer)?;
        // Each call is one decision of the joint-space baseline (it has no latency).
        if let Some(errors) = &mut self.errors {
            errors.next_decision();
        }
        Ok(stopped)
    }

    /// CPG tick, s.
    pub fn gait_tick_s(&self) -> f64 {
        self.gait.config().cpg.dt_s
    }

    /// Mean IMU specific force over the last `hold` (head frame, m/s²);
    /// before any, what the IMU reads lying level under the configured gravity.
    pub fn imu_mean(&self) -> Vec3 {
        if self.imu.samples == 0 {
            let g = self.sim.model().config.gravity_mps2;
            Vec3::new(0.0, 0.0, (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt())
        } else {
            self.imu.sum / self.imu.samples as f64
        }
    }

    /// The frame of `kind` as the robot believes it: [`Robot::frame`] with
    /// this decision's pose error (SPEC §10), the frame its observation is
    /// expressed in.
    pub fn observed_frame(&self, kind: FrameKind) -> Frame {
        let frame = self.frame(kind);
        match &self.errors {
            Some(e) => {
                let (origin, rot) = e.observed(frame.origin, frame.rot);
                Frame { origin, rot }
            }
            None => frame,
        }
    }

    /// The ego-centric frame of `kind`.
    pub fn frame(&self, kind: FrameKind) -> Frame {
        match kind {
            FrameKind::Head => {
                Frame { origin: FrameKind::Head.origin_in(&self.sim), rot: self.sim.state.head_rot.to_rotation_matrix().into_inner() }
            }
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

/// What turns the state into joint torques: the gait layer (CPGs + PIDs),
/// or direct joint control (the joint-space baseline).
pub trait Controller {
    /// The torques for `state` over the next `dt_s`, into `torques` (cleared first), N·m.
    fn torques(&mut self, state: &slither_sim::State, dt_s: f64, torques: &mut Vec<f64>);

    /// The joint targets being tracked, rad.
    fn targets(&self) -> &[f64];
}

impl Controller for GaitController {
    fn torques(&mut self, state: &slither_sim::State, dt_s: f64, torques: &mut Vec<f64>) {
        torques.clear();
        torques.extend_from_slice(GaitController::torques(self, &state.joint_pos, &state.joint_vel, dt_s));
    }

    fn targets(&self) -> &[f64] {
        GaitController::targets(self)
    }
}

/// What watches a hold, sample by sample (the shape of rapier's
/// `PhysicsHooks`): the navigator's waypoint switch and wall watch, the
/// env's reach test.
pub trait TickObserver {
    /// Sees the simulator and the controller's joint targets (rad) after a
    /// sample; true stops the hold there.
    fn after_tick(&mut self, sim: &Sim, targets: &[f64]) -> bool;
}

/// Watches nothing: the hold runs its full time.
pub struct NoObserver;

impl TickObserver for NoObserver {
    fn after_tick(&mut self, _: &Sim, _: &[f64]) -> bool {
        false
    }
}

/// The stepping loop shared by the gait layer and direct joint control:
/// physics steps `steps` of a hold (counted from 0, so a hold driven in two
/// parts samples every `every` steps as one would), the IMU's samples added
/// to `imu` through `errors` when it has some.
#[allow(clippy::too_many_arguments)]
fn drive(
    sim: &mut Sim,
    controller: &mut impl Controller,
    imu: &mut ImuMean,
    errors: &mut Option<SensingErrors>,
    torques: &mut Vec<f64>,
    steps: std::ops::Range<usize>,
    every: usize,
    observer: &mut impl TickObserver,
) -> Result<bool, SimError> {
    let dt = sim.model().config.dt_s;
    for k in steps.start + 1..=steps.end {
        controller.torques(&sim.state, dt, torques);
        sim.step(torques)?;
        if k % every == 0 {
            let reading = sim.imu_specific_force();
            imu.sum += match errors {
                Some(e) => e.imu_sample(reading),
                None => reading,
            };
            imu.samples += 1;
            if observer.after_tick(sim, controller.targets()) {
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

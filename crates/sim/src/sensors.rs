//! What can be read off a simulation: the robot's on-board sensors (SPEC §1)
//! and ground-truth quantities for plots, tests and the environment.

use nalgebra::UnitQuaternion;

use crate::sim::Sim;
use crate::spatial::{Force, Mat3, Motion, Vec3};

/// On-board sensor readings.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensors {
    /// Joint encoder angles, rad.
    pub joint_pos: Vec<f64>,
    /// Joint encoder rates, rad/s.
    pub joint_vel: Vec<f64>,
    /// Head IMU specific force (acceleration minus gravity) in the head frame,
    /// m/s²; reads (0, 0, +9.81) lying still.
    pub imu_specific_force: Vec3,
    /// Head IMU angular rate in the head frame, rad/s.
    pub imu_gyro: Vec3,
    /// Head orientation (head → world), as an attitude filter would give it.
    pub head_rot: UnitQuaternion<f64>,
}

/// World pose of one link frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkFrame {
    /// Link → world rotation.
    pub rot: Mat3,
    /// Frame origin, m.
    pub pos: Vec3,
}

impl Sim {
    /// The sensors at the current state (the IMU from the last step).
    pub fn sensors(&self) -> Sensors {
        Sensors {
            joint_pos: self.state.joint_pos.clone(),
            joint_vel: self.state.joint_vel.clone(),
            imu_specific_force: self.imu_specific_force(),
            imu_gyro: self.state.head_vel.ang,
            head_rot: self.state.head_rot,
        }
    }

    /// The head IMU's specific force alone, as [`Sim::sensors`] reports it
    /// (head frame, m/s²), without copying the joint readings: what the
    /// decision loop samples every CPG tick.
    pub fn imu_specific_force(&self) -> Vec3 {
        let (acc, vel, rot) = self.last_head_motion();
        let gravity = Vec3::from(self.model().config.gravity_mps2);
        // Classical acceleration of the head origin = spatial linear part + ω × v.
        let classical = acc.lin + vel.ang.cross(&vel.lin);
        classical - rot.tr_mul(&gravity)
    }

    /// World frames of all links at the current state (forward kinematics).
    pub fn link_frames(&self) -> Vec<LinkFrame> {
        let model = self.model();
        let mut frames = Vec::with_capacity(model.links.len());
        let mut frame = LinkFrame { rot: self.state.head_rot.to_rotation_matrix().into_inner(), pos: self.state.head_pos };
        frames.push(frame);
        for j in 1..model.links.len() {
            let offset = model.joint_offset(j);
            frame =
                LinkFrame { pos: frame.pos + frame.rot * offset, rot: frame.rot * model.axes[j - 1].rotation(self.state.joint_pos[j - 1]) };
            frames.push(frame);
        }
        frames
    }

    /// Where the contact spheres stand against the walls: whether any sphere
    /// is over a wall (its centre above a box's footprint and its lowest
    /// point at or above the box's top, i.e. the body got on top of it) and
    /// the deepest penetration of any sphere into any box, m. Judged on the
    /// physical boxes, not on a map's cells (rasterised cells are wider).
    pub fn wall_report(&self) -> WallReport {
        let radius = self.model().config.robot.link_radius_m;
        let mut report = WallReport::default();
        for (frame, link) in self.link_frames().iter().zip(&self.model().links) {
            for centre_local in &link.spheres {
                let c = frame.pos + frame.rot * centre_local;
                // Walls stand on the ground: judge heights above it.
                let c = Vec3::new(c.x, c.y, c.z - self.ground_height(c.x, c.y));
                for &b in self.wall_grid().near(c.x, c.y) {
                    let wall = &self.walls()[b as usize];
                    if wall.covers(c.x, c.y) && c.z - radius >= wall.height_m {
                        report.over_wall = true;
                    } else if let Some((_, depth)) = wall.sphere_contact(&c, radius) {
                        report.max_penetration_m = report.max_penetration_m.max(depth);
                    }
                }
            }
        }
        report
    }

    /// Spatial velocities of all links in their own coordinates.
    fn link_velocities(&self) -> Vec<Motion> {
        let model = self.model();
        let mut vels = Vec::with_capacity(model.links.len());
        let mut v = self.state.head_vel;
        vels.push(v);
        for j in 1..model.links.len() {
            let axis = model.axes[j - 1];
            let xform = crate::spatial::JointTransform::new(axis, self.state.joint_pos[j - 1], model.joint_offset(j).x);
            v = xform.motion_to_child(&v) + Motion { ang: axis.unit() * self.state.joint_vel[j - 1], lin: Vec3::zeros() };
            vels.push(v);
        }
        vels
    }

    /// World positions of the link centres of mass, m.
    pub fn link_coms(&self) -> Vec<Vec3> {
        self.link_frames().iter().zip(&self.model().links).map(|(f, l)| f.pos + f.rot * l.com).collect()
    }

    /// Centre of mass of the whole robot, m.
    pub fn com(&self) -> Vec3 {
        let total = self.model().total_mass_kg;
        self.link_coms().iter().zip(&self.model().links).map(|(c, l)| c * l.mass_kg).sum::<Vec3>() / total
    }

    /// Velocity of the centre of mass in the world, m/s.
    pub fn com_velocity(&self) -> Vec3 {
        self.momentum().1 / self.model().total_mass_kg
    }

    /// Kinetic energy, J.
    pub fn kinetic_energy(&self) -> f64 {
        self.link_velocities().iter().zip(&self.model().links).map(|(v, l)| 0.5 * v.dot(&l.inertia.mul_motion(v))).sum()
    }

    /// Gravitational potential energy relative to z = 0, J.
    pub fn potential_energy(&self) -> f64 {
        let g = Vec3::from(self.model().config.gravity_mps2);
        self.link_coms().iter().zip(&self.model().links).map(|(c, l)| -l.mass_kg * g.dot(c)).sum()
    }

    /// Total momentum in the world frame: (angular about the world origin,
    /// N·m·s; linear, N·s).
    pub fn momentum(&self) -> (Vec3, Vec3) {
        let frames = self.link_frames();
        let mut total = Force::default();
        for ((v, l), f) in self.link_velocities().iter().zip(&self.model().links).zip(&frames) {
            let h = l.inertia.mul_motion(v);
            let lin = f.rot * h.lin;
            total += Force { ang: f.rot * h.ang + f.pos.cross(&lin), lin };
        }
        (total.ang, total.lin)
    }
}

/// The contact spheres against the walls at one instant (see [`Sim::wall_report`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallReport {
    /// Some sphere is on top of a wall.
    pub over_wall: bool,
    /// Deepest penetration of a sphere into a wall box, m (0 when none touches).
    pub max_penetration_m: f64,
}

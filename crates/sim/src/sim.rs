//! The simulator: state, and one time step split by stage —
//! kinematics → contact → articulated-body dynamics → integration.

use nalgebra::UnitQuaternion;

use crate::SimError;
use crate::config::ContactConfig;
use crate::config::SimConfig;
use crate::contact::{friction_force, normal_force};
use crate::model::Model;
use crate::spatial::{ArtInertia, Force, JointTransform, Mat3, Motion, Vec3};
use crate::terrain::Terrain;
use crate::walls::{WallBox, WallGrid};

/// Generalised coordinates and speeds (17 + 17 for COBRA).
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Head frame origin in the world, m.
    pub head_pos: Vec3,
    /// Head orientation (head → world).
    pub head_rot: UnitQuaternion<f64>,
    /// Head spatial velocity in head coordinates (rad/s, m/s).
    pub head_vel: Motion,
    /// Joint angles, rad (joint j at index j − 1).
    pub joint_pos: Vec<f64>,
    /// Joint rates, rad/s.
    pub joint_vel: Vec<f64>,
    /// Simulated time, s.
    pub time_s: f64,
}

/// Per-link work arrays of one step, kept to avoid allocation.
#[derive(Clone, Debug)]
struct Scratch {
    rot: Vec<Mat3>,
    pos: Vec<Vec3>,
    xform: Vec<JointTransform>,
    vel: Vec<Motion>,
    bias_acc: Vec<Motion>,
    art: Vec<ArtInertia>,
    bias_force: Vec<Force>,
    ext: Vec<Force>,
    u_force: Vec<Force>,
    inv_d: Vec<f64>,
    u_torque: Vec<f64>,
    acc: Vec<Motion>,
    joint_acc: Vec<f64>,
    torque: Vec<f64>,
    /// The motor torque of each joint in the last step (the command clamped), N·m.
    motor_torque_nm: Vec<f64>,
}

/// What the last step measured, for the sensors.
#[derive(Clone, Copy, Debug, Default)]
struct LastStep {
    head_acc: Motion,
    head_vel: Motion,
    head_rot: Mat3,
    contacts: usize,
}

/// A COBRA simulation: model, walls, state.
#[derive(Clone, Debug)]
pub struct Sim {
    model: Model,
    walls: WallGrid,
    /// Non-flat ground, shared by clones (its height tile is 2 MB).
    terrain: Option<std::sync::Arc<Terrain>>,
    /// The current state; may be replaced wholesale (snapshots, resets).
    pub state: State,
    scratch: Scratch,
    last: LastStep,
}

impl Sim {
    /// Builds a simulation with the robot lying straight on the ground, head at
    /// the origin facing +x, among `walls`.
    pub fn new(config: SimConfig, walls: Vec<WallBox>) -> Result<Self, SimError> {
        let model = Model::new(config)?;
        let n = model.links.len();
        let cfg = &model.config;
        let walls = WallGrid::new(walls, cfg.wall_grid_cell_m, cfg.robot.link_radius_m * 1.5);
        let zero_art = ArtInertia { ang: Mat3::zeros(), cross: Mat3::zeros(), lin: Mat3::zeros() };
        let scratch = Scratch {
            rot: vec![Mat3::identity(); n],
            pos: vec![Vec3::zeros(); n],
            xform: vec![JointTransform::new(crate::JointAxis::Yaw, 0.0, 0.0); n],
            vel: vec![Motion::zero(); n],
            bias_acc: vec![Motion::zero(); n],
            art: vec![zero_art; n],
            bias_force: vec![Force::default(); n],
            ext: vec![Force::default(); n],
            u_force: vec![Force::default(); n],
            inv_d: vec![0.0; n],
            u_torque: vec![0.0; n],
            acc: vec![Motion::zero(); n],
            joint_acc: vec![0.0; n],
            torque: vec![0.0; n],
            motor_torque_nm: vec![0.0; n - 1],
        };
        let state = State {
            head_pos: Vec3::zeros(),
            head_rot: UnitQuaternion::identity(),
            head_vel: Motion::zero(),
            joint_pos: vec![0.0; n - 1],
            joint_vel: vec![0.0; n - 1],
            time_s: 0.0,
        };
        let terrain = Terrain::new(&cfg.terrain, cfg.terrain_seed).map(std::sync::Arc::new);
        let mut sim = Sim { model, walls, terrain, state, scratch, last: LastStep::default() };
        sim.place_lying(0.0, 0.0, 0.0);
        Ok(sim)
    }

    /// Puts the robot at rest, straight, lying on the ground with its head
    /// centre at (x, y) and its head facing `heading_rad` (CCW from +x). On
    /// terrain the body is pitched along the ground between its ends and
    /// lifted until no sphere is below the ground; it settles from there.
    pub fn place_lying(&mut self, x: f64, y: f64, heading_rad: f64) {
        let r = self.model.config.robot.link_radius_m;
        let yaw = UnitQuaternion::from_axis_angle(&Vec3::z_axis(), heading_rad);
        self.state.head_pos = Vec3::new(x, y, r);
        self.state.head_rot = yaw;
        if let Some(t) = &self.terrain {
            // Sphere centres of the straight body, head frame (x toward the head).
            let model = &self.model;
            let mut along = Vec::new();
            let mut origin = 0.0;
            for link in &model.links {
                for s in &link.spheres {
                    along.push(origin + s.x);
                }
                origin += link.child_joint.x;
            }
            let (c, sn) = (heading_rad.cos(), heading_rad.sin());
            let ground = |a: f64| t.height(x + a * c, y + a * sn);
            let tail = along.iter().cloned().fold(0.0, f64::min);
            let pitch = ((ground(0.0) - ground(tail)) / -tail).atan();
            // Each sphere centre a (along the body) sits a·sin(pitch) above the
            // head and must clear the ground at a·cos(pitch) by r/cos(pitch).
            let lift = along.iter().map(|&a| ground(a * pitch.cos()) + r / pitch.cos() - a * pitch.sin()).fold(f64::NEG_INFINITY, f64::max);
            self.state.head_pos.z = lift;
            self.state.head_rot = yaw * UnitQuaternion::from_axis_angle(&Vec3::y_axis(), -pitch);
        }
        self.state.head_vel = Motion::zero();
        self.state.joint_pos.fill(0.0);
        self.state.joint_vel.fill(0.0);
        self.last = LastStep::default();
        self.last.head_rot = self.state.head_rot.to_rotation_matrix().into_inner();
    }

    /// The ground's shape and friction, when it is not the flat plane z = 0.
    pub fn terrain(&self) -> Option<&Terrain> {
        self.terrain.as_deref()
    }

    /// Ground height at (x, y), m (0 on flat ground).
    #[inline]
    pub fn ground_height(&self, x: f64, y: f64) -> f64 {
        self.terrain.as_ref().map_or(0.0, |t| t.height(x, y))
    }

    /// The robot model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The walls.
    pub fn walls(&self) -> &[WallBox] {
        &self.walls.boxes
    }

    /// The walls with their look-up grid.
    pub fn wall_grid(&self) -> &WallGrid {
        &self.walls
    }

    /// Advances one time step `dt_s` with the given joint torques (N·m, one
    /// per joint, clamped to the motor limit).
    pub fn step(&mut self, torques: &[f64]) -> Result<(), SimError> {
        self.forward(torques)?;
        self.integrate()
    }

    /// Every stage but integration: torques → kinematics → contact →
    /// articulated-body accelerations (in `scratch`).
    fn forward(&mut self, torques: &[f64]) -> Result<(), SimError> {
        let nj = self.model.n_joints();
        if torques.len() != nj {
            return Err(SimError::Input(format!("expected {nj} joint torques, got {}", torques.len())));
        }
        self.joint_torques(torques);
        self.kinematics();
        self.contact_and_gravity();
        self.articulated_body()
    }

    /// What [`Sim::step`] would integrate, without integrating: the head's
    /// spatial acceleration (head coordinates: rad/s², and m/s² of the body
    /// point at the head origin — add ω × v for the classical acceleration)
    /// and the joint accelerations (rad/s²), under `torques` (clamped),
    /// joint friction, the limit stops, gravity and contact.
    pub fn accelerations(&mut self, torques: &[f64]) -> Result<(Motion, Vec<f64>), SimError> {
        self.forward(torques)?;
        Ok((self.scratch.acc[0], self.scratch.joint_acc[1..].to_vec()))
    }

    /// Link orientations (link → world) and the parent → child transforms
    /// at the current joint angles, for [`crate::inverse`].
    pub(crate) fn link_frames_for_dynamics(&mut self) -> (&[Mat3], &[JointTransform]) {
        self.kinematics();
        (&self.scratch.rot, &self.scratch.xform)
    }

    /// Motor torque (clamped), joint friction and the joint-limit stop.
    fn joint_torques(&mut self, torques: &[f64]) {
        let r = &self.model.config.robot;
        for (j, &t) in torques.iter().enumerate() {
            let q = self.state.joint_pos[j];
            let qd = self.state.joint_vel[j];
            let motor = t.clamp(-r.torque_limit_nm, r.torque_limit_nm);
            self.scratch.motor_torque_nm[j] = motor;
            let mut tau = motor - r.joint_damping_nms * qd;
            let over = q.abs() - r.joint_limit_rad;
            if over > 0.0 {
                let stop = -q.signum() * (r.limit_stiffness_nm_per_rad * over) - r.limit_damping_nms * qd;
                // The stop pushes back but never pulls the joint into the limit.
                tau += if stop * q.signum() < 0.0 { stop } else { 0.0 };
            }
            self.scratch.torque[j + 1] = tau;
        }
    }

    /// Link poses in the world and spatial velocities in link coordinates.
    fn kinematics(&mut self) {
        let s = &mut self.scratch;
        s.rot[0] = self.state.head_rot.to_rotation_matrix().into_inner();
        s.pos[0] = self.state.head_pos;
        s.vel[0] = self.state.head_vel;
        for i in 1..self.model.links.len() {
            let axis = self.model.axes[i - 1];
            let joint = JointTransform::new(axis, self.state.joint_pos[i - 1], self.model.joint_offset(i).x);
            s.xform[i] = joint;
            s.pos[i] = joint.child_position(&s.rot[i - 1], &s.pos[i - 1]);
            s.rot[i] = joint.child_orientation(&s.rot[i - 1]);
            let joint_motion = Motion { ang: axis.unit() * self.state.joint_vel[i - 1], lin: Vec3::zeros() };
            let v = s.xform[i].motion_to_child(&s.vel[i - 1]) + joint_motion;
            s.bias_acc[i] = v.cross_motion(&joint_motion);
            s.vel[i] = v;
        }
    }

    /// External forces on each link, in link coordinates: gravity at the CoM
    /// and the contact forces at the end spheres.
    fn contact_and_gravity(&mut self) {
        let cfg = &self.model.config;
        let radius = cfg.robot.link_radius_m;
        let gravity = Vec3::from(cfg.gravity_mps2);
        let terrain = self.terrain.as_deref();
        let s = &mut self.scratch;
        let mut contacts = 0;
        for (i, link) in self.model.links.iter().enumerate() {
            let g_local = s.rot[i].tr_mul(&(gravity * link.mass_kg));
            let mut ext = Force { ang: link.com.cross(&g_local), lin: g_local };
            for centre_local in &link.spheres {
                let sphere = Sphere { link, rot: s.rot[i], vel: s.vel[i], centre_local: *centre_local, radius, dt: cfg.dt_s };
                let centre = s.pos[i] + sphere.rot * centre_local;
                // The ground under the sphere centre: height and gradient.
                let (ground_h, grad) = terrain.map_or((0.0, [0.0; 2]), |t| t.height_and_gradient(centre.x, centre.y));
                let ground = match terrain {
                    Some(t) => {
                        // Heightfield: the tangent plane under the sphere centre.
                        let normal = Vec3::new(-grad[0], -grad[1], 1.0).normalize();
                        let depth = radius - (centre.z - ground_h) * normal.z;
                        (depth > 0.0).then(|| sphere.on_heightfield(&t.contact_at(&cfg.ground, centre.x, centre.y), normal, depth))
                    }
                    None => (radius - centre.z > 0.0).then(|| sphere.on_plane(&cfg.ground, radius - centre.z)),
                };
                if let Some((offset, f)) = ground {
                    contacts += 1;
                    ext += sphere.force_at(offset, f);
                }
                // Walls near the sphere; they stand on the ground, so on
                // terrain they are tested at the height above it.
                let above_ground = Vec3::new(centre.x, centre.y, centre.z - ground_h);
                for &b in self.walls.near(centre.x, centre.y) {
                    let Some((normal, depth)) = self.walls.boxes[b as usize].sphere_contact(&above_ground, radius) else { continue };
                    contacts += 1;
                    let (offset, f) = sphere.on_wall(&cfg.wall, normal, depth);
                    ext += sphere.force_at(offset, f);
                }
            }
            s.ext[i] = ext;
        }
        self.last.contacts = contacts;
    }

    /// Featherstone's articulated-body algorithm with a floating head: inward
    /// pass of articulated inertias and bias forces, then outward accelerations.
    fn articulated_body(&mut self) -> Result<(), SimError> {
        let n = self.model.links.len();
        let s = &mut self.scratch;
        for i in 0..n {
            let inertia = &self.model.links[i].inertia;
            s.art[i] = *inertia;
            s.bias_force[i] = s.vel[i].cross_force(&inertia.mul_motion(&s.vel[i])) - s.ext[i];
        }
        for i in (1..n).rev() {
            // The joint's motion subspace is a unit axis k: I·s is column k
            // of the inertia, sᵀ·f is component k.
            let k = self.model.axes[i - 1].index();
            let art = s.art[i];
            let u = Force { ang: art.ang.column(k).into_owned(), lin: art.cross.row(k).transpose() };
            let d = u.ang[k];
            let inv_d = 1.0 / d;
            let u_torque = s.torque[i] - s.bias_force[i].ang[k];
            let mut reduced = art;
            reduced.sub_outer(&u, inv_d);
            let pa = s.bias_force[i]
                + reduced.mul_motion(&s.bias_acc[i])
                + Force { ang: u.ang * (u_torque * inv_d), lin: u.lin * (u_torque * inv_d) };
            let to_parent = s.xform[i].inertia_to_parent(&reduced);
            s.art[i - 1].add(&to_parent);
            let f_parent = s.xform[i].force_to_parent(&pa);
            s.bias_force[i - 1] += f_parent;
            s.u_force[i] = u;
            s.inv_d[i] = inv_d;
            s.u_torque[i] = u_torque;
        }
        let minus_p0 = Force { ang: -s.bias_force[0].ang, lin: -s.bias_force[0].lin };
        s.acc[0] = s.art[0]
            .solve(&minus_p0)
            .ok_or_else(|| SimError::Diverged { time_s: self.state.time_s, what: "singular head articulated inertia".into() })?;
        for i in 1..n {
            let k = self.model.axes[i - 1].index();
            let mut a = s.xform[i].motion_to_child(&s.acc[i - 1]) + s.bias_acc[i];
            let u = &s.u_force[i];
            let qdd = (s.u_torque[i] - a.dot(u)) * s.inv_d[i];
            s.joint_acc[i] = qdd;
            a.ang[k] += qdd;
            s.acc[i] = a;
        }
        Ok(())
    }

    /// Semi-implicit Euler: speeds first, then positions with the new speeds.
    fn integrate(&mut self) -> Result<(), SimError> {
        let dt = self.model.config.dt_s;
        let s = &self.scratch;
        self.last.head_acc = s.acc[0];
        self.last.head_vel = self.state.head_vel;
        self.last.head_rot = s.rot[0];
        let st = &mut self.state;
        // The head's linear velocity is integrated in the world frame (from the
        // classical acceleration ẍ = a + ω × v), its angular velocity in the
        // head frame: the body-frame form of the linear part would add a
        // first-order error that turns with the head and shows up as drift of
        // total linear momentum.
        let rot0 = s.rot[0];
        let vel = st.head_vel;
        let classical = s.acc[0].lin + vel.ang.cross(&vel.lin);
        let lin_world = rot0 * (vel.lin + classical * dt);
        st.head_vel.ang += s.acc[0].ang * dt;
        for j in 0..st.joint_vel.len() {
            st.joint_vel[j] += s.joint_acc[j + 1] * dt;
            st.joint_pos[j] += st.joint_vel[j] * dt;
        }
        st.head_pos += lin_world * dt;
        st.head_rot *= UnitQuaternion::from_scaled_axis(st.head_vel.ang * dt);
        st.head_vel.lin = st.head_rot.inverse_transform_vector(&lin_world);
        st.time_s += dt;
        self.check_finite()
    }

    fn check_finite(&self) -> Result<(), SimError> {
        let st = &self.state;
        let limit = self.model.config.max_speed;
        let speeds = st.joint_vel.iter().chain(st.head_vel.ang.iter()).chain(st.head_vel.lin.iter());
        let finite =
            st.head_pos.iter().chain(st.joint_pos.iter()).all(|x| x.is_finite()) && st.head_rot.coords.iter().all(|x| x.is_finite());
        if !finite || speeds.clone().any(|v| v.is_nan() || v.abs() > limit) {
            let worst = speeds.fold(0.0f64, |m, v| if v.is_finite() { m.max(v.abs()) } else { f64::INFINITY });
            return Err(SimError::Diverged {
                time_s: st.time_s,
                what: format!("state not finite or a speed above max_speed = {limit} (largest {worst:.3e})"),
            });
        }
        Ok(())
    }

    /// Head spatial acceleration of the last step (head coordinates) and the
    /// velocity/orientation it was computed at.
    pub(crate) fn last_head_motion(&self) -> (Motion, Motion, Mat3) {
        (self.last.head_acc, self.last.head_vel, self.last.head_rot)
    }

    /// Each joint's motor torque in the last step: the command clamped to
    /// the motor limit, before damping and the limit stops, N·m (what a
    /// `sensor_msgs/JointState` calls effort).
    pub fn motor_torques_nm(&self) -> &[f64] {
        &self.scratch.motor_torque_nm
    }

    /// Number of sphere contacts (ground + walls) in the last step.
    pub fn last_contacts(&self) -> usize {
        self.last.contacts
    }
}

/// One contact sphere of a link in one step: the link's orientation and
/// velocity, where the sphere sits on it, and the force laws' inputs.
/// Offsets and forces are in the world frame, `offset` from the centre.
struct Sphere<'a> {
    link: &'a crate::model::Link,
    rot: Mat3,
    vel: Motion,
    centre_local: Vec3,
    radius: f64,
    dt: f64,
}

impl Sphere<'_> {
    /// World velocity of the body point at `offset` from the centre.
    #[inline]
    fn point_vel(&self, offset: Vec3) -> Vec3 {
        let p_local = self.centre_local + self.rot.tr_mul(&offset);
        self.rot * (self.vel.lin + self.vel.ang.cross(&p_local))
    }

    /// Force `f` at `offset` as a spatial force on the link (link coordinates).
    #[inline]
    fn force_at(&self, offset: Vec3, f: Vec3) -> Force {
        let f_local = self.rot.tr_mul(&f);
        let p_local = self.centre_local + self.rot.tr_mul(&offset);
        Force { ang: p_local.cross(&f_local), lin: f_local }
    }

    /// The ground plane z = 0 at penetration `depth`: the normal law along z,
    /// Stribeck friction along x and y.
    #[inline]
    fn on_plane(&self, g: &ContactConfig, depth: f64) -> (Vec3, Vec3) {
        let (rot, link) = (&self.rot, self.link);
        let offset = Vec3::new(0.0, 0.0, -self.radius);
        let v = self.point_vel(offset);
        let fz = normal_force(g, depth, v.z);
        let p_local = self.centre_local - rot.row(2).transpose() * self.radius;
        let mx = link.contact_mass(&p_local, &rot.row(0).transpose());
        let my = link.contact_mass(&p_local, &rot.row(1).transpose());
        let fx = friction_force(g, v.x, fz, mx, self.dt);
        let fy = friction_force(g, v.y, fz, my, self.dt);
        (offset, Vec3::new(fx, fy, fz))
    }

    /// A heightfield's tangent plane with unit `normal` at penetration
    /// `depth`: the normal law along the normal, friction along two
    /// tangents (x and y on a level plane, as in [`Sphere::on_plane`]).
    #[inline]
    fn on_heightfield(&self, g: &ContactConfig, normal: Vec3, depth: f64) -> (Vec3, Vec3) {
        let offset = -normal * self.radius;
        let v = self.point_vel(offset);
        let fz = normal_force(g, depth, v.dot(&normal));
        let t1 = (Vec3::x() - normal * normal.x).normalize();
        let t2 = normal.cross(&t1);
        let p_local = self.centre_local + self.rot.tr_mul(&offset);
        let m1 = self.link.contact_mass(&p_local, &self.rot.tr_mul(&t1));
        let m2 = self.link.contact_mass(&p_local, &self.rot.tr_mul(&t2));
        let f1 = friction_force(g, v.dot(&t1), fz, m1, self.dt);
        let f2 = friction_force(g, v.dot(&t2), fz, m2, self.dt);
        (offset, normal * fz + t1 * f1 + t2 * f2)
    }

    /// A wall face with outward `normal` at penetration `depth`: the normal
    /// law along it, friction against the sliding direction.
    #[inline]
    fn on_wall(&self, w: &ContactConfig, normal: Vec3, depth: f64) -> (Vec3, Vec3) {
        let offset = -normal * self.radius;
        let v = self.point_vel(offset);
        let vn = v.dot(&normal);
        let fn_ = normal_force(w, depth, vn);
        let vt = v - normal * vn;
        let speed = vt.norm();
        let mut f = normal * fn_;
        if speed > 1e-12 {
            let dir = vt / speed;
            let p_local = self.centre_local + self.rot.tr_mul(&offset);
            let m = self.link.contact_mass(&p_local, &self.rot.tr_mul(&dir));
            f += dir * friction_force(w, speed, fn_, m, self.dt);
        }
        (offset, f)
    }
}

/// Contact of a sphere with a box: the outward normal (world) and the
/// penetration depth (m), or `None` when apart.
pub(crate) fn sphere_box(centre: &Vec3, radius: f64, b: &WallBox) -> Option<(Vec3, f64)> {
    let lo = Vec3::new(b.min[0], b.min[1], 0.0);
    let hi = Vec3::new(b.max[0], b.max[1], b.height_m);
    let closest = centre.sup(&lo).inf(&hi);
    let gap = centre - closest;
    let dist2 = gap.norm_squared();
    if dist2 >= radius * radius {
        return None;
    }
    if dist2 > 1e-18 {
        let dist = dist2.sqrt();
        return Some((gap / dist, radius - dist));
    }
    // Centre inside the box: push out through the nearest side or the top.
    let candidates = [
        (centre.x - lo.x, -Vec3::x()),
        (hi.x - centre.x, Vec3::x()),
        (centre.y - lo.y, -Vec3::y()),
        (hi.y - centre.y, Vec3::y()),
        (hi.z - centre.z, Vec3::z()),
    ];
    let (inside, normal) = candidates.into_iter().fold((f64::INFINITY, Vec3::z()), |a, c| if c.0 < a.0 { c } else { a });
    Some((normal, radius + inside))
}

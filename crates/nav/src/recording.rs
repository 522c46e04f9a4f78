//! A run as ROS 2 topics in an MCAP file (`--record run.mcap`), written as
//! the run goes: what Foxglove, RViz and `ros2 bag play` open.
//!
//! [`RunObserver`] is what the navigator tells about a run as it happens
//! (the shape of rapier's hooks: a trait, not closures over shared state);
//! [`Ros2Recorder`] is the observer that turns each event into messages:
//!
//! | topic | type | when |
//! | --- | --- | --- |
//! | `/tf` | `tf2_msgs/TFMessage` | every trajectory sample: world → `link0` … `link11`; every scan: world → `laser` |
//! | `/tf_static` | `tf2_msgs/TFMessage` | once, latched: `link0` → `imu` |
//! | `/robot_description` | `std_msgs/String` | once, latched: the robot's URDF (`slither export urdf`) |
//! | `/joint_states` | `sensor_msgs/JointState` | every sample: `joint1` … `joint11`, angle, rate, motor torque |
//! | `/imu` | `sensor_msgs/Imu` | every sample: head attitude, rate and specific force |
//! | `/odom` | `nav_msgs/Odometry` | every sample: the CoM, with the head's attitude; twist in that frame |
//! | `/map` | `nav_msgs/OccupancyGrid` | latched: the map the robot plans on, at the start, then whenever a scan has changed it: at a decision at most every 5 s (`MAP_INTERVAL_S`), and at the end |
//! | `/plan` | `nav_msgs/Path` | every plan and replan |
//! | `/waypoint` | `geometry_msgs/PoseStamped` | each new waypoint |
//! | `/scan` | `sensor_msgs/LaserScan` | every scan, in frame `laser` |
//! | `/cpg_params` | `slither_msgs/CpgParams` | every decision |
//!
//! Stamps are simulated time, the `t_s` of `trajectory.csv`. Frame and
//! joint names are those of `slither export urdf`. A write error (a full
//! disk) stops the recording and is reported by [`Ros2Recorder::finish`]:
//! the run itself goes on.

use std::path::Path;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use slither_gait::CpgParams;
use slither_io::recording::{Recording, RecordingError};
use slither_io::ros2::{
    CpgParamsMsg, Header, Imu, JointState, LaserScan, MapMetaData, NavPath, OccupancyGrid as GridMsg, Odometry, Pose, PoseStamped,
    PoseWithCovariance, Quaternion, StringMsg, TfMessage, Time, Transform, TransformStamped, Twist, TwistWithCovariance, Vector3,
};
use slither_plan::{Cell, OccupancyGrid, Waypoint};
use slither_sim::{RangeSensorConfig, Scan, Sim};

use slither_task::TickObserver;
use slither_task::open_loop::{GaitRun, SETTLE_S, run_open_loop_observed};

use crate::navigator::{LocalPolicy, NavConfig, navigate_observed};
use crate::outcome::NavOutcome;
use crate::trajectory::Sample;
use crate::world::World;

/// [`crate::navigate`], recorded as it goes into the MCAP file at `path`.
pub fn navigate_recorded(
    cfg: &NavConfig,
    world: &World,
    start: (f64, f64),
    goal: (f64, f64),
    policy: &dyn LocalPolicy,
    path: &Path,
) -> crate::Result<NavOutcome> {
    let mut recorder = Ros2Recorder::create(path, &cfg.local.sim, 0.0)?;
    let outcome = navigate_observed(cfg, world, start, goal, policy, &mut recorder)?;
    recorder.finish()?;
    Ok(outcome)
}

/// An open-loop gait run (`slither gait`), recorded into `path`: every
/// sample's topics and the gait's parameters once, stamped from the end of
/// the settling, as the run's CSV files are.
pub fn record_gait(
    sim: &slither_sim::SimConfig,
    gait: &slither_gait::GaitConfig,
    params: CpgParams,
    seconds: f64,
    sample_dt_s: f64,
    path: &Path,
) -> crate::Result<GaitRun> {
    struct Samples<'a>(&'a mut Ros2Recorder);
    impl TickObserver for Samples<'_> {
        fn after_tick(&mut self, sim: &Sim, _targets: &[f64]) -> bool {
            self.0.record_state(sim, sim.state.time_s);
            false
        }
    }
    let mut recorder = Ros2Recorder::create(path, sim, SETTLE_S)?;
    recorder.decision(SETTLE_S, &params);
    let run = run_open_loop_observed(sim, gait, params, seconds, sample_dt_s, &mut Samples(&mut recorder))?;
    recorder.finish()?;
    Ok(run)
}

/// What the navigator tells about a run as it happens; every method does
/// nothing unless implemented.
pub trait RunObserver {
    /// `sample` (a row of `trajectory.csv`) was taken of `sim`.
    fn sample(&mut self, _sim: &Sim, _sample: &Sample) {}
    /// A decision set the gait to `params` at `t_s`.
    fn decision(&mut self, _t_s: f64, _params: &CpgParams) {}
    /// A plan (the first or a replan) was made at `t_s`.
    fn plan(&mut self, _t_s: f64, _path: &[(f64, f64)]) {}
    /// The robot now drives to `waypoint`.
    fn waypoint(&mut self, _t_s: f64, _waypoint: &Waypoint) {}
    /// The range sensor took `scan` with settings `sensor`.
    fn scan(&mut self, _scan: &Scan, _sensor: &RangeSensorConfig) {}
    /// The map the robot plans on, at `t_s` (the true one under full
    /// knowledge, once; the map as built when a scan changed it, at most
    /// every [`crate::MAP_INTERVAL_S`], and at the end).
    fn map(&mut self, _t_s: f64, _map: &OccupancyGrid) {}
}

/// Sees nothing.
pub struct Unobserved;

impl RunObserver for Unobserved {}

/// Both observers see every event, the first first: a recording and
/// `trajectory.csv` written from one run.
impl<A: RunObserver, B: RunObserver> RunObserver for (A, B) {
    fn sample(&mut self, sim: &Sim, sample: &Sample) {
        self.0.sample(sim, sample);
        self.1.sample(sim, sample);
    }
    fn decision(&mut self, t_s: f64, params: &CpgParams) {
        self.0.decision(t_s, params);
        self.1.decision(t_s, params);
    }
    fn plan(&mut self, t_s: f64, path: &[(f64, f64)]) {
        self.0.plan(t_s, path);
        self.1.plan(t_s, path);
    }
    fn waypoint(&mut self, t_s: f64, waypoint: &Waypoint) {
        self.0.waypoint(t_s, waypoint);
        self.1.waypoint(t_s, waypoint);
    }
    fn scan(&mut self, scan: &Scan, sensor: &RangeSensorConfig) {
        self.0.scan(scan, sensor);
        self.1.scan(scan, sensor);
    }
    fn map(&mut self, t_s: f64, map: &OccupancyGrid) {
        self.0.map(t_s, map);
        self.1.map(t_s, map);
    }
}

/// Records a run as ROS 2 topics (see the module's table).
pub struct Ros2Recorder {
    recording: Option<Recording>,
    /// Subtracted from simulated time for the stamps, s.
    t0_s: f64,
    joint_names: Vec<String>,
    link_names: Vec<String>,
    error: Option<RecordingError>,
}

/// The frame everything is drawn in.
const WORLD: &str = "world";

impl Ros2Recorder {
    /// Starts a recording at `path` of the robot `sim` simulates. Stamps
    /// are simulated time less `t0_s`.
    pub fn create(path: &Path, sim: &slither_sim::SimConfig, t0_s: f64) -> crate::Result<Ros2Recorder> {
        let joints = sim.robot.n_links - 1;
        let urdf = StringMsg { data: slither_sim::export::urdf(sim)? };
        let mut recorder = Ros2Recorder {
            recording: Some(Recording::create(path)?),
            t0_s,
            joint_names: (1..=joints).map(|j| format!("joint{j}")).collect(),
            link_names: (0..=joints).map(|i| format!("link{i}")).collect(),
            error: None,
        };
        let imu_mount = TfMessage { transforms: vec![transform(0, "link0", "imu", Transform::default())] };
        recorder.put(|r| {
            r.write_latched("/robot_description", 0, &urdf)?;
            r.write_latched("/tf_static", 0, &imu_mount)
        });
        Ok(recorder)
    }

    /// Writes the summary and closes the file; the first write error of
    /// the run, if any.
    pub fn finish(mut self) -> Result<(), RecordingError> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        match self.recording.take() {
            Some(r) => r.finish(),
            None => Ok(()),
        }
    }

    fn stamp_ns(&self, t_s: f64) -> u64 {
        ((t_s - self.t0_s) * 1e9).round().max(0.0) as u64
    }

    /// One write; the first failure stops the recording.
    fn put(&mut self, write: impl FnOnce(&mut Recording) -> Result<(), RecordingError>) {
        if let Some(r) = self.recording.as_mut()
            && let Err(e) = write(r)
        {
            self.error = Some(e);
            self.recording = None;
        }
    }

    /// The topics of `sim`'s state, stamped `t_s`: `/tf`, `/joint_states`, `/imu`, `/odom`.
    fn record_state(&mut self, sim: &Sim, t_s: f64) {
        let ns = self.stamp_ns(t_s);
        let tf = TfMessage {
            transforms: sim
                .link_frames()
                .iter()
                .zip(&self.link_names)
                .map(|(f, name)| transform(ns, WORLD, name, Transform { translation: vector(&f.pos), rotation: quaternion_of(&f.rot) }))
                .collect(),
        };
        let s = &sim.state;
        let joints = JointState {
            header: header(ns, ""),
            name: self.joint_names.clone(),
            position: s.joint_pos.clone(),
            velocity: s.joint_vel.clone(),
            effort: sim.motor_torques_nm().to_vec(),
        };
        let attitude = quaternion(&s.head_rot);
        let imu = Imu {
            header: header(ns, "imu"),
            orientation: attitude,
            angular_velocity: vector(&s.head_vel.ang),
            linear_acceleration: vector(&sim.imu_specific_force()),
            ..Imu::default()
        };
        let com = sim.com();
        let odom = Odometry {
            header: header(ns, WORLD),
            child_frame_id: "com".into(),
            pose: PoseWithCovariance { pose: Pose { position: vector(&com), orientation: attitude }, ..Default::default() },
            twist: TwistWithCovariance {
                twist: Twist {
                    linear: vector(&s.head_rot.inverse_transform_vector(&sim.com_velocity())),
                    angular: vector(&s.head_vel.ang),
                },
                ..Default::default()
            },
        };
        self.put(|r| {
            r.write("/tf", ns, &tf)?;
            r.write("/joint_states", ns, &joints)?;
            r.write("/imu", ns, &imu)?;
            r.write("/odom", ns, &odom)
        });
    }
}

impl RunObserver for Ros2Recorder {
    fn sample(&mut self, sim: &Sim, sample: &Sample) {
        self.record_state(sim, sample.t);
    }

    fn decision(&mut self, t_s: f64, p: &CpgParams) {
        let ns = self.stamp_ns(t_s);
        let msg = CpgParamsMsg {
            header: header(ns, ""),
            amplitude_yaw: p.amplitude_yaw,
            amplitude_pitch: p.amplitude_pitch,
            omega_rad_per_tick: p.omega_rad_per_tick,
            lag_yaw: p.lag_yaw,
            lag_pitch: p.lag_pitch,
            offset_yaw: p.offset_yaw,
            offset_pitch: p.offset_pitch,
        };
        self.put(|r| r.write("/cpg_params", ns, &msg));
    }

    fn plan(&mut self, t_s: f64, path: &[(f64, f64)]) {
        let ns = self.stamp_ns(t_s);
        let poses = path
            .iter()
            .enumerate()
            .map(|(k, &(x, y))| {
                // Each pose faces the next point (the last, the one before it).
                let (a, b) = if k + 1 < path.len() { (path[k], path[k + 1]) } else { (path[k.saturating_sub(1)], path[k]) };
                PoseStamped { header: header(ns, WORLD), pose: flat_pose(x, y, (b.1 - a.1).atan2(b.0 - a.0)) }
            })
            .collect();
        let msg = NavPath { header: header(ns, WORLD), poses };
        self.put(|r| r.write("/plan", ns, &msg));
    }

    fn waypoint(&mut self, t_s: f64, w: &Waypoint) {
        let ns = self.stamp_ns(t_s);
        let msg = PoseStamped { header: header(ns, WORLD), pose: flat_pose(w.x, w.y, w.heading_rad) };
        self.put(|r| r.write("/waypoint", ns, &msg));
    }

    fn scan(&mut self, scan: &Scan, sensor: &RangeSensorConfig) {
        let ns = self.stamp_ns(scan.time_s);
        let n = scan.ranges_m.len();
        let laser = Transform {
            translation: Vector3 { x: scan.origin[0], y: scan.origin[1], z: scan.height_m },
            rotation: quaternion(&UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), scan.heading_rad)),
        };
        let tf = TfMessage { transforms: vec![transform(ns, WORLD, "laser", laser)] };
        let msg = LaserScan {
            header: header(ns, "laser"),
            angle_min: sensor.beam_angle_rad(0) as f32,
            angle_max: sensor.beam_angle_rad(n.saturating_sub(1)) as f32,
            angle_increment: if n > 1 { (sensor.beam_angle_rad(1) - sensor.beam_angle_rad(0)) as f32 } else { 0.0 },
            time_increment: 0.0,
            scan_time: (1.0 / sensor.rate_hz) as f32,
            range_min: sensor.min_range_m as f32,
            range_max: sensor.max_range_m as f32,
            ranges: scan.ranges_m.iter().map(|&r| r as f32).collect(),
            intensities: vec![],
        };
        self.put(|r| {
            r.write("/tf", ns, &tf)?;
            r.write("/scan", ns, &msg)
        });
    }

    fn map(&mut self, t_s: f64, map: &OccupancyGrid) {
        let ns = self.stamp_ns(t_s);
        let msg = GridMsg {
            header: header(ns, WORLD),
            info: MapMetaData {
                map_load_time: Time::from_ns(ns),
                resolution: map.resolution_m as f32,
                width: map.width as u32,
                height: map.height as u32,
                origin: flat_pose(map.origin[0], map.origin[1], 0.0),
            },
            data: map
                .cells
                .iter()
                .map(|c| match c {
                    Cell::Free => 0,
                    Cell::Occupied => 100,
                    Cell::Unknown => -1,
                })
                .collect(),
        };
        self.put(|r| r.write_latched("/map", ns, &msg));
    }
}

fn header(ns: u64, frame: &str) -> Header {
    Header { stamp: Time::from_ns(ns), frame_id: frame.to_string() }
}

fn transform(ns: u64, parent: &str, child: &str, transform: Transform) -> TransformStamped {
    TransformStamped { header: header(ns, parent), child_frame_id: child.to_string(), transform }
}

fn vector(v: &nalgebra::Vector3<f64>) -> Vector3 {
    Vector3 { x: v.x, y: v.y, z: v.z }
}

fn quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
}

fn quaternion_of(rot: &Matrix3<f64>) -> Quaternion {
    quaternion(&UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*rot)))
}

/// A pose on the ground plane at (x, y), facing `heading_rad`.
fn flat_pose(x: f64, y: f64, heading_rad: f64) -> Pose {
    Pose {
        position: Vector3 { x, y, z: 0.0 },
        orientation: quaternion(&UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), heading_rad)),
    }
}

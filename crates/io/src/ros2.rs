//! ROS 2 messages as plain data: the structs, their `.msg` definitions,
//! and their CDR bytes, for recordings that ROS 2 tools read ([`crate::recording`]).
//!
//! Each struct mirrors its ROS 2 message field for field, in order, so
//! that serde's field order is the wire order; `cdr-encoding` supplies
//! the CDR rules (alignment, length-prefixed sequences and strings), and
//! [`cdr_bytes`] puts the 4-byte encapsulation header in front. Each type's
//! [`MsgDef`] is its `.msg` text as ROS 2 (Jazzy) ships it, less comments
//! and defaults, and the definitions it uses: the schema an MCAP file
//! carries so that readers need no ROS installation.
//!
//! ```
//! use slither_io::ros2::{JointState, Header, RosMessage, Time, cdr_bytes};
//! let msg = JointState {
//!     header: Header { stamp: Time::from_ns(1_500_000_000), frame_id: String::new() },
//!     name: vec!["joint1".into()],
//!     position: vec![0.25],
//!     velocity: vec![0.0],
//!     effort: vec![1.0],
//! };
//! let bytes = cdr_bytes(&msg).unwrap();
//! assert_eq!(&bytes[..4], &[0, 1, 0, 0]); // CDR, little-endian
//! assert!(JointState::DEF.schema().starts_with("std_msgs/Header header\n"));
//! ```

use serde::{Deserialize, Serialize};

/// A ROS 2 message type: its name (`pkg/msg/Type`), its own fields as
/// `.msg` text, and the message types those fields use.
#[derive(Debug)]
pub struct MsgDef {
    /// `package/msg/Type`.
    pub name: &'static str,
    /// The fields, one `type name` per line.
    pub fields: &'static str,
    /// The message types the fields use (not the primitives).
    pub uses: &'static [&'static MsgDef],
}

impl MsgDef {
    /// The `ros2msg` schema text: this type's fields, then each type it
    /// uses (depth first, once each) after a line of `=` and `MSG: pkg/Type`,
    /// the layout rosbag2 writes into MCAP files.
    pub fn schema(&self) -> String {
        let mut seen: Vec<&'static str> = vec![self.name];
        let mut text = self.fields.to_string();
        fn walk(def: &MsgDef, seen: &mut Vec<&'static str>, text: &mut String) {
            for used in def.uses {
                if seen.contains(&used.name) {
                    continue;
                }
                seen.push(used.name);
                text.push_str(&"=".repeat(80));
                text.push_str("\nMSG: ");
                text.push_str(&used.name.replace("/msg/", "/"));
                text.push('\n');
                text.push_str(used.fields);
                walk(used, seen, text);
            }
        }
        walk(self, &mut seen, &mut text);
        text
    }
}

/// A message struct with its ROS 2 definition.
pub trait RosMessage: Serialize {
    /// The ROS 2 type.
    const DEF: &'static MsgDef;
}

/// The CDR bytes of `msg` as ROS 2 publishes them: the encapsulation
/// header (CDR, little-endian), then the fields.
pub fn cdr_bytes<M: RosMessage>(msg: &M) -> Result<Vec<u8>, cdr_encoding::Error> {
    let mut bytes = vec![0u8, 1, 0, 0];
    bytes.extend(cdr_encoding::to_vec::<M, byteorder::LittleEndian>(msg)?);
    Ok(bytes)
}

/// Decodes CDR bytes written by [`cdr_bytes`] (for tests and tools).
pub fn from_cdr_bytes<'de, M: Deserialize<'de>>(bytes: &'de [u8]) -> Result<M, cdr_encoding::Error> {
    if bytes.len() < 4 || bytes[..2] != [0, 1] {
        return Err(cdr_encoding::Error::Message("not little-endian CDR (header 00 01)".into()));
    }
    cdr_encoding::from_bytes::<M, byteorder::LittleEndian>(&bytes[4..]).map(|(m, _)| m)
}

macro_rules! msg_def {
    ($konst:ident, $name:literal, $fields:literal, [$($used:ident),*]) => {
        #[doc = concat!("The definition of `", $name, "`.")]
        pub static $konst: MsgDef = MsgDef { name: $name, fields: $fields, uses: &[$(&$used),*] };
    };
}

msg_def!(TIME, "builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec\n", []);
msg_def!(HEADER, "std_msgs/msg/Header", "builtin_interfaces/Time stamp\nstring frame_id\n", [TIME]);
msg_def!(VECTOR3, "geometry_msgs/msg/Vector3", "float64 x\nfloat64 y\nfloat64 z\n", []);
msg_def!(POINT, "geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z\n", []);
msg_def!(QUATERNION, "geometry_msgs/msg/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n", []);
msg_def!(POSE, "geometry_msgs/msg/Pose", "Point position\nQuaternion orientation\n", [POINT, QUATERNION]);
msg_def!(POSE_STAMPED, "geometry_msgs/msg/PoseStamped", "std_msgs/Header header\nPose pose\n", [HEADER, POSE]);
msg_def!(TRANSFORM, "geometry_msgs/msg/Transform", "Vector3 translation\nQuaternion rotation\n", [VECTOR3, QUATERNION]);
msg_def!(
    TRANSFORM_STAMPED,
    "geometry_msgs/msg/TransformStamped",
    "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
    [HEADER, TRANSFORM]
);
msg_def!(TWIST, "geometry_msgs/msg/Twist", "Vector3 linear\nVector3 angular\n", [VECTOR3]);
msg_def!(POSE_WITH_COVARIANCE, "geometry_msgs/msg/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n", [POSE]);
msg_def!(TWIST_WITH_COVARIANCE, "geometry_msgs/msg/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n", [TWIST]);
msg_def!(TF_MESSAGE, "tf2_msgs/msg/TFMessage", "geometry_msgs/TransformStamped[] transforms\n", [TRANSFORM_STAMPED]);
msg_def!(
    JOINT_STATE,
    "sensor_msgs/msg/JointState",
    "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n",
    [HEADER]
);
msg_def!(
    IMU,
    "sensor_msgs/msg/Imu",
    "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n",
    [HEADER, QUATERNION, VECTOR3]
);
msg_def!(
    LASER_SCAN,
    "sensor_msgs/msg/LaserScan",
    "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\nfloat32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\nfloat32[] ranges\nfloat32[] intensities\n",
    [HEADER]
);
msg_def!(
    MAP_META_DATA,
    "nav_msgs/msg/MapMetaData",
    "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin\n",
    [TIME, POSE]
);
msg_def!(OCCUPANCY_GRID, "nav_msgs/msg/OccupancyGrid", "std_msgs/Header header\nMapMetaData info\nint8[] data\n", [HEADER, MAP_META_DATA]);
msg_def!(NAV_PATH, "nav_msgs/msg/Path", "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n", [HEADER, POSE_STAMPED]);
msg_def!(
    ODOMETRY,
    "nav_msgs/msg/Odometry",
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
    [HEADER, POSE_WITH_COVARIANCE, TWIST_WITH_COVARIANCE]
);
msg_def!(STRING, "std_msgs/msg/String", "string data\n", []);
msg_def!(
    CPG_PARAMS,
    "slither_msgs/msg/CpgParams",
    "std_msgs/Header header\nfloat64 amplitude_yaw\nfloat64 amplitude_pitch\nfloat64 omega_rad_per_tick\nfloat64 lag_yaw\nfloat64 lag_pitch\nfloat64 offset_yaw\nfloat64 offset_pitch\n",
    [HEADER]
);

/// `builtin_interfaces/Time`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds past `sec`, below 10⁹.
    pub nanosec: u32,
}

impl Time {
    /// The time `ns` nanoseconds after zero.
    pub fn from_ns(ns: u64) -> Time {
        Time { sec: (ns / 1_000_000_000) as i32, nanosec: (ns % 1_000_000_000) as u32 }
    }
}

/// `std_msgs/Header`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When.
    pub stamp: Time,
    /// The frame the message's values are in.
    pub frame_id: String,
}

/// `geometry_msgs/Vector3` (and `Point`, which has the same fields).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w (1 for no rotation).
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Quaternion {
        Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 }
    }
}

/// `geometry_msgs/Pose`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position, m.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `geometry_msgs/PoseStamped`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}

/// `geometry_msgs/Transform`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation, m.
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}

/// `geometry_msgs/TransformStamped`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Stamp and parent frame.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// The child frame in the parent's.
    pub transform: Transform,
}

/// `tf2_msgs/TFMessage`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}

/// `sensor_msgs/JointState`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Stamp (no frame).
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Angles, rad.
    pub position: Vec<f64>,
    /// Rates, rad/s.
    pub velocity: Vec<f64>,
    /// Torques, N·m.
    pub effort: Vec<f64>,
}

/// `sensor_msgs/Imu`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Imu {
    /// Stamp and the sensor's frame.
    pub header: Header,
    /// The sensor's attitude in the world.
    pub orientation: Quaternion,
    /// Zero: the attitude is exact.
    pub orientation_covariance: [f64; 9],
    /// Rate, rad/s, in the sensor's frame.
    pub angular_velocity: Vector3,
    /// Zero: the rate is exact.
    pub angular_velocity_covariance: [f64; 9],
    /// Specific force, m/s², in the sensor's frame.
    pub linear_acceleration: Vector3,
    /// Zero: the specific force is exact.
    pub linear_acceleration_covariance: [f64; 9],
}

/// `sensor_msgs/LaserScan`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LaserScan {
    /// Stamp and the scanner's frame.
    pub header: Header,
    /// First beam's angle, rad.
    pub angle_min: f32,
    /// Last beam's angle, rad.
    pub angle_max: f32,
    /// Between beams, rad.
    pub angle_increment: f32,
    /// Between beams, s.
    pub time_increment: f32,
    /// Between scans, s.
    pub scan_time: f32,
    /// Nearest reading, m.
    pub range_min: f32,
    /// Farthest reading, m.
    pub range_max: f32,
    /// Ranges, m (+∞ nothing within range, NaN no reading).
    pub ranges: Vec<f32>,
    /// Empty: the sensor reports no intensities.
    pub intensities: Vec<f32>,
}

/// `nav_msgs/MapMetaData`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MapMetaData {
    /// When the map was made.
    pub map_load_time: Time,
    /// Cell side, m.
    pub resolution: f32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Where cell (0, 0)'s corner lies in the world.
    pub origin: Pose,
}

/// `nav_msgs/OccupancyGrid`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OccupancyGrid {
    /// Stamp and frame.
    pub header: Header,
    /// Size and placement.
    pub info: MapMetaData,
    /// Row-major from (0, 0): 0 free, 100 occupied, −1 unknown.
    pub data: Vec<i8>,
}

/// `nav_msgs/Path`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NavPath {
    /// Stamp and frame.
    pub header: Header,
    /// The poses along it.
    pub poses: Vec<PoseStamped>,
}

/// A 6×6 covariance, row-major (serde derives arrays only up to 32).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Covariance6(pub [f64; 36]);

impl Default for Covariance6 {
    fn default() -> Covariance6 {
        Covariance6([0.0; 36])
    }
}

impl Serialize for Covariance6 {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut t = serializer.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

/// `geometry_msgs/PoseWithCovariance`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Its covariance.
    pub covariance: Covariance6,
}

/// `geometry_msgs/Twist`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Velocity, m/s.
    pub linear: Vector3,
    /// Rate, rad/s.
    pub angular: Vector3,
}

/// `geometry_msgs/TwistWithCovariance`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TwistWithCovariance {
    /// The twist.
    pub twist: Twist,
    /// Its covariance.
    pub covariance: Covariance6,
}

/// `nav_msgs/Odometry`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Odometry {
    /// Stamp and the pose's frame.
    pub header: Header,
    /// The frame the twist is in.
    pub child_frame_id: String,
    /// The pose.
    pub pose: PoseWithCovariance,
    /// The velocity.
    pub twist: TwistWithCovariance,
}

/// `std_msgs/String`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StringMsg {
    /// The text.
    pub data: String,
}

/// `slither_msgs/CpgParams`: the 7 values of one decision of the local
/// navigator (SPEC §3), in action order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CpgParamsMsg {
    /// When the decision was taken.
    pub header: Header,
    /// Yaw amplitude, rad.
    pub amplitude_yaw: f64,
    /// Pitch amplitude, rad.
    pub amplitude_pitch: f64,
    /// Phase advance per CPG tick, rad.
    pub omega_rad_per_tick: f64,
    /// Yaw phase lag, rad.
    pub lag_yaw: f64,
    /// Pitch phase lag, rad.
    pub lag_pitch: f64,
    /// Yaw offset, rad.
    pub offset_yaw: f64,
    /// Pitch offset, rad.
    pub offset_pitch: f64,
}

macro_rules! ros_message {
    ($($ty:ty => $def:ident),* $(,)?) => {
        $(impl RosMessage for $ty { const DEF: &'static MsgDef = &$def; })*
    };
}

ros_message!(
    PoseStamped => POSE_STAMPED,
    TfMessage => TF_MESSAGE,
    JointState => JOINT_STATE,
    Imu => IMU,
    LaserScan => LASER_SCAN,
    OccupancyGrid => OCCUPANCY_GRID,
    NavPath => NAV_PATH,
    Odometry => ODOMETRY,
    CpgParamsMsg => CPG_PARAMS,
    StringMsg => STRING,
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schema_lists_each_used_type_once_after_the_fields() {
        let s = Odometry::DEF.schema();
        assert!(s.starts_with("std_msgs/Header header\nstring child_frame_id\n"));
        for used in ["std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Twist"] {
            assert_eq!(s.matches(&format!("MSG: {used}\n")).count(), 1, "{used} in\n{s}");
        }
        assert_eq!(s.matches("MSG: geometry_msgs/Vector3\n").count(), 1);
    }

    #[test]
    fn cdr_layout_is_ros2s_byte_for_byte() {
        // Header: sec, nanosec, string "w" (length 2 with its NUL), then the
        // string sequence, then float64 sequences, each value aligned to its
        // size from the start of the fields (after the encapsulation header).
        let msg = JointState {
            header: Header { stamp: Time { sec: 1, nanosec: 2 }, frame_id: "w".into() },
            name: vec!["a".into()],
            position: vec![0.5],
            velocity: vec![],
            effort: vec![],
        };
        let b = cdr_bytes(&msg).unwrap();
        let expect: Vec<u8> = [
            &[0u8, 1, 0, 0][..],
            &1i32.to_le_bytes(),
            &2u32.to_le_bytes(),
            &2u32.to_le_bytes(),
            b"w\0",
            &[0, 0], // pad to 4
            &1u32.to_le_bytes(),
            &2u32.to_le_bytes(),
            b"a\0",
            &[0, 0],
            &1u32.to_le_bytes(), // ends at 32: the float64 needs no pad
            &0.5f64.to_le_bytes(),
            &0u32.to_le_bytes(),
            &0u32.to_le_bytes(),
        ]
        .concat();
        assert_eq!(b, expect);
        assert_eq!(from_cdr_bytes::<JointState>(&b).unwrap(), msg);
    }

    #[test]
    fn time_splits_nanoseconds() {
        assert_eq!(Time::from_ns(3_000_000_007), Time { sec: 3, nanosec: 7 });
    }
}

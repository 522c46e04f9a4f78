//! # slither-sim — physics (layer 1 of 7: the bottom)
//!
//! The COBRA rigid-body simulator. Owns the robot model (12 links, 11
//! alternating yaw/pitch joints, a floating head), its O(n) articulated-body
//! forward dynamics, compliant ground and wall contact with Stribeck
//! friction, joint limits, semi-implicit integration, terrain, walls and the
//! on-board sensors (IMU). It depends on no other slither crate and knows
//! nothing of gaits, plans or learning.
//!
//! ```
//! use slither_sim::{Sim, SimConfig};
//!
//! // The default 12-link robot, lying straight on flat ground, no walls.
//! let mut sim = Sim::new(SimConfig::default(), vec![]).unwrap();
//! for _ in 0..100 {
//!     sim.step(&[0.0; 11]).unwrap(); // 0.1 s with the motors off
//! }
//! let s = &sim.state;
//! assert!(s.head_pos.iter().chain(&s.joint_pos).chain(&s.joint_vel).all(|v| v.is_finite()));
//! // Still resting on the ground: the centre of mass about one radius up.
//! let z = sim.com().z;
//! assert!(z > 0.02 && z < 0.045, "com height {z}");
//! ```
//!
//! Stages live in their own modules: [`spatial`] (6-D algebra), [`model`]
//! (constant data), [`sim`] (kinematics → contact → dynamics → integration),
//! [`contact`] (force laws), [`walls`] (wall boxes and their grid),
//! [`sensors`] (readings and ground truth).

pub mod bench;
pub mod config;
pub mod contact;
pub mod export;
pub mod inverse;
pub mod model;
pub mod range;
pub mod sensors;
pub mod sim;
pub mod spatial;
pub mod terrain;
pub mod terrain_spec;
pub mod walls;

pub use config::{ContactConfig, RobotConfig, STANDARD_GRAVITY_MPS2, SimConfig};
pub use model::{JointAxis, Model};
pub use range::{RangeSensor, RangeSensorConfig, Scan};
pub use sensors::{LinkFrame, Sensors, WallReport};
pub use sim::{Sim, State};
pub use spatial::{Mat3, Motion, Vec3};
pub use terrain::Terrain;
pub use terrain_spec::TerrainSpec;
pub use walls::{WallBox, WallGrid, WallShape};

/// Everything that can go wrong in the simulator.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SimError {
    /// A configuration value is out of range; the message names the field.
    #[error("bad simulation config: {0}")]
    Config(String),
    /// A call got input of the wrong shape.
    #[error("bad simulator input: {0}")]
    Input(String),
    /// The state became non-finite or blew up.
    #[error("simulation diverged at t = {time_s:.3} s: {what}")]
    Diverged {
        /// Simulated time of the failure, s.
        time_s: f64,
        /// What was detected.
        what: String,
    },
}

//! # slither-sim — the COBRA rigid-body simulator
//!
//! Owns the robot model (12 links, 11 alternating yaw/pitch joints, a floating
//! head), its O(n) articulated-body forward dynamics, compliant ground and
//! wall contact with Stribeck friction, joint limits, semi-implicit
//! integration and the on-board sensors. It knows nothing of gaits, plans or
//! learning.
//!
//! ```
//! use slither_sim::{Sim, SimConfig};
//! let mut sim = Sim::new(SimConfig::default(), vec![]).unwrap();
//! for _ in 0..1000 {
//!     sim.step(&[0.0; 11]).unwrap(); // 1 s of the robot lying still
//! }
//! assert!(sim.com().z < 0.045);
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
pub mod sensors;
pub mod sim;
pub mod spatial;
pub mod terrain;
pub mod walls;

pub use config::{ContactConfig, RobotConfig, STANDARD_GRAVITY_MPS2, SimConfig};
pub use model::{JointAxis, Model};
pub use sensors::{LinkFrame, Sensors, WallReport};
pub use sim::{Sim, State};
pub use spatial::{Mat3, Motion, Vec3};
pub use terrain::Terrain;
pub use walls::{WallBox, WallGrid};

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

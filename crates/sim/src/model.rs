//! The constant part of the simulation: link inertias, joint axes and contact
//! sphere positions derived once from a [`SimConfig`].
//!
//! Frames: link 0 (the head) has its frame at its centre; link i ≥ 1 has its
//! frame at joint i, the joint to its parent. Every frame's x axis points
//! toward the head, so a straight robot lying flat has all frames aligned and
//! the body extends along −x from the head.

use crate::SimError;
use crate::config::SimConfig;
use crate::spatial::{ArtInertia, Mat3, Vec3};

/// Axis of a revolute joint, in the child link's frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointAxis {
    /// About the link z axis (turns the body left/right when lying flat).
    Yaw,
    /// About the link y axis (lifts the body).
    Pitch,
}

impl JointAxis {
    /// Unit axis in link coordinates.
    pub fn unit(self) -> Vec3 {
        Vec3::ith(self.index(), 1.0)
    }
    /// Index of the axis in link coordinates (y = 1, z = 2).
    #[inline]
    pub fn index(self) -> usize {
        match self {
            JointAxis::Yaw => 2,
            JointAxis::Pitch => 1,
        }
    }
    /// Child orientation relative to the parent for joint angle `angle` (rad).
    #[inline]
    pub fn rotation(self, angle: f64) -> Mat3 {
        let (s, c) = angle.sin_cos();
        self.rotation_of(s, c)
    }
    /// [`JointAxis::rotation`] from the angle's sine and cosine.
    #[inline]
    pub fn rotation_of(self, s: f64, c: f64) -> Mat3 {
        match self {
            JointAxis::Yaw => Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            JointAxis::Pitch => Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        }
    }
}

/// One rigid link.
#[derive(Clone, Debug)]
pub struct Link {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vec3,
    /// Spatial inertia about the link frame origin.
    pub inertia: ArtInertia,
    /// Centres of the two contact spheres in the link frame, m.
    pub spheres: [Vec3; 2],
    /// Inverse principal moments of inertia about the CoM (link axes), 1/(kg·m²).
    pub inv_inertia_com: Vec3,
    /// Position of the joint to the next link (toward the tail), link frame, m.
    pub child_joint: Vec3,
}

impl Link {
    /// Effective mass (kg) of this link, were it free, at `point` (link
    /// frame) along the unit direction `dir` (link frame), halved because
    /// both end spheres may push at once. Joints only add inertia, so this is
    /// a lower bound on the true value: what the implicit friction damping in
    /// `contact` needs.
    #[inline]
    pub fn contact_mass(&self, point: &Vec3, dir: &Vec3) -> f64 {
        let lever = (point - self.com).cross(dir);
        let inv = 1.0 / self.mass_kg + lever.component_mul(&lever).dot(&self.inv_inertia_com);
        0.5 / inv
    }
}

/// The robot model: links 0..n, joint j connects link j−1 (parent) to link j.
#[derive(Clone, Debug)]
pub struct Model {
    /// The configuration the model was built from.
    pub config: SimConfig,
    /// Links from head to tail.
    pub links: Vec<Link>,
    /// `axes[j − 1]` is the axis of joint j, alternating from yaw at the head.
    pub axes: Vec<JointAxis>,
    /// Total mass, kg.
    pub total_mass_kg: f64,
}

impl Model {
    /// Validates `config` and derives the model.
    pub fn new(config: SimConfig) -> Result<Self, SimError> {
        config.validate()?;
        let r = &config.robot;
        let n = r.n_links;
        let length = r.link_length_m;
        let radius = r.link_radius_m;
        let mut links = Vec::with_capacity(n);
        for i in 0..n {
            let mass = if i == 0 || i + 1 == n { r.end_mass_kg } else { r.link_mass_kg };
            // The head frame is at its centre; the others at their front joint.
            let com = if i == 0 { Vec3::zeros() } else { Vec3::new(-length / 2.0, 0.0, 0.0) };
            let child_joint = com - Vec3::new(length / 2.0, 0.0, 0.0);
            // Solid cylinder of the link's length and radius about its CoM.
            let i_axial = mass * radius * radius / 2.0;
            let i_trans = mass * (3.0 * radius * radius + length * length) / 12.0;
            let inertia_com = Mat3::from_diagonal(&Vec3::new(i_axial, i_trans, i_trans));
            let inset = length / 2.0 - radius;
            let spheres = [com + Vec3::new(inset, 0.0, 0.0), com - Vec3::new(inset, 0.0, 0.0)];
            links.push(Link {
                mass_kg: mass,
                com,
                inertia: ArtInertia::rigid(mass, com, inertia_com),
                inv_inertia_com: Vec3::new(1.0 / i_axial, 1.0 / i_trans, 1.0 / i_trans),
                spheres,
                child_joint,
            });
        }
        let axes = (1..n).map(|j| if j % 2 == 1 { JointAxis::Yaw } else { JointAxis::Pitch }).collect();
        let total_mass_kg = links.iter().map(|l| l.mass_kg).sum();
        Ok(Model { config, links, axes, total_mass_kg })
    }

    /// Number of joints (links − 1).
    pub fn n_joints(&self) -> usize {
        self.axes.len()
    }

    /// Position of joint j (1-based) in its parent link's frame.
    pub fn joint_offset(&self, joint: usize) -> Vec3 {
        self.links[joint - 1].child_joint
    }
}

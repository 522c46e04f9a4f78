//! Minimal spatial (6-D) algebra after Featherstone, "Rigid Body Dynamics
//! Algorithms" (2008): vectors are `[angular; linear]`, all in body
//! coordinates, and only the operations the articulated-body algorithm needs.

use nalgebra::{Matrix3, Vector3};

/// 3-vector in metres, radians or newtons depending on use.
pub type Vec3 = Vector3<f64>;
/// 3×3 matrix (rotations and inertia blocks).
pub type Mat3 = Matrix3<f64>;
/// A quaternion (w, i, j, k), not necessarily unit.
pub type Quat = nalgebra::Quaternion<f64>;
/// A rotation as a unit quaternion (the head's orientation).
pub type UnitQuat = nalgebra::UnitQuaternion<f64>;

/// A motion vector: angular velocity (rad/s) and the velocity of the body
/// point at the frame origin (m/s), or their time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part, rad/s (or rad/s²).
    pub ang: Vec3,
    /// Linear part, m/s (or m/s²).
    pub lin: Vec3,
}

/// A force vector: moment about the frame origin (N·m) and force (N).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Moment about the frame origin, N·m.
    pub ang: Vec3,
    /// Force, N.
    pub lin: Vec3,
}

impl Motion {
    /// Both parts zero.
    pub fn zero() -> Self {
        Self::default()
    }
    /// `self ×m other` (Featherstone's crm): derivative of a motion vector
    /// carried by a frame moving with velocity `self`.
    #[inline]
    pub fn cross_motion(&self, other: &Motion) -> Motion {
        Motion { ang: self.ang.cross(&other.ang), lin: self.ang.cross(&other.lin) + self.lin.cross(&other.ang) }
    }
    /// `self ×f force` (Featherstone's crf).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force { ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin), lin: self.ang.cross(&f.lin) }
    }
    /// Scalar power product with a force, W.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion { ang: self.ang + o.ang, lin: self.lin + o.lin }
    }
}

impl std::ops::Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force { ang: self.ang + o.ang, lin: self.lin + o.lin }
    }
}

impl std::ops::AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, o: Force) {
        self.ang += o.ang;
        self.lin += o.lin;
    }
}

impl std::ops::Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, o: Force) -> Force {
        Force { ang: self.ang - o.ang, lin: self.lin - o.lin }
    }
}

/// `[v]×` as a matrix.
#[inline]
pub fn skew(v: &Vec3) -> Mat3 {
    Mat3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Plücker transform from a parent frame to a child frame: the child origin
/// sits at `pos` (parent coordinates) and `rot` maps parent coordinates to
/// child coordinates (`rot = Rᵀ` for a child orientation `R`).
#[derive(Clone, Copy, Debug)]
pub struct Transform {
    /// Parent → child coordinate rotation.
    pub rot: Mat3,
    /// Child origin in parent coordinates, m.
    pub pos: Vec3,
}

impl Transform {
    /// Expresses a parent motion vector in child coordinates.
    #[inline]
    pub fn motion_to_child(&self, m: &Motion) -> Motion {
        Motion { ang: self.rot * m.ang, lin: self.rot * (m.lin - self.pos.cross(&m.ang)) }
    }
    /// Expresses a child force vector in parent coordinates (Xᵀ f).
    #[inline]
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let lin = self.rot.tr_mul(&f.lin);
        Force { ang: self.rot.tr_mul(&f.ang) + self.pos.cross(&lin), lin }
    }
    /// Expresses a child articulated inertia in parent coordinates (Xᵀ I X).
    pub fn inertia_to_parent(&self, i: &ArtInertia) -> ArtInertia {
        let e = &self.rot;
        let et = e.transpose();
        let ang = et * i.ang * e;
        let cross = et * i.cross * e;
        let lin = et * i.lin * e;
        let rx = skew(&self.pos);
        let cross_a = cross + rx * lin;
        let ang_a = ang + rx * cross.transpose() - cross_a * rx;
        ArtInertia { ang: ang_a, cross: cross_a, lin }
    }
}

/// A symmetric 6×6 (articulated) inertia `[[ang, cross], [crossᵀ, lin]]`
/// about the frame origin: `force = I · acceleration`.
#[derive(Clone, Copy, Debug)]
pub struct ArtInertia {
    /// Rotational block, kg·m².
    pub ang: Mat3,
    /// Coupling block, kg·m.
    pub cross: Mat3,
    /// Translational block, kg.
    pub lin: Mat3,
}

impl ArtInertia {
    /// Rigid-body inertia of mass `mass` (kg) with its centre of mass at `com`
    /// and rotational inertia `inertia_com` about the CoM (frame axes).
    pub fn rigid(mass: f64, com: Vec3, inertia_com: Mat3) -> Self {
        let cx = skew(&com);
        ArtInertia { ang: inertia_com - cx * cx * mass, cross: cx * mass, lin: Mat3::identity() * mass }
    }
    /// `I · m`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force { ang: self.ang * m.ang + self.cross * m.lin, lin: self.cross.tr_mul(&m.ang) + self.lin * m.lin }
    }
    /// `self −= u uᵀ / d` for a spatial force `u`.
    #[inline]
    pub fn sub_outer(&mut self, u: &Force, inv_d: f64) {
        self.ang -= u.ang * u.ang.transpose() * inv_d;
        self.cross -= u.ang * u.lin.transpose() * inv_d;
        self.lin -= u.lin * u.lin.transpose() * inv_d;
    }
    /// Element-wise sum.
    #[inline]
    pub fn add(&mut self, o: &ArtInertia) {
        self.ang += o.ang;
        self.cross += o.cross;
        self.lin += o.lin;
    }
    /// Solves `I · a = f` for `a` (Schur complement on the 3×3 blocks).
    /// Returns `None` when the inertia is singular.
    pub fn solve(&self, f: &Force) -> Option<Motion> {
        // [A B; Bᵀ C] [x; y] = [p; q]: y = S⁻¹ (q − Bᵀ A⁻¹ p), S = C − Bᵀ A⁻¹ B.
        let a_inv = self.ang.try_inverse()?;
        let bt_ainv = self.cross.transpose() * a_inv;
        let schur = self.lin - bt_ainv * self.cross;
        let lin = schur.try_inverse()? * (f.lin - bt_ainv * f.ang);
        let ang = a_inv * (f.ang - self.cross * lin);
        Some(Motion { ang, lin })
    }
}

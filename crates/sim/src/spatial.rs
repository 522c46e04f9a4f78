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

/// The transform across one of COBRA's joints: the child frame turned by an
/// angle about the parent's z axis (yaw) or y axis (pitch), its origin at
/// `offset_x_m` on the parent's x axis (where [`crate::Model`] puts every
/// joint). The step spends most of its arithmetic in these products, and
/// the structure leaves at most two non-zero terms in each sum. Two terms
/// add the same in either order and the zeros add nothing, so these
/// products give exactly the numbers of the dense [`Transform`] ones (up to
/// the sign of a zero; tested bit for bit) in about a third of the work.
#[derive(Clone, Copy, Debug)]
pub struct JointTransform {
    /// The axis turned about.
    pub axis: crate::JointAxis,
    /// Cosine of the joint angle.
    pub cos: f64,
    /// Sine of the joint angle.
    pub sin: f64,
    /// Child origin on the parent's x axis, m.
    pub offset_x_m: f64,
}

impl JointTransform {
    /// The transform at joint angle `angle_rad` (the sine and cosine of
    /// [`crate::JointAxis::rotation`]).
    #[inline]
    pub fn new(axis: crate::JointAxis, angle_rad: f64, offset_x_m: f64) -> Self {
        let (sin, cos) = angle_rad.sin_cos();
        JointTransform { axis, cos, sin, offset_x_m }
    }

    /// The same transform as a dense [`Transform`].
    pub fn dense(&self) -> Transform {
        Transform { rot: self.child_rotation().transpose(), pos: self.offset() }
    }

    /// Child origin in parent coordinates, m.
    #[inline]
    pub fn offset(&self) -> Vec3 {
        Vec3::new(self.offset_x_m, 0.0, 0.0)
    }

    /// Child orientation in the parent (child → parent coordinates).
    pub fn child_rotation(&self) -> Mat3 {
        self.axis.rotation_of(self.sin, self.cos)
    }

    /// The rotation as the plane it turns, (x, `q`), and the sine signed so
    /// that a parent vector's components become `x' = c·x + σ·v_q`,
    /// `v_q' = c·v_q − σ·x` in the child.
    #[inline]
    fn plane(&self) -> (usize, f64) {
        match self.axis {
            crate::JointAxis::Yaw => (1, self.sin),
            crate::JointAxis::Pitch => (2, -self.sin),
        }
    }

    /// Parent coordinates → child coordinates of a 3-vector (`E v`).
    #[inline]
    fn vec_to_child(&self, v: &Vec3) -> Vec3 {
        let (q, sigma) = self.plane();
        let mut r = *v;
        r[0] = self.cos * v[0] + sigma * v[q];
        r[q] = self.cos * v[q] - sigma * v[0];
        r
    }

    /// Child coordinates → parent coordinates of a 3-vector (`Eᵀ v`).
    #[inline]
    fn vec_to_parent(&self, v: &Vec3) -> Vec3 {
        let (q, sigma) = self.plane();
        let mut r = *v;
        r[0] = self.cos * v[0] - sigma * v[q];
        r[q] = sigma * v[0] + self.cos * v[q];
        r
    }

    /// `offset × v` with the offset on the x axis.
    #[inline]
    fn offset_cross(&self, v: &Vec3) -> Vec3 {
        Vec3::new(0.0, -(self.offset_x_m * v.z), self.offset_x_m * v.y)
    }

    /// The child's orientation in the world from its parent's (`P R`, R the
    /// child rotation).
    #[inline]
    pub fn child_orientation(&self, parent: &Mat3) -> Mat3 {
        // Row i of P R is Rᵀ applied to row i of P, i.e. to the child.
        map_rows(parent, |row| self.vec_to_child(row))
    }

    /// The child origin in the world from the parent's pose.
    #[inline]
    pub fn child_position(&self, parent_rot: &Mat3, parent_pos: &Vec3) -> Vec3 {
        parent_pos + parent_rot.column(0) * self.offset_x_m
    }

    /// [`Transform::motion_to_child`].
    #[inline]
    pub fn motion_to_child(&self, m: &Motion) -> Motion {
        Motion { ang: self.vec_to_child(&m.ang), lin: self.vec_to_child(&(m.lin - self.offset_cross(&m.ang))) }
    }

    /// [`Transform::force_to_parent`].
    #[inline]
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let lin = self.vec_to_parent(&f.lin);
        Force { ang: self.vec_to_parent(&f.ang) + self.offset_cross(&lin), lin }
    }

    /// `Eᵀ M E` of a 3×3 block: columns to the parent, then rows.
    #[inline]
    fn block_to_parent(&self, m: &Mat3) -> Mat3 {
        map_rows(&map_columns(m, |col| self.vec_to_parent(col)), |row| self.vec_to_parent(row))
    }

    /// `[offset]× M`: the offset crossed with each column.
    #[inline]
    fn offset_cross_mat(&self, m: &Mat3) -> Mat3 {
        map_columns(m, |col| self.offset_cross(col))
    }

    /// [`Transform::inertia_to_parent`].
    #[inline]
    pub fn inertia_to_parent(&self, i: &ArtInertia) -> ArtInertia {
        let ang = self.block_to_parent(&i.ang);
        let cross = self.block_to_parent(&i.cross);
        let lin = self.block_to_parent(&i.lin);
        let cross_a = cross + self.offset_cross_mat(&lin);
        // M [offset]× is −([offset]× Mᵀ)ᵀ: [offset]× is antisymmetric.
        let ang_a = ang + self.offset_cross_mat(&cross.transpose()) + self.offset_cross_mat(&cross_a.transpose()).transpose();
        ArtInertia { ang: ang_a, cross: cross_a, lin }
    }
}

/// The matrix whose columns are `f` of `m`'s columns.
#[inline]
fn map_columns(m: &Mat3, f: impl Fn(&Vec3) -> Vec3) -> Mat3 {
    let mut r = *m;
    for j in 0..3 {
        r.set_column(j, &f(&m.column(j).into_owned()));
    }
    r
}

/// The matrix whose rows are `f` of `m`'s rows.
#[inline]
fn map_rows(m: &Mat3, f: impl Fn(&Vec3) -> Vec3) -> Mat3 {
    let mut r = *m;
    for i in 0..3 {
        let row = f(&Vec3::new(m[(i, 0)], m[(i, 1)], m[(i, 2)]));
        for j in 0..3 {
            r[(i, j)] = row[j];
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng, rngs::StdRng};

    use super::*;
    use crate::JointAxis;

    /// The same number, bit for bit, except that +0 and −0 count as one.
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0)
    }

    fn assert_same<'a>(what: &str, a: impl IntoIterator<Item = &'a f64>, b: impl IntoIterator<Item = &'a f64>) {
        for (k, (x, y)) in a.into_iter().zip(b).enumerate() {
            assert!(same(*x, *y), "{what}[{k}]: {x:e} (structured) vs {y:e} (dense)");
        }
    }

    fn vec3(rng: &mut StdRng) -> Vec3 {
        Vec3::from_fn(|_, _| rng.random_range(-3.0..3.0))
    }

    fn mat3(rng: &mut StdRng) -> Mat3 {
        Mat3::from_fn(|_, _| rng.random_range(-3.0..3.0))
    }

    #[test]
    fn joint_transform_products_equal_the_dense_ones_bit_for_bit() {
        let mut rng = StdRng::seed_from_u64(5);
        for case in 0..2000 {
            let axis = if case % 2 == 0 { JointAxis::Yaw } else { JointAxis::Pitch };
            let angle = rng.random_range(-2.0..2.0);
            let joint = JointTransform::new(axis, angle, rng.random_range(-0.2..0.0));
            // The dense transform as the step built it before: Rᵀ and the offset.
            let dense = Transform { rot: axis.rotation(angle).transpose(), pos: joint.offset() };
            let m = Motion { ang: vec3(&mut rng), lin: vec3(&mut rng) };
            let f = Force { ang: vec3(&mut rng), lin: vec3(&mut rng) };
            let inertia = ArtInertia { ang: mat3(&mut rng), cross: mat3(&mut rng), lin: mat3(&mut rng) };
            let (a, b) = (joint.motion_to_child(&m), dense.motion_to_child(&m));
            assert_same("motion ang", &a.ang, &b.ang);
            assert_same("motion lin", &a.lin, &b.lin);
            let (a, b) = (joint.force_to_parent(&f), dense.force_to_parent(&f));
            assert_same("force ang", &a.ang, &b.ang);
            assert_same("force lin", &a.lin, &b.lin);
            let (a, b) = (joint.inertia_to_parent(&inertia), dense.inertia_to_parent(&inertia));
            assert_same("inertia ang", &a.ang, &b.ang);
            assert_same("inertia cross", &a.cross, &b.cross);
            assert_same("inertia lin", &a.lin, &b.lin);
            let parent = mat3(&mut rng);
            let parent_pos = vec3(&mut rng);
            assert_same("orientation", &joint.child_orientation(&parent), &(parent * axis.rotation(angle)));
            assert_same("position", &joint.child_position(&parent, &parent_pos), &(parent_pos + parent * joint.offset()));
            assert_same("dense", &joint.dense().rot, &dense.rot);
        }
    }
}

//! Inverse dynamics (recursive Newton–Euler), the joint-space mass matrix
//! and the bias forces. The stepper solves the equations of motion forward
//! with the articulated-body algorithm; these solve the same equations the
//! other way round, so the two can be checked against each other (tests
//! below) and against other engines (`slither export mjcf` and
//! crates/py/tests/test_mujoco.py).
//!
//! Generalised speeds u (6 + n_joints): the head's spatial velocity in head
//! coordinates [ω (rad/s); v (m/s) of the head origin], as
//! [`crate::State::head_vel`], then the joint rates. Generalised forces are
//! power-conjugate: the head's spatial force in head coordinates [moment
//! about the head origin (N·m); force (N)], then the joint torques (N·m).
//! Equations of motion: M(q) u̇ + c(q, u) = τ, where u̇'s head part is the
//! spatial acceleration (the classical acceleration of the head origin is
//! its linear part + ω × v). Joint friction, limit stops and contact are
//! not in c: they are forces the stepper adds to τ.

use crate::sim::Sim;
use crate::spatial::{Force, Motion, Vec3};

/// The number of generalised speeds: 6 for the floating head + the joints.
pub fn n_speeds(sim: &Sim) -> usize {
    6 + sim.model().n_joints()
}

impl Sim {
    /// τ = M(q) u̇ + c(q, u): the generalised forces that give the
    /// accelerations `u_dot` (layout in the module docs) at the current
    /// state. `with_velocity` false drops the velocity-product terms (as at
    /// u = 0), `with_gravity` false drops gravity.
    pub fn inverse_dynamics(&mut self, u_dot: &[f64], with_velocity: bool, with_gravity: bool) -> Vec<f64> {
        let n = self.model().links.len();
        assert_eq!(u_dot.len(), 5 + n, "inverse_dynamics takes 6 + {} accelerations", n - 1);
        let gravity = if with_gravity { Vec3::from(self.model().config.gravity_mps2) } else { Vec3::zeros() };
        let head_vel = if with_velocity { self.state.head_vel } else { Motion::zero() };
        let joint_vel: Vec<f64> = if with_velocity { self.state.joint_vel.clone() } else { vec![0.0; n - 1] };
        let model = self.model().clone();
        let (rot, xform) = self.link_frames_for_dynamics();
        // Outward: velocities and accelerations of each link, link coordinates.
        let mut vel = vec![head_vel; n];
        let mut acc = vec![Motion { ang: Vec3::new(u_dot[0], u_dot[1], u_dot[2]), lin: Vec3::new(u_dot[3], u_dot[4], u_dot[5]) }; n];
        for i in 1..n {
            let axis = model.axes[i - 1].unit();
            let joint_motion = Motion { ang: axis * joint_vel[i - 1], lin: Vec3::zeros() };
            vel[i] = xform[i].motion_to_child(&vel[i - 1]) + joint_motion;
            acc[i] = xform[i].motion_to_child(&acc[i - 1])
                + Motion { ang: axis * u_dot[5 + i], lin: Vec3::zeros() }
                + vel[i].cross_motion(&joint_motion);
        }
        // Each link's net force: inertia × acceleration + gyroscopic − gravity.
        let mut force: Vec<Force> = (0..n)
            .map(|i| {
                let link = &model.links[i];
                let g_local = rot[i].tr_mul(&(gravity * link.mass_kg));
                let weight = Force { ang: link.com.cross(&g_local), lin: g_local };
                link.inertia.mul_motion(&acc[i]) + vel[i].cross_force(&link.inertia.mul_motion(&vel[i])) - weight
            })
            .collect();
        // Inward: each joint carries what the links beyond it need.
        let mut tau = vec![0.0; 5 + n];
        for i in (1..n).rev() {
            tau[5 + i] = model.axes[i - 1].unit().dot(&force[i].ang);
            let to_parent = xform[i].force_to_parent(&force[i]);
            force[i - 1] += to_parent;
        }
        tau[..3].copy_from_slice(force[0].ang.as_slice());
        tau[3..6].copy_from_slice(force[0].lin.as_slice());
        tau
    }

    /// The joint-space mass matrix M(q), (6 + n_joints)², row-major rows:
    /// column k is the inverse dynamics of the k-th unit acceleration at
    /// rest without gravity.
    pub fn mass_matrix(&mut self) -> Vec<Vec<f64>> {
        let m = n_speeds(self);
        let mut columns = Vec::with_capacity(m);
        for k in 0..m {
            let mut unit = vec![0.0; m];
            unit[k] = 1.0;
            columns.push(self.inverse_dynamics(&unit, false, false));
        }
        (0..m).map(|r| (0..m).map(|c| columns[c][r]).collect()).collect()
    }

    /// The bias forces c(q, u): Coriolis, centrifugal and gravity.
    pub fn bias_forces(&mut self) -> Vec<f64> {
        let m = n_speeds(self);
        self.inverse_dynamics(&vec![0.0; m], true, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{SimConfig, Vec3};
    use nalgebra::{DMatrix, DVector, UnitQuaternion};
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    /// A random state well above the ground (no contact), joints inside
    /// their limits, joint friction off.
    fn random_sim(seed: u64) -> Sim {
        let mut cfg = SimConfig::default();
        cfg.robot.joint_damping_nms = 0.0;
        let mut sim = Sim::new(cfg, vec![]).unwrap();
        let mut rng = StdRng::seed_from_u64(seed);
        let mut r = |a: f64| rng.random_range(-a..a);
        let s = &mut sim.state;
        s.head_pos = Vec3::new(r(1.0), r(1.0), 5.0 + r(0.5));
        s.head_rot = UnitQuaternion::from_scaled_axis(Vec3::new(r(2.0), r(2.0), r(2.0)));
        s.head_vel = Motion { ang: Vec3::new(r(2.0), r(2.0), r(2.0)), lin: Vec3::new(r(2.0), r(2.0), r(2.0)) };
        for j in 0..s.joint_pos.len() {
            s.joint_pos[j] = r(1.4);
            s.joint_vel[j] = r(3.0);
        }
        sim
    }

    #[test]
    fn newton_euler_inverts_the_articulated_body_algorithm() {
        for seed in 0..20 {
            let mut sim = random_sim(seed);
            let torques: Vec<f64> = (0..11).map(|j| ((seed * 11 + j) as f64 * 0.37).sin() * 8.0).collect();
            let (head, joints) = sim.accelerations(&torques).unwrap();
            let mut u_dot = vec![head.ang.x, head.ang.y, head.ang.z, head.lin.x, head.lin.y, head.lin.z];
            u_dot.extend(&joints);
            let tau = sim.inverse_dynamics(&u_dot, true, true);
            // The head is free (no force on it); the joints get the torques.
            let expected: Vec<f64> = [0.0; 6].iter().copied().chain(torques.iter().copied()).collect();
            for (k, (a, b)) in tau.iter().zip(&expected).enumerate() {
                assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "seed {seed}, speed {k}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite_and_gives_the_kinetic_energy() {
        for seed in 0..10 {
            let mut sim = random_sim(seed);
            let m = DMatrix::from_row_iterator(17, 17, sim.mass_matrix().into_iter().flatten());
            assert!((&m - m.transpose()).abs().max() < 1e-12 * m.abs().max(), "symmetric");
            assert!(m.clone().cholesky().is_some(), "positive definite");
            // ½ uᵀ M u equals the sum of the links' kinetic energies.
            let s = &sim.state;
            let mut u = vec![s.head_vel.ang.x, s.head_vel.ang.y, s.head_vel.ang.z, s.head_vel.lin.x, s.head_vel.lin.y, s.head_vel.lin.z];
            u.extend(&s.joint_vel);
            let u = DVector::from_vec(u);
            let energy = 0.5 * (u.transpose() * &m * &u)[0];
            let links = sim.kinetic_energy();
            assert!((energy - links).abs() < 1e-10 * links, "seed {seed}: {energy} vs {links}");
        }
    }

    #[test]
    fn mass_matrix_times_accelerations_plus_bias_is_the_applied_torque() {
        let mut sim = random_sim(7);
        let torques = [3.0, -2.0, 1.0, 0.5, -4.0, 2.5, 0.0, -1.0, 6.0, -6.0, 1.5];
        let (head, joints) = sim.accelerations(&torques).unwrap();
        let m = DMatrix::from_row_iterator(17, 17, sim.mass_matrix().into_iter().flatten());
        let bias = DVector::from_vec(sim.bias_forces());
        let mut u_dot = vec![head.ang.x, head.ang.y, head.ang.z, head.lin.x, head.lin.y, head.lin.z];
        u_dot.extend(&joints);
        let tau = m * DVector::from_vec(u_dot) + bias;
        for k in 0..17 {
            let expected = if k < 6 { 0.0 } else { torques[k - 6] };
            assert!((tau[k] - expected).abs() < 1e-9 * (1.0 + expected.abs()), "speed {k}: {} vs {expected}", tau[k]);
        }
    }
}
